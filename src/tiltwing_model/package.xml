<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tiltwing_model</name>
  <version>0.1.0</version>
  <description>Model of the tandem tilt-wing eVTOL: vehicle data schema, strip aerodynamics, propellers, air brake and gear loads, pseudo-control effectiveness, actuator limits. Used by the flight dynamics (the plant) and by the flight controller (its onboard model).</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>tiltwing_common</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
