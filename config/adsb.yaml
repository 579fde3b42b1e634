# The ADS-B layer (self_play.launch adsb:=true; scripts/adsb_layer): what
# the planners see of the other aircraft. Each aircraft's own planner sees
# it exactly; the judge always uses the true state. Deterministic per
# episode seed. The defaults are #16's condition: 30 m horizontal noise and
# 5 % of reports lost.
adsb:
  horizontal_sigma_m: 30.0    # std of each horizontal position-error component (a NACp 8 receiver's
                              # 95 % bound of 93 m is ~ 2.45 sigma of a 2-D error: sigma ~ 38 m)
  correlation_s: 5.0          # GNSS errors drift, they do not jump: first-order Gauss-Markov time constant
  altitude_jitter_m: 3.0      # barometric altitude: jitter, then 25 ft steps (DO-260B)
  velocity_sigma_mps: 0.5     # ground-velocity error per axis (NACv 2: < 3 m/s at 95 %)
  latency_s: 0.5              # a report describes the aircraft this long before it is received
  report_period_s: 1.0        # ADS-B position reports at ~2 Hz, displayed tracks at 1 Hz
  drop_probability: 0.05      # single reports lost
  gap_rate_per_s: 0.00333     # an outage (aircraft missing, e.g. shielded by its own wing in a turn)
                              # starts about once per 5 minutes of flight ...
  gap_length_s: [5.0, 15.0]   # ... and lasts this long
