"""The airport model (config/airport.yaml), parsed by the C++ core."""

import yaml

from sorts import _core
from sorts.paths import config_path

Airport = _core.Airport


def load(path=None):
    """Load the airport model from a YAML file (default: the package's airport.yaml)."""
    return _core.load_airport(path or config_path("airport.yaml"))


def from_dict(values, source="<dict>"):
    """Parse an airport model held as a dict, e.g. the rosparams under /airport."""
    return _core.airport_from_yaml(yaml.safe_dump({"airport": values}), source)


def from_rosparam(namespace="/airport"):
    """The airport model a launch file loaded as rosparams (see launch/airport.launch)."""
    import rospy  # only nodes need ROS

    if not rospy.has_param(namespace):
        raise RuntimeError(
            "rosparam %s is not set: load config/airport.yaml there in the launch file" % namespace)
    return from_dict(rospy.get_param(namespace), "rosparam " + namespace)
