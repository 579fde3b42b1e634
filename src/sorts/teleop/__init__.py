"""Flying an aircraft yourself: keyboard and joystick input to set-points.

* ``setpoints``  the teleop configuration (config/teleop.yaml), the set-points
  a person holds, and how keys and joystick axes move them (pure functions)
* ``gamepad``    a gamepad or joystick read through evdev, as Joy axes and buttons
* ``nodes``      the `teleop_keyboard`, `teleop_joystick` and `teleop_gamepad` ROS nodes

Imports: ``sorts.sim`` (its units), the package face and the generated ROS
interfaces (and evdev).
"""
