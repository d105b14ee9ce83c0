<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pd_spin_controller</name>
  <version>0.1.0</version>
  <description>A minimal external controller for tether_ros: a PD law on the tether's spin rate.</description>
  <maintainer email="tether_ros@example.invalid">tether_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>tether_msgs</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
