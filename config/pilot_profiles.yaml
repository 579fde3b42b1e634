# The reactive pilot model's named profiles (sorts.pilot.profiles): how a
# pilot-model aircraft reacts to traffic. Every profile sets every key; the
# pattern geometry and speeds of each flight are drawn like the traffic
# generator's pilots (sorts.traffic.pilot_model.sample_pilot), so two flights
# of one profile differ the way two pilots do.
#
#   reaction_time_s        traffic is seen this late (perception + decision; 2-5 s for a pilot
#                          looking out, FAA AC 90-48D's "see and avoid" reaction times)
#   preferred_spacing_m    wanted along-track gap behind the aircraft ahead in the pattern
#                          (extends its downwind until it has it)
#   orbit_spacing_m        on downwind closer than this behind the aircraft ahead: a 360 (AIM 4-3-3)
#   max_extension_m        the longest downwind extension before a 360 instead
#   go_around_spacing_m    on final, an aircraft ahead (not yet landed) closer than this: go around
#   short_final_m          decides to go around for an occupied runway no farther out than this
#   conflict_distance_m    traffic predicted closer than this (horizontally, within the next
#                          lookahead_s, within 150 m vertically) is a conflict to give way in
#   lookahead_s            how far ahead conflicts are predicted (straight on)
#   compliance             share of spacing and right-of-way encounters it acts on (drawn once per
#                          other aircraft and kind of manoeuvre, seeded); going around for an occupied runway and turning
#                          away from an imminent collision are always done
profiles:
  careful:
    reaction_time_s: 2.0
    preferred_spacing_m: 2800.0
    orbit_spacing_m: 1400.0
    max_extension_m: 3500.0
    go_around_spacing_m: 1200.0
    short_final_m: 900.0
    conflict_distance_m: 1200.0
    lookahead_s: 60.0
    compliance: 1.0
  average:
    reaction_time_s: 3.0
    preferred_spacing_m: 2200.0
    orbit_spacing_m: 1100.0
    max_extension_m: 3000.0
    go_around_spacing_m: 900.0
    short_final_m: 700.0
    conflict_distance_m: 1000.0
    lookahead_s: 45.0
    compliance: 0.9
  hurried:
    reaction_time_s: 4.0
    preferred_spacing_m: 1600.0
    orbit_spacing_m: 800.0
    max_extension_m: 2000.0
    go_around_spacing_m: 700.0
    short_final_m: 500.0
    conflict_distance_m: 800.0
    lookahead_s: 30.0
    compliance: 0.6
