<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tiltwing_station</name>
  <version>0.1.0</version>
  <description>Pilot station: a Foxglove WebSocket bridge of the live graph (every topic as ros2msg/CDR, client publishing on the pilot-input topics only) and the primary flight display in the browser.</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>tiltwing_msgs</exec_depend>
  <exec_depend>tiltwing_common</exec_depend>
  <exec_depend>force_feedback</exec_depend>
  <exec_depend>pilot_interface</exec_depend>
  <exec_depend>tiltwing_tools</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
