# Used by catkin_python_setup() to install the `sorts` Python package from src/.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

PACKAGES = ["sorts", "sorts.commands", "sorts.experiments", "sorts.intent", "sorts.maps", "sorts.pilot", "sorts.sim",
            "sorts.study", "sorts.teleop", "sorts.traffic", "sorts.viz"]

setup(**generate_distutils_setup(packages=PACKAGES, package_dir={"": "src"}))
