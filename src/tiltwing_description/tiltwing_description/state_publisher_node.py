"""state_publisher node: the aircraft in ROS viewers (rviz, Foxglove's 3D panel), from /fdm/state.

What robot_state_publisher and joint_state_publisher do together, for the state the fdm
publishes (robot_state_publisher is not installable here; the kinematics are
tiltwing_description.robot_model):

* ``robot_description`` (std_msgs/String, transient local): the URDF, once;
* ``/tf_static`` (tf2_msgs/TFMessage, transient local): map -> odom, map -> map_ned and the
  URDF's fixed joints (base_link -> base_link_frd, propellers, skids), once;
* ``/tf``: odom -> base_link (ENU/FLU, REP 103/105) and the moving joints (wing tilt, elevons,
  air brakes) at each published state's stamp;
* ``joint_states`` (sensor_msgs/JointState): the tilt, elevon and air-brake joints from the
  actual actuator positions in AircraftState.actuators;
* ``fdm/imu`` (sensor_msgs/Imu, base_link FLU): orientation, body rates, specific force.

Sub ``/fdm/state`` raw; a state is decoded and published only when its stamp has reached the next
slot of ``publish_rate_hz`` in simulation time (0: every state), so the node costs little however
fast a lockstep run goes. With ``use_sim_time`` its clock follows those states' stamps
(tiltwing_common.ros.clock_from_stamps), not /clock. The frames and conversions are in tiltwing_description.frames/convert.
"""

from __future__ import annotations

import os
import struct

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from tiltwing_common.params import Param, Schema
from tiltwing_common.ros import clock_from_stamps, declare_and_validate, publisher_qos, run_node

from .convert import dynamic_tf_message, imu_message, joint_state_message, static_tf_message
from .robot_model import JOINT_NAMES, moving_joints, parse_urdf

SCHEMA = Schema(
    "state_publisher",
    [
        Param(
            "publish_rate_hz",
            25.0,
            0.0,
            1000.0,
            "Hz",
            "rate of /tf, joint_states and fdm/imu in simulation time; 0 = every state of /fdm/state",
        ),
        Param("urdf_path", "", doc="URDF file; '' = share/tiltwing_description/urdf/tiltwing.urdf"),
    ],
)


def installed_urdf() -> str:
    """Path of the URDF installed with this package."""
    from ament_index_python.packages import get_package_share_directory

    return os.path.join(get_package_share_directory("tiltwing_description"), "urdf", "tiltwing.urdf")


def _stamp_s(data: bytes) -> float:
    """header.stamp (s) of serialized AircraftState: after the 4-byte encapsulation header, the
    stamp's int32 sec and uint32 nanosec in the byte order the header names."""
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec + 1e-9 * nanosec


class StatePublisherNode(Node):
    def __init__(self, **node_options) -> None:
        super().__init__("state_publisher", **node_options)
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import String
        from tf2_msgs.msg import TFMessage

        from tiltwing_msgs.msg import AircraftState

        p = declare_and_validate(self, SCHEMA)
        path = p["urdf_path"] or installed_urdf()
        with open(path, encoding="utf-8") as fh:
            self.urdf = fh.read()
        joints = parse_urdf(self.urdf)
        self.moving = moving_joints(joints)
        unknown = sorted({j.name for j in self.moving} - set(JOINT_NAMES))
        if unknown:
            self.get_logger().warn(f"URDF joints not driven by the state (held at 0): {', '.join(unknown)}")
        self.period_s = 0.0 if p["publish_rate_hz"] <= 0 else 1.0 / p["publish_rate_hz"]
        self.next_s = None
        self._state_cls = AircraftState
        latched = QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
        )
        self.pub_description = self.create_publisher(String, "robot_description", latched)
        self.pub_static = self.create_publisher(TFMessage, "/tf_static", latched)
        self.pub_tf = self.create_publisher(TFMessage, "/tf", publisher_qos())
        self.pub_joints = self.create_publisher(JointState, "joint_states", publisher_qos())
        self.pub_imu = self.create_publisher(Imu, "fdm/imu", publisher_qos())
        self.pub_description.publish(String(data=self.urdf))
        self.pub_static.publish(static_tf_message(joints, self.get_clock().now().to_msg()))
        self.create_subscription(
            AircraftState,
            "fdm/state",
            self.on_state,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
            raw=True,
        )
        # with use_sim_time the clock follows the published states' stamps, not /clock (one
        # delivery per fdm step fewer)
        self._set_time = clock_from_stamps(self)
        self.get_logger().info(
            f"publishing {len(joints)} URDF joints ({path}) at {p['publish_rate_hz']:g} Hz of simulation time"
        )

    def on_state(self, data: bytes) -> None:
        from rclpy.serialization import deserialize_message

        t = _stamp_s(data)
        if self.next_s is not None and t < self.next_s - 1e-9:
            if t < self.next_s - 2 * self.period_s - 1.0:  # time went back (a new run, a replay)
                self.next_s = None
            else:
                return
        # the next slot on the grid of publish_rate_hz; after a gap, one period after this state
        nxt = t if self.next_s is None else self.next_s + self.period_s
        self.next_s = nxt if nxt > t + 1e-9 else t + self.period_s
        state = deserialize_message(data, self._state_cls)
        self._set_time(state.header.stamp)
        self.pub_tf.publish(dynamic_tf_message(state, self.moving))
        self.pub_joints.publish(joint_state_message(state))
        self.pub_imu.publish(imu_message(state))


def main(argv=None) -> int:
    return run_node(StatePublisherNode, argv, executor="events")


if __name__ == "__main__":
    raise SystemExit(main())
