"""Flying an aircraft yourself: keyboard and joystick input to set-points.

* ``setpoints``  the teleop configuration (config/teleop.yaml), the set-points
  a person holds, and how keys and joystick axes move them (pure functions)
* ``nodes``      the `teleop_keyboard` and `teleop_joystick` ROS nodes

Imports: the package face and the generated ROS interfaces only.
"""
