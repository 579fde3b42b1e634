"""SoRTS for ROS 1: social robot tree search for aircraft in shared airspace.

One subpackage per part of the system; imports point down this list only:

* ``sorts.commands``    the `sorts` command line (``sorts.cli`` is its parser)
* ``sorts.experiments`` self-play episodes, their judge, the sweep and its report
* ``sorts.viz``         rviz markers, plots, screenshots, the event log and its replay
* ``sorts.teleop``      flying an aircraft yourself: keyboard and joystick to set-points
* ``sorts.sim``, ``sorts.intent``  the flight simulator; the learned intent model (p_theta)
* ``sorts.maps``        the guidance artefacts: airport, primitives, reference paths, cost map
* ``sorts.traffic``     TrajAir data, pilot models, the traffic generator
* the package face: ``sorts._core`` (the compiled C++ core) and ``sorts.paths``
  (where config/ lives); ``sorts.msg`` / ``sorts.srv`` are the generated ROS
  interfaces.
"""

__version__ = "0.1.0"
