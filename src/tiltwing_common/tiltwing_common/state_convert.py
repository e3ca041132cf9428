"""Conversion between the fdm core and ROS messages (no rclpy import; message classes only).

* AircraftOutputs <-> tiltwing_msgs/AircraftState (outputs_to_state_msg, state_msg_to_outputs),
* u (15, tiltwing_common.actuator_layout) <-> tiltwing_msgs/ActuatorCommand,
* serialized tiltwing_msgs/AircraftState (CDR bytes of a raw subscription) -> AircraftOutputs
  (state_cdr_to_outputs: 10x cheaper than rclpy's deserialisation plus state_msg_to_outputs), and
  the serialized messages of the lockstep chain straight from and to the cores
  (outputs_to_state_cdr, actuator_cdr_to_u, u_to_actuator_cdr, clock_cdr; tiltwing_common.cdr
  says why the nodes publish and take bytes),
* AircraftOutputs -> nav_msgs/Odometry and a TF transform in the ROS convention (REP 103/105):
  world frame 'map' East-North-Up, child 'base_link' Forward-Left-Up, converted from N (NED) and
  B (FRD) used everywhere else.
"""
from __future__ import annotations

import struct

import numpy as np
from tiltwing_common.cdr import codec
from tiltwing_common.frames import ENU_FROM_NED, FLU_FROM_FRD, quaternion_xyzw, rotation_nb_matrix
from tiltwing_common.load_factor import v_b_dot_from_load_factor

from .actuator_layout import AIRBRAKE, ELEVON, N_U, THRUST, TILT
from .aircraft_state import AircraftOutputs

WORLD_FRAME, BODY_FRAME, NED_FRAME = "map", "base_link", "ned"


def stamp(t_s: float):
    """builtin_interfaces/Time of a simulation time in seconds (>= 0)."""
    from builtin_interfaces.msg import Time

    sec, nanosec = stamp_parts(t_s)
    return Time(sec=sec, nanosec=nanosec)


def stamp_parts(t_s: float) -> tuple[int, int]:
    """(sec, nanosec) of builtin_interfaces/Time for a simulation time in seconds (>= 0)."""
    ns = int(round(t_s * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def stamp_to_s(t) -> float:
    return t.sec + 1e-9 * t.nanosec


def _stamp(t):
    return stamp(t) if isinstance(t, (int, float)) else t


def _vec(msg, v) -> None:
    msg.x, msg.y, msg.z = float(v[0]), float(v[1]), float(v[2])


def _arr(msg) -> np.ndarray:
    return np.array([msg.x, msg.y, msg.z])


_STATE_VECTORS = ("r_n_m", "euler_rad", "v_b_mps", "omega_b_radps", "v_c_mps", "v_n_mps", "n_b")
_STATE_SCALARS = ("v_cas_mps", "v_tas_mps", "v_gnd_mps", "gamma_rad", "chi_rad", "alpha_rad",
                  "beta_rad", "altitude_m", "h_hat_m")


def outputs_to_state_msg(outputs: AircraftOutputs, stamp_t, msg=None):
    """tiltwing_msgs/AircraftState of the outputs; stamp_t: builtin_interfaces/Time or seconds.

    ``msg``: an AircraftState to fill in place (a node publishing every step keeps one, which
    spares building a dozen nested messages per step); a new one if None.
    """
    if msg is None:
        from tiltwing_msgs.msg import AircraftState

        msg = AircraftState()
        msg.header.frame_id = NED_FRAME
    o, m = outputs, msg
    m.header.stamp = _stamp(stamp_t)
    m.seq = int(o.seq)
    for name in _STATE_VECTORS:
        v = getattr(m, name)
        v.x, v.y, v.z = np.asarray(getattr(o, name), dtype=float).tolist()
    for name in _STATE_SCALARS:
        setattr(m, name, float(getattr(o, name)))
    m.on_ground = bool(o.on_ground)
    m.phase = int(o.phase)
    a = m.actuators
    a.header.stamp = m.header.stamp
    u = np.asarray(o.actuators, dtype=float)
    a.thrust_n, a.tilt_rad, a.elevon_rad = u[THRUST], u[TILT], u[ELEVON]   # copied by the setters
    a.airbrake_rad = float(u[AIRBRAKE])
    return m


def state_msg_to_outputs(msg) -> AircraftOutputs:
    """AircraftOutputs of a tiltwing_msgs/AircraftState. d v^B/dt (body-frame derivative) is
    recovered from n^B of eq:loadfactor by tiltwing_common.load_factor.v_b_dot_from_load_factor."""
    euler = _arr(msg.euler_rad)
    n_b, v_b, omega_b = _arr(msg.n_b), _arr(msg.v_b_mps), _arr(msg.omega_b_radps)
    a = msg.actuators
    u = np.concatenate([np.asarray(a.thrust_n, float), np.asarray(a.tilt_rad, float),
                        np.asarray(a.elevon_rad, float), [float(a.airbrake_rad)]])
    return AircraftOutputs(
        t_s=stamp_to_s(msg.header.stamp), seq=int(msg.seq), r_n_m=_arr(msg.r_n_m), euler_rad=euler,
        v_b_mps=v_b, omega_b_radps=omega_b, v_c_mps=_arr(msg.v_c_mps), v_n_mps=_arr(msg.v_n_mps),
        v_b_dot_mps2=v_b_dot_from_load_factor(n_b, omega_b, v_b, euler), n_b=n_b,
        v_cas_mps=msg.v_cas_mps, v_tas_mps=msg.v_tas_mps, v_gnd_mps=msg.v_gnd_mps,
        gamma_rad=msg.gamma_rad, chi_rad=msg.chi_rad, alpha_rad=msg.alpha_rad, beta_rad=msg.beta_rad,
        altitude_m=msg.altitude_m, h_hat_m=msg.h_hat_m, on_ground=bool(msg.on_ground),
        phase=int(msg.phase), actuators=u)


# CDR (XCDR1, as rmw writes it) of AircraftState: Header (int32 sec, uint32 nanosec, string frame_id),
# uint64 seq, 7 x 3 float64 vectors and 9 float64 scalars in .msg order, bool on_ground, uint8 phase,
# then ActuatorState: Header, float64[8] thrust, [2] tilt, [4] elevon, airbrake. Offsets count from
# the end of the 4-byte encapsulation header; the second byte of that header names the byte order.
_HDR = {"<": struct.Struct("<iII"), ">": struct.Struct(">iII")}
_BODY = {"<": struct.Struct("<Q30d?B"), ">": struct.Struct(">Q30d?B")}
_U = {"<": struct.Struct("<15d"), ">": struct.Struct(">15d")}


def _align(p, n):
    return (p + n - 1) & -n


def state_cdr_to_outputs(data: bytes) -> tuple[int, int, AircraftOutputs]:
    """(stamp sec, stamp nanosec, AircraftOutputs) of a serialized tiltwing_msgs/AircraftState,
    the same values as state_msg_to_outputs(deserialize_message(data)) (v_b_dot from eq:loadfactor
    likewise). The vector fields are views into one array: read them, do not resize them."""
    e = "<" if data[1] & 1 else ">"
    sec, nanosec, n = _HDR[e].unpack_from(data, 4)
    p = _align(12 + n, 8)
    body = _BODY[e].unpack_from(data, 4 + p)
    p = _align(p + _BODY[e].size, 4)
    _, _, n = _HDR[e].unpack_from(data, 4 + p)
    p = _align(p + 12 + n, 8)
    u = np.array(_U[e].unpack_from(data, 4 + p))
    v = np.array(body[1:31])
    euler, n_b = v[3:6], v[18:21]
    out = AircraftOutputs(
        t_s=sec + 1e-9 * nanosec, seq=body[0], r_n_m=v[0:3], euler_rad=euler, v_b_mps=v[6:9],
        omega_b_radps=v[9:12], v_c_mps=v[12:15], v_n_mps=v[15:18],
        v_b_dot_mps2=v_b_dot_from_load_factor(n_b, v[9:12], v[6:9], euler), n_b=n_b,
        v_cas_mps=body[22], v_tas_mps=body[23], v_gnd_mps=body[24], gamma_rad=body[25], chi_rad=body[26],
        alpha_rad=body[27], beta_rad=body[28], altitude_m=body[29], h_hat_m=body[30],
        on_ground=bool(body[31]), phase=int(body[32]), actuators=u)
    return sec, nanosec, out


def outputs_to_state_cdr(o: AircraftOutputs, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/AircraftState of the outputs (frame_id 'ned'), the same message as
    outputs_to_state_msg; the actuators' header carries the same stamp."""
    vec = []
    for name in _STATE_VECTORS:
        vec += np.asarray(getattr(o, name), dtype=float).tolist()
    return codec("tiltwing_msgs/msg/AircraftState").encode(
        (sec, nanosec, NED_FRAME, int(o.seq), *vec, *(float(getattr(o, n)) for n in _STATE_SCALARS),
         bool(o.on_ground), int(o.phase), sec, nanosec, "", *np.asarray(o.actuators, dtype=float).tolist()))


def clock_cdr(sec: int, nanosec: int) -> bytes:
    """Serialized rosgraph_msgs/Clock."""
    return codec("rosgraph_msgs/msg/Clock").encode((sec, nanosec))


def actuator_cdr_to_u(data) -> tuple[int, int, np.ndarray, int]:
    """(stamp sec, stamp nanosec, u (15, tiltwing_common.actuator_layout), state_seq) of a serialized
    tiltwing_msgs/ActuatorCommand (values not checked). Raises tiltwing_common.cdr.CdrError."""
    v = codec("tiltwing_msgs/msg/ActuatorCommand").decode(data)
    return v[0], v[1], np.array(v[3:18]), v[18]


def u_to_actuator_cdr(u, sec: int, nanosec: int, state_seq: int) -> bytes:
    """Serialized tiltwing_msgs/ActuatorCommand of u (15) answering AircraftState.seq == state_seq."""
    u = np.asarray(u, dtype=float)
    if u.shape != (N_U,):
        raise ValueError(f"u must have {N_U} entries (tiltwing_common.actuator_layout)")
    return codec("tiltwing_msgs/msg/ActuatorCommand").encode(
        (sec, nanosec, "", *u.tolist(), int(state_seq)))


def actuator_msg_to_u(msg) -> np.ndarray:
    """u (15, tiltwing_common.actuator_layout) of a tiltwing_msgs/ActuatorCommand (values not checked)."""
    return np.concatenate([np.asarray(msg.thrust_n, float), np.asarray(msg.tilt_rad, float),
                           np.asarray(msg.elevon_rad, float), [float(msg.airbrake_rad)]])


def u_to_actuator_msg(u, stamp_t, state_seq: int):
    """tiltwing_msgs/ActuatorCommand of u (15) answering AircraftState.seq == state_seq."""
    from tiltwing_msgs.msg import ActuatorCommand

    u = np.asarray(u, dtype=float)
    if u.shape != (N_U,):
        raise ValueError(f"u must have {N_U} entries (tiltwing_common.actuator_layout)")
    m = ActuatorCommand()
    m.header.stamp = _stamp(stamp_t)
    m.thrust_n, m.tilt_rad, m.elevon_rad = u[THRUST].copy(), u[TILT].copy(), u[ELEVON].copy()
    m.airbrake_rad = float(u[AIRBRAKE])
    m.state_seq = int(state_seq)
    return m


def ros_pose(outputs: AircraftOutputs) -> tuple[np.ndarray, tuple]:
    """(position ENU (3), orientation quaternion (x, y, z, w) of base_link FLU in map ENU)."""
    R = ENU_FROM_NED @ rotation_nb_matrix(outputs.euler_rad) @ FLU_FROM_FRD
    return ENU_FROM_NED @ np.asarray(outputs.r_n_m), quaternion_xyzw(R)


def outputs_to_odometry(outputs: AircraftOutputs, stamp_t):
    """nav_msgs/Odometry: pose of base_link (FLU) in map (ENU), twist in base_link."""
    from nav_msgs.msg import Odometry

    m = Odometry()
    m.header.stamp = _stamp(stamp_t)
    m.header.frame_id, m.child_frame_id = WORLD_FRAME, BODY_FRAME
    pos, q = ros_pose(outputs)
    _vec(m.pose.pose.position, pos)
    o = m.pose.pose.orientation
    o.x, o.y, o.z, o.w = q
    _vec(m.twist.twist.linear, FLU_FROM_FRD @ np.asarray(outputs.v_b_mps))
    _vec(m.twist.twist.angular, FLU_FROM_FRD @ np.asarray(outputs.omega_b_radps))
    return m


def outputs_to_transform(outputs: AircraftOutputs, stamp_t):
    """geometry_msgs/TransformStamped map -> base_link (for /tf)."""
    from geometry_msgs.msg import TransformStamped

    m = TransformStamped()
    m.header.stamp = _stamp(stamp_t)
    m.header.frame_id, m.child_frame_id = WORLD_FRAME, BODY_FRAME
    pos, q = ros_pose(outputs)
    _vec(m.transform.translation, pos)
    r = m.transform.rotation
    r.x, r.y, r.z, r.w = q
    return m
