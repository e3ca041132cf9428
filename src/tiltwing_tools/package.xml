<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tiltwing_tools</name>
  <version>0.1.0</version>
  <description>How people run tiltwing: launch script, MCAP recorder and replay, topic and bag inspection, the in-process chain, plots and the main mission job, behind one tiltwing command (judging a run: tiltwing_eval).</description>
  <maintainer email="maintainers@tiltwing.dev">tiltwing maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>tiltwing_msgs</exec_depend>
  <exec_depend>tiltwing_common</exec_depend>
  <exec_depend>tiltwing_model</exec_depend>
  <exec_depend>tiltwing_fdm</exec_depend>
  <exec_depend>tiltwing_fcs</exec_depend>
  <exec_depend>pilot_interface</exec_depend>
  <exec_depend>tiltwing_eval</exec_depend>
  <exec_depend>force_feedback</exec_depend>
  <exec_depend>tiltwing_description</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- launch/tiltwing.launch.py (ros2 launch); tiltwing launch needs neither -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
