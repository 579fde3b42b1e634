# fly.launch with a second pilot: you fly aircraft 0 (role human) in from
# the north; the second pilot flies aircraft 1 in from the west (the user
# study's (N, W) pair), both 10 km out at pattern altitude + 500 ft.
aircraft:
  - {id: 0, role: human, position: [735.0, 10000.0, 837.0], heading_deg: -90.0, airspeed_kt: 90}
  - {id: 1, role: autonomous, position: [-9265.0, 0.0, 837.0], heading_deg: 0.0, airspeed_kt: 90}
