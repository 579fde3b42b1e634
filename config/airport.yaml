# The airport model: KBTP (Pittsburgh-Butler Regional), runway 08/26, in the
# airport frame `map` (REP 103; origin at the runway 08 threshold, x along the
# runway towards the 26 threshold, y to the left ~ north, z up, altitudes MSL).
# The C++ core (sorts::load_airport) and Python (sorts.airport) read this one
# file; launch files load it as rosparams under /airport, and nodes parse
# those rosparams with the same loader. Units are in the key names.
airport:
  name: KBTP
  frame_id: map
  field_elevation_m: 380.0          # KBTP 1248 ft MSL; TrajAir z of the runway ~0.38 km
  pattern_altitude_agl_m: 304.8     # 1000 ft AGL, AIM 4-3-3 / AC 90-66C
  reference_point_m: [735.0, 0.0]   # runway midpoint: centre of the spawn ring and boundary
  spawn_ring_radius_m: 10000.0      # self-play spawn ring (paper: 10 km)
  boundary_radius_m: 12000.0        # leaving this circle is "off-track" (paper: 12 km)

  # Rectangular left-traffic pattern (AC 90-66C), used to draw legs and build
  # pattern-shaped paths. Downwind is flown at downwind_offset_m from the
  # runway centreline; the base turn starts base_extension_m past the threshold
  # (about 45 degrees past it when equal to the offset).
  pattern:
    downwind_offset_m: 1400.0       # 0.75 nmi (AC 90-66C: 1/2 to 1 nmi)
    base_extension_m: 1400.0
    min_final_m: 402.0              # final at least 1/4 statute mile
    entry_leg_m: 2000.0             # length of the 45-degree entry leg to midfield downwind

  # Landing goal region, in each runway's frame: "along" is the distance
  # before the threshold on the approach side (negative past it), "cross" the
  # distance from the extended centreline, altitudes above field elevation.
  goal:
    along_min_m: -200.0
    along_max_m: 1500.0
    cross_max_m: 200.0
    agl_min_m: -150.0               # ADS-B altitudes of real tracks dip below the field
    agl_max_m: 250.0
    heading_tolerance_deg: 30.0     # |heading - landing heading|

  # The stabilised-approach landing (include/sorts/landing.h): the planner's
  # terminal test and the judge's success. An aircraft lands when it crosses
  # the gate having been established on final, without a break, over at
  # least min_established_m. Calibrated on the 16 real TrajAir arrivals
  # (all land; their runs are 0.45-9 km, median 1.6 km) and on cut-ins that
  # must not land (a 30 deg intercept 400 m out, a turn onto final over the
  # threshold, a pass above the glide path): test_landing (gtest, pytest).
  landing:
    min_established_m: 402.0        # AC 90-66C: a final of at least 1/4 statute mile
    gate_along_m: 0.0               # the gate: the threshold
    final_max_m: 10000.0            # a run may start no farther out
    past_threshold_max_m: 300.0     # samples over the runway still count (1 Hz pictures are ~40 m apart)
    cross_track_m: 30.0             # funnel half-width at the threshold: runway half-width + ADS-B noise
    cross_track_per_m: 0.05         # its widening per metre out (~3 deg): 80 m at 1 km out
    course_tolerance_deg: 15.0      # ground track vs runway heading (the FAA's stabilised-approach
                                    # criteria: "on the correct track", AC 120-71B); on the real finals
                                    # the worst 1 Hz sample of each is 11 deg off (median; ADS-B noise)
    glide_path_deg: 3.0             # AIM 2-1-2: visual glide slope indicators, 3 deg
    above_glide_path_m: 60.0        # ~200 ft above it at most ("on the correct flight path": high
                                    # passes do not land)
    height_min_m: -150.0            # ADS-B (baro) altitudes of real tracks read up to ~130 m low
    max_climb_mps: 1.5              # descending or level (~300 ft/min: ADS-B's 25 ft altitude steps)

  # After landing an aircraft rolls out and stays traffic until it turns off
  # the runway: meanwhile the runway (and its reciprocal) is occupied, and an
  # aircraft that lands on it is a runway conflict (AIM 4-3-2: land only
  # once the preceding aircraft has cleared the runway; AC 90-66C: do not
  # land while it is occupied). The simulator rolls it out along the
  # centreline, decelerating evenly to exit_speed_mps over occupancy_s.
  runway_use:
    occupancy_s: 40.0               # touchdown to clear of the runway: 30-50 s for light singles
                                    # (FAA runway occupancy time studies of small aircraft)
    exit_speed_mps: 8.0             # ~15 kt at a taxiway turn-off
    strip_half_width_m: 60.0        # from the centreline, and as far beyond each end: the 100 ft wide
                                    # runway, its taxiway turn-offs and ADS-B position error
    calm_wind_kt: 5.0               # the runway in use: at and above this wind the runway most nearly
                                    # into the wind, below it the calm-wind runway (FAA JO 7110.65,
                                    # 3-5-1: "use the runway most nearly aligned with the wind when
                                    # 5 knots or more or the 'calm wind' runway when less than 5 knots";
                                    # AC 90-66C: at a non-towered airport the runway most nearly aligned
                                    # with the wind). Self-play's runway:= names the calm-wind runway.
  # When a departure has left (include/sorts/departure.h): the planner's
  # terminal test and the judge's success. A departing aircraft has left when
  # its track crosses the exit ring outward, inside its exit direction's
  # sector and high enough; crossing it elsewhere or too low is a failure.
  departure:
    exit_radius_m: 10000.0          # the exit ring: the 10 km spawn ring where arrivals appear
                                    # (centred on reference_point_m), inside the boundary
    sector_half_width_deg: 30.0     # around the exit direction's bearing: the 8 compass sectors are
                                    # 45 deg wide (22.5 deg each side), plus slack for the climb-out
                                    # turn and ADS-B noise
    min_height_agl_m: 304.8         # pattern altitude (1000 ft AGL): AC 90-66C, climb to pattern
                                    # altitude before leaving the pattern
  runways:
    - name: "08"
      threshold_m: [0.0, 0.0]
      landing_heading_deg: 0.0      # map-frame heading of an aircraft landing on it
      length_m: 1470.0
      traffic: left
    - name: "26"
      threshold_m: [1470.0, 0.0]
      landing_heading_deg: 180.0
      length_m: 1470.0
      traffic: left

  # The 8 compass entry directions: bearing from the reference point, in the
  # map frame, counter-clockwise from +x (east). The order fixes direction
  # indices everywhere (goal codes, reference-path files).
  entry_directions:
    - {name: N, bearing_deg: 90.0}
    - {name: NE, bearing_deg: 45.0}
    - {name: E, bearing_deg: 0.0}
    - {name: SE, bearing_deg: -45.0}
    - {name: S, bearing_deg: -90.0}
    - {name: SW, bearing_deg: -135.0}
    - {name: W, bearing_deg: 180.0}
    - {name: NW, bearing_deg: 135.0}
