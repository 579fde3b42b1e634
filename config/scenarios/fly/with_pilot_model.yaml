# fly.launch with second_pilot:=pilot_model: you fly aircraft 0 (role human)
# in from the north; the reactive pilot model (sorts.pilot) flies aircraft 1
# (role human too: it takes set-points) in from the west, both 10 km out at
# pattern altitude + 500 ft (the user study's (N, W) pair).
aircraft:
  - {id: 0, role: human, position: [735.0, 10000.0, 837.0], heading_deg: -90.0, airspeed_kt: 90}
  - {id: 1, role: human, position: [-9265.0, 0.0, 837.0], heading_deg: 0.0, airspeed_kt: 90}
