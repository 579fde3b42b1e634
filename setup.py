# Used by catkin_python_setup() to install the `sorts` Python package from src/.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["sorts", "sorts.commands", "sorts.intent"], package_dir={"": "src"}))
