# The motion-primitive library: every combination of airspeed x bank angle x
# vertical rate, flown for duration_s from the aircraft's pose with a
# coordinated turn (yaw rate = g * tan(bank) / horizontal airspeed). Airspeed
# is along the flight path, so a climb or descent shortens the horizontal track.
# Primitive id = (airspeed index * n_banks + bank index) * n_vertical_rates
#                + vertical-rate index, in the order listed here.
# Bank sign: positive banks into a left (counter-clockwise) turn.
primitives:
  airspeeds_kt: [60.0, 80.0, 100.0, 120.0]
  bank_angles_deg: [-30.0, -15.0, -7.0, -2.0, 0.0, 2.0, 7.0, 15.0, 30.0]
  vertical_rates_fpm: [-1000.0, -500.0, -250.0, 0.0, 250.0, 500.0, 1000.0]
  duration_s: 20.0
  samples: 20                       # evenly spaced from 0 to duration_s inclusive
  gravity_mps2: 9.81
