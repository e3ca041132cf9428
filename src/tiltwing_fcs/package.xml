<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tiltwing_fcs</name>
  <version>0.1.0</version>
  <description>Flight control of the tandem tilt-wing: pilot command filters, reference models, hybrid NDI, OSQP control allocation, the onboard model; the command_filter and controller nodes.</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-osqp</exec_depend>
  <exec_depend>tiltwing_msgs</exec_depend>
  <exec_depend>tiltwing_common</exec_depend>
  <exec_depend>tiltwing_model</exec_depend>
  <exec_depend>tiltwing_fdm</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
