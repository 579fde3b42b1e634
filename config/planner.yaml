# The SoRTS planner and the baseline (C++: sorts::load_planner_config /
# load_baseline_config). Every key is optional; unknown keys are errors.
# Units are in the key names.
planner:
  c1: 2.0                         # weight of S (intent prior exploration), paper
  c2: 5.0                         # weight of R (reference path), paper
  max_iterations: 1000            # simulations per decision (0: wall time only)
  max_wall_ms: 0.0                # anytime limit on the search (0: none)
  batch_size: 64                  # new leaves per intent-model call (virtual loss); 16 before #13: 64 halves a decision
  horizon_s: 120.0                # tree depth limit: 6 primitives of 20 s per aircraft
  decision_interval_s: 10.0       # the caller flies a decision this long (paper: planHorizon 10 s); the planner node
                                  # takes it from its launch file's decision_period (the simulator's), 10 by default
  separation_horizontal_m: 500.0  # loss of separation below this (paper's metric)
  separation_vertical_band_m: 0.0 # > 0: pairs further apart vertically are separated; 0: off
  seed: 1                         # breaks exact UCT ties; same seed, same decision
  tree_agents: ego_and_closest_by_tcpa   # or: all (up to 8 aircraft in the tree)
  tcpa_threat_distance_m: 1000.0  # closest approach within this: a threat for the TCPA rule
  other_prediction: constant_velocity    # or: most_likely_intent (aircraft outside the tree)
  check_uncommitted_tree_agents: true    # tree aircraft not yet moved over a span fly straight on in checks
  yield_risk_weight: 0.0          # > 0: the ego does not fully count on another tree aircraft giving way to its first
                                  # move (that aircraft's prior share of replies that conflict with it but not with the
                                  # ego flying straight on, times this, counts as a collision); 0: off (the paper)
  cornered_escape: straight_on    # every move loses separation: the move furthest from everyone flying straight on;
                                  # or: coordinated (with an autonomous aircraft it corners in turn, the pair of moves
                                  # furthest apart; sorts/cornered_escape.h): no better at M = 3 (#14, README)
  decision_order: by_id           # or: independent (the paper: each planner decides from the picture alone, checking its
                                  # first move against the others flying straight on). by_id: a SoRTS planner waits for the
                                  # decisions of the autonomous aircraft with lower ids within decision_order_range_m and
                                  # plans with their moves as flown, TCAS-like: of any pair one decides knowing the other's
                                  # move (paired seeds at M = 2, 3, 4: README, "Self-play results"; #14)
  decision_order_range_m: 3000.0  # ... those further away cannot reach it within one move
  decision_order_wait_ms: 4000.0  # ... at most this long in all per decision (wall; below the simulator's decision deadline);
                                  # one that stays silent flies straight on, not waited for again that episode
  root_move: whole                # or: as_flown (the tree takes the ego's first move to be what it flies before it decides
                                  # again: the primitive for decision_interval_s, then wings level to the span's end; whole
                                  # 20 s primitives cannot line up on a final about to be crossed; #14, README)
  reuse_tree: false               # keep the subtree under the decision when the next picture matches
  reuse_position_tolerance_m: 150.0
  reuse_heading_tolerance_deg: 20.0
  node_capacity: 0                # 0: from the budget
  goal_value: 2.0                 # above every cost-map value (those are in [0, 1])
  goal_full_final_m: 1200.0       # landings from a shorter established final are worth less (#14, paired seeds in the README); 0: off (the paper)
  goal_short_final_fraction: 0.5  # ... a 1/4-mile final's landing is worth this share of goal_value
  goal_established_fraction: 0.0  # > 0: an aircraft established on a final that can still land is worth this share of that landing (when above its cost-map value); 0: off (the paper); 0.6 measured no better on 46-50 paired episodes per M (#14, README)
  collision_value: -1.0
  boundary_value: -1.0
  # Terrain clearance (#18; sorts/terrain_clearance.h): no move sinks below this height over the field
  # (200 ft: 14 CFR 91.119's 500 ft is the pattern's business, this is the last line), nor, on the final
  # approach area (+-10 deg of the extended centreline, a VGSI's coverage), below a 2 deg line from the
  # threshold (a PAPI's "slightly low" is 2.5); over the runway, no floor. <= 0: off.
  terrain_clearance_m: 60.0
  terrain_floor_angle_deg: 2.0
  terrain_corridor_angle_deg: 10.0
  terrain_threshold_height_m: 0.0 # the final approach floor over the threshold (pilots cross at about 50 ft);
                                  # 0: from the field. The launch files' threshold_height:= overrides it,
                                  # 15 with dynamics:=jsbsim: there (M = 2, 100 episodes) 15 m removed the 3
                                  # ground contacts (2 crossings planned at 1 m); the point mass is not
                                  # measured with it (README, "Self-play results")
  # Pattern speed (sorts/pattern_speed.h): within pattern_speed_radius_m of the airport reference point
  # (the runway midpoint) the ego, arriving, plans no move faster than this, unless only faster moves stay
  # clear (a C172 flies the pattern at 65-90 kt, its flaps only below 85 kt; AC 120-71B's stabilised
  # approach: at most VREF + 20 kt). While traffic threatens the ego (tcpa_threat_distance inside the
  # horizon) the limit is raised to the ego's own airspeed: it keeps its speed, but does not speed up.
  # 0: off (the paper; the default). M = 2, 100 paired episodes at 85: README, "Self-play results".
  pattern_max_airspeed_kt: 0.0
  pattern_speed_radius_m: 3000.0
  # Crossing the field (sorts/field_crossing.h): the ego, arriving, plans no move that crosses the runway's
  # extended centreline (more than 45 deg to it, from margin before the threshold to margin past the far end)
  # lower than this above pattern altitude, unless no other move stays clear (AC 90-66C: cross 500 ft above
  # pattern altitude: 152.4; the report's "crossed field low" is the same test). 0: off.
  field_crossing_above_pattern_m: 0.0
  field_crossing_margin_m: 500.0
  runway_margin_s: 0.0            # the tree keeps a runway occupied this much beyond airport.yaml's occupancy_s
                                  # (self_play / planner.launch runway_margin:=; 10 with dynamics:=jsbsim)

baseline:
  lambda: 0.3                     # a = argmax lambda p_r + (1 - lambda) p_theta (paper)
  prune_separation: false         # drop actions that lose separation with traffic flying straight on
  separation_horizontal_m: 500.0
  separation_vertical_band_m: 0.0
