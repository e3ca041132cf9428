<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tiltwing_ocp</name>
  <version>0.1.0</version>
  <description>Optimal-control study of the tandem tilt-wing (sec:res:ocp): symbolic flight dynamics in CasADi, trapezoidal direct collocation solved by IPOPT, optima re-flown in the simulation.</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>tiltwing_common</exec_depend>
  <exec_depend>tiltwing_model</exec_depend>
  <exec_depend>tiltwing_fdm</exec_depend>
  <exec_depend>tiltwing_fcs</exec_depend>
  <exec_depend>force_feedback</exec_depend>
  <exec_depend>tiltwing_tools</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
