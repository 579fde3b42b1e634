# Flying an aircraft yourself (the `human` role): the keyboard and joystick
# teleop nodes turn input into AircraftCommand set-points (MODE_SETPOINTS:
# airspeed, bank, rate of climb) for one aircraft, published at rate_hz.
# Units are in the key names. The limits are the primitive library's
# envelope (config/primitives.yaml): what the planners fly, a human flies.
teleop:
  rate_hz: 5.0                       # set-point messages per second (the simulator holds the last)
  limits:
    airspeed_kt: [60.0, 120.0]
    bank_deg: 30.0                   # either way
    vertical_rate_fpm: 1000.0        # climb or descent
  start:                             # set-points before the first input
    airspeed_kt: 80.0
    bank_deg: 0.0
    vertical_rate_fpm: 0.0

  # Keys (one character each): a press moves one set-point by one step.
  # Bank: left positive (AircraftState.bank: a left, counter-clockwise turn).
  keyboard:
    steps:
      airspeed_kt: 5.0
      bank_deg: 5.0
      vertical_rate_fpm: 250.0
    keys:
      bank_left: a
      bank_right: d
      climb: w
      descend: s
      faster: e
      slower: q
      wings_level: x                 # bank 0
      level_off: c                   # rate of climb 0
      quit: "\x1b"                   # Esc (Ctrl-C works too)

  # sensor_msgs/Joy (from the `joy` package or any gamepad node): each
  # set-point follows one axis, -1 .. 1 across its range (bank: +1 full
  # left; rate of climb: +1 full climb; airspeed: -1 the slowest, 0 the
  # middle, +1 the fastest, as a throttle lever); `scale` -1 flips an axis.
  joystick:
    axes:
      bank: {index: 0, scale: 1.0}
      vertical_rate: {index: 1, scale: 1.0}
      airspeed: {index: 3, scale: 1.0}
    deadzone: 0.05                   # |axis| below this reads 0 (a stick at rest)
