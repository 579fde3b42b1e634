<?xml version="1.0"?>
<package format="3">
  <name>sorts</name>
  <version>0.1.0</version>
  <description>
    SoRTS (Social Robot Tree Search) for ROS 1: a Monte Carlo Tree Search
    planner guided by a learned intent model, FAA traffic-pattern reference
    paths and a traffic cost map, for an autonomous aircraft landing at a
    non-towered airport among human pilots.
  </description>
  <maintainer email="maintainers@sorts-ros.example.org">SoRTS-ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <build_depend>zlib</build_depend>
  <build_depend>pybind11-dev</build_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>roslib</depend>
  <depend>dynamic_reconfigure</depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
</package>
