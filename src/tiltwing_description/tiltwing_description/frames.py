"""Frames of the aircraft in the ROS conventions (REP 103, REP 105), from the NED/FRD state.

The flight dynamics work in N (North-East-Down, origin on the ground at the start) and B (body:
x forward, y right, z down, origin at the centre of gravity); sec:fdm, eq:sys6dof. ROS tools
expect East-North-Up world frames and Forward-Left-Up body frames (REP 103), and the frame tree
of REP 105. The tree published here:

    map ──(static, identity)──> odom ──(/tf)──> base_link (FLU, at the CG) ──> URDF links
     └──(static)──> map_ned (NED, the frame of AircraftState.r_n_m)
                                  base_link ──(static, URDF)──> base_link_frd (FRD, body frame B)

``map_ned`` and ``base_link_frd`` follow REP 103's suffix convention for frames that are not
ENU/FLU. ``map -> odom`` is the identity: the simulation has no drift between the two. Every
function here is pure numpy; quaternions are (x, y, z, w) as in geometry_msgs/Quaternion.
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_common.frames import ENU_FROM_NED, FLU_FROM_FRD, G_MPS2

MAP_FRAME, ODOM_FRAME, BASE_FRAME = "map", "odom", "base_link"
MAP_NED_FRAME, BASE_FRD_FRAME = "map_ned", "base_link_frd"

# ENU_FROM_NED and FLU_FROM_FRD (each its own inverse) are tiltwing_common.frames'
_S = math.sqrt(0.5)
# orientation of map_ned in map: a half turn about the axis (1, 1, 0)/sqrt 2, R = ENU_FROM_NED
Q_MAP_NED = (_S, _S, 0.0, 0.0)
# orientation of base_link_frd in base_link: a half turn about x, R = FLU_FROM_FRD
Q_BASE_FRD = (1.0, 0.0, 0.0, 0.0)


def quat_multiply(a, b) -> tuple[float, float, float, float]:
    """Hamilton product a * b of (x, y, z, w) quaternions (rotation b first, then a)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def quat_from_euler_zyx(roll_rad: float, pitch_rad: float, yaw_rad: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll): the aircraft Euler angles of eq:sys6dof
    (N to B), and also URDF's fixed-axis rpy, which is the same product."""
    cr, sr = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    cp, sp = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def quat_from_axis_angle(axis, angle_rad: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by angle_rad about the unit vector axis (normalised here)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    s = math.sin(0.5 * angle_rad)
    return (float(a[0] * s), float(a[1] * s), float(a[2] * s), math.cos(0.5 * angle_rad))


def quat_to_matrix(q) -> np.ndarray:
    """3x3 rotation matrix of a unit (x, y, z, w) quaternion (columns: child axes in the parent)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def position_enu(r_n_m) -> np.ndarray:
    """Position in map/odom (ENU, m) of a position in N (NED, m): (east, north, up)."""
    return ENU_FROM_NED @ np.asarray(r_n_m, dtype=float)


def orientation_enu_flu(euler_rad) -> tuple[float, float, float, float]:
    """Orientation (x, y, z, w) of base_link (FLU) in odom (ENU) for the Euler angles (phi,
    theta, psi) of B in N (eq:sys6dof): q_ENU<-NED * q_NB * q_FRD<-FLU. In ROS roll-pitch-yaw this
    is (phi, -theta, pi/2 - psi): heading north (psi 0) is ENU yaw 90 deg, east is 0 deg."""
    q_nb = quat_from_euler_zyx(*(float(a) for a in euler_rad))
    q = quat_multiply(quat_multiply(Q_MAP_NED, q_nb), Q_BASE_FRD)
    return q if q[3] >= 0.0 else tuple(-c for c in q)  # one hemisphere: w >= 0


def vector_flu(v_b) -> np.ndarray:
    """A body-frame vector (B, FRD) in base_link (FLU): y and z change sign."""
    return FLU_FROM_FRD @ np.asarray(v_b, dtype=float)


def specific_force_flu_mps2(n_b) -> np.ndarray:
    """What an accelerometer at the CG measures (sensor_msgs/Imu.linear_acceleration, REP 145),
    m/s^2 in base_link (FLU): the load factor n^B of eq:loadfactor (FRD, units of g) times g.
    At rest n^B = (0, 0, -1), so the result is (0, 0, +g): up."""
    return vector_flu(np.asarray(n_b, dtype=float) * G_MPS2)


def static_world_transforms() -> list[tuple[str, str, tuple, tuple]]:
    """The world frames' static transforms as (parent, child, translation (3), rotation (x, y, z,
    w)): map -> odom (identity) and map -> map_ned (ENU to NED, same origin). base_link ->
    base_link_frd is a fixed joint of the URDF (tiltwing_description.robot_model)."""
    return [
        (MAP_FRAME, ODOM_FRAME, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
        (MAP_FRAME, MAP_NED_FRAME, (0.0, 0.0, 0.0), Q_MAP_NED),
    ]
