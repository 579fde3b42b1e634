"""SoRTS for ROS 1: social robot tree search for aircraft in shared airspace.

The compiled core (motion primitives, airport model) is ``sorts._core``; the
modules here wrap it for Python users, nodes and command-line tools.
"""

__version__ = "0.1.0"
