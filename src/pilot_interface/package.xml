<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pilot_interface</name>
  <version>0.1.0</version>
  <description>Pilot sources for tiltwing: scripted mission pilot (YAML), sensor_msgs/Joy and local joystick input, keyboard input.</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>tiltwing_msgs</exec_depend>
  <exec_depend>tiltwing_common</exec_depend>
  <exec_depend>force_feedback</exec_depend>
  <exec_depend>python3-evdev</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
