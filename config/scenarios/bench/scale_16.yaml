# Scale benchmark (#17): 16 aircraft in lockstep, 8 SoRTS aircraft (ids 0-7) entering from the
# 8 compass directions on the 10 km ring at pattern altitude + 500 ft (837 m MSL), 80 kt, heading
# for the field, and 8 scripted arrivals (ids 11-18) replaying one generated scene
# (scale_traffic.txt: `sorts data generate --out DIR --scenes 3 --aircraft-per-scene 8-8
# --arrival-fraction 1.0 --seed 16`, its test scene). Run it with
# `sorts soak --out DIR --episodes 1 --agents 8 --warmup 0 --launch-arg scenario:=<this file>`:
# deadline misses and the real-time factor are what it is for, not the outcomes.
name: scale_16
wind: [0.0, 0.0, 0.0]
aircraft:
  - {id: 0, position: [735.0, 10000.0, 837.0], heading_deg: -90.0, airspeed_kt: 80, runway: "26", entry: N}
  - {id: 1, position: [7806.1, 7071.1, 837.0], heading_deg: -135.0, airspeed_kt: 80, runway: "26", entry: NE}
  - {id: 2, position: [10735.0, 0.0, 837.0], heading_deg: -180.0, airspeed_kt: 80, runway: "26", entry: E}
  - {id: 3, position: [7806.1, -7071.1, 837.0], heading_deg: 135.0, airspeed_kt: 80, runway: "26", entry: SE}
  - {id: 4, position: [735.0, -10000.0, 837.0], heading_deg: 90.0, airspeed_kt: 80, runway: "26", entry: S}
  - {id: 5, position: [-6336.1, -7071.1, 837.0], heading_deg: 45.0, airspeed_kt: 80, runway: "26", entry: SW}
  - {id: 6, position: [-9265.0, 0.0, 837.0], heading_deg: 0.0, airspeed_kt: 80, runway: "26", entry: W}
  - {id: 7, position: [-6336.1, 7071.1, 837.0], heading_deg: -45.0, airspeed_kt: 80, runway: "26", entry: NW}
  - {id: 11, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 1}
  - {id: 12, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 2}
  - {id: 13, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 3}
  - {id: 14, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 4}
  - {id: 15, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 5}
  - {id: 16, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 6}
  - {id: 17, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 7}
  - {id: 18, role: scripted, script_file: "$(find sorts)/config/scenarios/bench/scale_traffic.txt", script_aircraft_id: 8}
