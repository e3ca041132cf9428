"""Messages of the state publisher (message classes only, no rclpy): TFMessage, JointState, Imu
from tiltwing_msgs/AircraftState, through the pure frames of tiltwing_description.frames and the
kinematics of tiltwing_description.robot_model.

The AircraftState is read field by field (r_n_m, euler_rad, omega_b_radps, n_b, actuators): this
package needs nothing of the flight dynamics but its message.
"""

from __future__ import annotations

import numpy as np

from .frames import (
    BASE_FRAME,
    ODOM_FRAME,
    orientation_enu_flu,
    position_enu,
    specific_force_flu_mps2,
    static_world_transforms,
    vector_flu,
)
from .robot_model import JOINT_NAMES, Joint, joint_positions, joint_transform


def transform_stamped(parent: str, child: str, translation, rotation, stamp):
    """geometry_msgs/TransformStamped of child in parent (rotation (x, y, z, w))."""
    from geometry_msgs.msg import TransformStamped

    m = TransformStamped()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, parent, child
    t = m.transform.translation
    t.x, t.y, t.z = (float(v) for v in translation)
    r = m.transform.rotation
    r.x, r.y, r.z, r.w = (float(v) for v in rotation)
    return m


def static_tf_message(joints: list[Joint], stamp):
    """tf2_msgs/TFMessage for /tf_static: map -> odom, map -> map_ned and every fixed joint of the
    URDF (what robot_state_publisher latches on /tf_static)."""
    from tf2_msgs.msg import TFMessage

    out = [transform_stamped(p, c, t, q, stamp) for p, c, t, q in static_world_transforms()]
    out += [transform_stamped(j.parent, j.child, *joint_transform(j), stamp) for j in joints if j.kind == "fixed"]
    return TFMessage(transforms=out)


def state_joint_positions(state) -> list[float]:
    """Positions of robot_model.JOINT_NAMES from AircraftState.actuators (actual positions)."""
    a = state.actuators
    return joint_positions(a.tilt_rad, a.elevon_rad, a.airbrake_rad)


def joint_state_message(state, names=JOINT_NAMES):
    """sensor_msgs/JointState of the tilt, elevon and air-brake joints at the state's stamp."""
    from sensor_msgs.msg import JointState

    m = JointState()
    m.header.stamp = state.header.stamp
    m.name = list(names)
    m.position = state_joint_positions(state)
    return m


def _arr(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def dynamic_tf_message(state, moving: list[Joint]):
    """tf2_msgs/TFMessage for /tf at the state's stamp: odom -> base_link (ENU/FLU, REP 105) and
    each moving URDF joint at its position from the actuators (joints not driven by the state
    stay at 0)."""
    from tf2_msgs.msg import TFMessage

    stamp = state.header.stamp
    q = orientation_enu_flu(_arr(state.euler_rad))
    out = [transform_stamped(ODOM_FRAME, BASE_FRAME, position_enu(_arr(state.r_n_m)), q, stamp)]
    pos = dict(zip(JOINT_NAMES, state_joint_positions(state)))
    out += [transform_stamped(j.parent, j.child, *joint_transform(j, pos.get(j.name, 0.0)), stamp) for j in moving]
    return TFMessage(transforms=out)


def imu_message(state, frame_id: str = BASE_FRAME):
    """sensor_msgs/Imu at the CG in base_link (FLU, REP 145): orientation of base_link in the ENU
    world, body rates omega^B and specific force n^B g (eq:loadfactor), both in FLU. The values
    are the simulation's truth: the covariances are left 0 (known), not -1 (not provided)."""
    from sensor_msgs.msg import Imu

    m = Imu()
    m.header.stamp, m.header.frame_id = state.header.stamp, frame_id
    o = m.orientation
    o.x, o.y, o.z, o.w = orientation_enu_flu(_arr(state.euler_rad))
    w = m.angular_velocity
    w.x, w.y, w.z = vector_flu(_arr(state.omega_b_radps)).tolist()
    a = m.linear_acceleration
    a.x, a.y, a.z = specific_force_flu_mps2(_arr(state.n_b)).tolist()
    return m
