"""The reactive pilot model: an automated stand-in for a human pilot.

* ``profiles``  named pilot profiles (config/pilot_profiles.yaml): reaction
  time, spacing, compliance
* ``reactive``  the pilot: flies the traffic pattern like the traffic
  generator's pilots and reacts to the traffic it sees (spacing, go-arounds,
  right of way), one set-point answer per traffic picture
* ``node``      the `pilot_model` ROS node, flying the simulator's human aircraft

Imports: ``sorts.traffic`` (pattern routes, the generator's pilots and their
guidance), ``sorts.maps`` (the node's airport model), the package face and
the generated ROS interfaces.
"""
