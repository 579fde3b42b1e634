# fly.launch with no second pilot: you fly aircraft 0 (role human) in from
# the north, 10 km out at pattern altitude + 500 ft, heading for the field.
aircraft:
  - {id: 0, role: human, position: [735.0, 10000.0, 837.0], heading_deg: -90.0, airspeed_kt: 90}
