"""What people look at: rviz markers, plots, screenshots, and a run's event log.

* ``airport_markers`` rviz markers for the airport model
* ``traffic_markers`` rviz markers for the traffic picture
* ``plots``           matplotlib figures: airport, scenes, tracks, reference paths, cost map
* ``screenshot``      headless rviz screenshots (Xvfb)
* ``event_log``       a run's LCM event log: written by the nodes, read back
* ``replay``          re-draw a run from its event log

Imports: ``sorts.sim``, ``sorts.maps``, ``sorts.traffic``, the package face
and the generated ROS interfaces; never ``sorts.experiments``.
"""
