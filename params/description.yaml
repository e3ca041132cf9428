# The aircraft in ROS viewers: tiltwing_description's state_publisher (URDF, /tf, /tf_static,
# robot_description, joint_states, fdm/imu). Validated against
# tiltwing_description.state_publisher_node.SCHEMA (unit, range, meaning are declared there).
state_publisher:
  ros__parameters:
    publish_rate_hz: 25.0       # /tf, joint_states, fdm/imu in simulation time: smooth in a viewer at a
                                # quarter of the fdm's 100 Hz (lockstep runs several times faster than real time)
    urdf_path: ""               # '' = the URDF installed with tiltwing_description
