"""Robot model of the tandem tilt-wing (URDF), its frames in the ROS conventions (REP 103/105)
and the state publisher node: /tf, /tf_static, /robot_description, /joint_states, fdm/imu."""
