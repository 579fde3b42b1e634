# User-study scenario (N, S) (the paper's six pairs): the participant
# flies aircraft 0 in from the north, the second pilot aircraft 1 in from the
# south; both 10 km out on the spawn ring at pattern altitude + 500 ft,
# heading for the field, landing on runway 26. user_study.launch gives the
# second pilot its aircraft id and role per trial (sorts.study.protocol); as a
# plain scenario (fly.launch scenario:=... second_pilot:=sorts|baseline)
# aircraft 1 is autonomous.
name: user_study_N_S
aircraft:
  - {id: 0, role: human, position: [735.0, 10000.0, 837.2], heading_deg: -90.0, airspeed_kt: 80, runway: "26", entry: N}
  - {id: 1, role: autonomous, position: [735.0, -10000.0, 837.2], heading_deg: 90.0, airspeed_kt: 80, runway: "26", entry: S}
