<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tether_ros</name>
  <version>0.1.0</version>
  <description>
    Open simulator of motorised momentum exchange tethers (MMETs) as a ROS 2 subsystem: dynamics,
    capture-event and controller nodes, MCAP bag recording, replay and analysis, and the `tether`
    command-line tool.
  </description>
  <maintainer email="tether_ros@example.invalid">tether_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>rclpy</depend>
  <depend>tether_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>diagnostic_msgs</depend>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rmw_implementation</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-zstandard</exec_depend>
  <!-- mcap, mcap-ros2-support, rosbags and pydantic (v2; Ubuntu 24.04 packages v1) are taken from
       PyPI (pip), at the versions pinned in requirements/constraints.txt; they are not declared as
       rosdep keys here. -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
