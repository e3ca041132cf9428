"""Conversion between the aircraft-state interface and ROS messages (no rclpy import; message
classes only): the flight dynamics publishes what every other package decodes here.

* AircraftOutputs <-> tiltwing_msgs/AircraftState (outputs_to_state_msg, state_msg_to_outputs),
* u (15, tiltwing_common.actuator_layout) <-> tiltwing_msgs/ActuatorCommand,
* the serialized messages of the lockstep chain straight from and to the cores, each through
  its codec of tiltwing_common.cdr (state_cdr_to_outputs, outputs_to_state_cdr,
  actuator_cdr_to_u, u_to_actuator_cdr, clock_cdr; tiltwing_common.cdr says why the nodes
  publish and take bytes),
* AircraftOutputs -> nav_msgs/Odometry in the ROS convention (REP 103/105): frame 'odom'
  East-North-Up, child 'base_link' Forward-Left-Up, converted from N (NED) and B (FRD) used
  everywhere else. AircraftState's frame_id is 'map_ned', the NED frame of the TF tree that
  tiltwing_description's state_publisher publishes (map -> map_ned, map -> odom -> base_link).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .actuator_layout import AIRBRAKE, ELEVON, N_U, THRUST, TILT
from .aircraft_state import AircraftOutputs
from .cdr import codec
from .frames import ENU_FROM_NED, FLU_FROM_FRD, quaternion_xyzw, rotation_nb_matrix
from .load_factor import v_b_dot_from_load_factor

WORLD_FRAME, BODY_FRAME, NED_FRAME = "odom", "base_link", "map_ned"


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
_STATE_SCALARS = (
    "v_cas_mps",
    "v_tas_mps",
    "v_gnd_mps",
    "gamma_rad",
    "chi_rad",
    "alpha_rad",
    "beta_rad",
    "altitude_m",
    "h_hat_m",
)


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
    a.thrust_n, a.tilt_rad, a.elevon_rad = u[THRUST], u[TILT], u[ELEVON]  # copied by the setters
    a.airbrake_rad = float(u[AIRBRAKE])
    w = m.wind_n_mps
    w.x, w.y, w.z = np.asarray(o.wind_n_mps, dtype=float).tolist()
    m.power_kw, m.energy_kwh = float(o.power_kw), float(o.energy_kwh)
    return m


def state_msg_to_outputs(msg) -> AircraftOutputs:
    """AircraftOutputs of a tiltwing_msgs/AircraftState. d v^B/dt (body-frame derivative) is
    recovered from n^B of eq:loadfactor by tiltwing_common.load_factor.v_b_dot_from_load_factor."""
    euler = _arr(msg.euler_rad)
    n_b, v_b, omega_b = _arr(msg.n_b), _arr(msg.v_b_mps), _arr(msg.omega_b_radps)
    a = msg.actuators
    u = np.concatenate(
        [
            np.asarray(a.thrust_n, float),
            np.asarray(a.tilt_rad, float),
            np.asarray(a.elevon_rad, float),
            [float(a.airbrake_rad)],
        ]
    )
    return AircraftOutputs(
        t_s=stamp_to_s(msg.header.stamp),
        seq=int(msg.seq),
        r_n_m=_arr(msg.r_n_m),
        euler_rad=euler,
        v_b_mps=v_b,
        omega_b_radps=omega_b,
        v_c_mps=_arr(msg.v_c_mps),
        v_n_mps=_arr(msg.v_n_mps),
        v_b_dot_mps2=v_b_dot_from_load_factor(n_b, omega_b, v_b, euler),
        n_b=n_b,
        v_cas_mps=msg.v_cas_mps,
        v_tas_mps=msg.v_tas_mps,
        v_gnd_mps=msg.v_gnd_mps,
        gamma_rad=msg.gamma_rad,
        chi_rad=msg.chi_rad,
        alpha_rad=msg.alpha_rad,
        beta_rad=msg.beta_rad,
        altitude_m=msg.altitude_m,
        h_hat_m=msg.h_hat_m,
        on_ground=bool(msg.on_ground),
        phase=int(msg.phase),
        actuators=u,
        wind_n_mps=_arr(msg.wind_n_mps),
        power_kw=msg.power_kw,
        energy_kwh=msg.energy_kwh,
    )


_STATE_TYPE = "tiltwing_msgs/msg/AircraftState"


@cache
def _state_codec():
    """(codec, i_seq, i_vec, i_on_ground, i_u, i_wind, i_power) of AircraftState: the codec
    (tiltwing_common.cdr) and the positions in its flat values of seq, of r_n_m.x (the 21
    components of _STATE_VECTORS and the 9 _STATE_SCALARS follow in that order), of on_ground
    (phase follows), of actuators.thrust_n[0] (the 15 entries of u follow in actuator_layout
    order), of wind_n_mps.x (y, z follow) and of power_kw (energy_kwh follows). Checked against
    the message definition, so a reordered .msg fails here rather than decoding wrong fields."""
    c = codec(_STATE_TYPE)
    fields = [f"{v}.{a}" for v in _STATE_VECTORS for a in "xyz"] + list(_STATE_SCALARS) + ["on_ground", "phase"]
    i_vec, i_u, i_wind = c.index(fields[0]), c.index("actuators.thrust_n"), c.index("wind_n_mps.x")
    u_names = (
        [f"actuators.thrust_n[{k}]" for k in range(8)]
        + ["actuators.tilt_rad[0]", "actuators.tilt_rad[1]"]
        + [f"actuators.elevon_rad[{k}]" for k in range(4)]
        + ["actuators.airbrake_rad"]
    )
    if (
        c.names[:2] != ["header.stamp.sec", "header.stamp.nanosec"]
        or c.names[i_vec : i_vec + 32] != fields
        or c.names[i_u : i_u + N_U] != u_names
        or c.names[i_wind : i_wind + 3] != ["wind_n_mps.x", "wind_n_mps.y", "wind_n_mps.z"]
        or c.names[i_wind + 3 : i_wind + 5] != ["power_kw", "energy_kwh"]
    ):
        raise TypeError(f"{_STATE_TYPE} does not have the field order state_cdr_to_outputs reads")
    return c, c.index("seq"), i_vec, i_vec + 30, i_u, i_wind, i_wind + 3


def state_cdr_to_outputs(data) -> tuple[int, int, AircraftOutputs]:
    """(stamp sec, stamp nanosec, AircraftOutputs) of a serialized tiltwing_msgs/AircraftState,
    the same values as state_msg_to_outputs(deserialize_message(data)) (v_b_dot from eq:loadfactor
    likewise), decoded by the AircraftState codec of tiltwing_common.cdr. The vector fields are
    views into one array: read them, do not resize them. Raises tiltwing_common.cdr.CdrError."""
    c, i_seq, i_vec, i_gnd, i_u, i_wind, i_p = _state_codec()
    v = c.decode(data)
    a = np.array(v[i_vec : i_vec + 21])  # the 7 vectors in _STATE_VECTORS order
    r_n, euler, v_b, omega_b, v_c, v_n, n_b = a[0:3], a[3:6], a[6:9], a[9:12], a[12:15], a[15:18], a[18:21]
    (v_cas, v_tas, v_gnd, gamma, chi, alpha, beta, altitude, h_hat) = v[i_vec + 21 : i_vec + 30]
    out = AircraftOutputs(
        t_s=v[0] + 1e-9 * v[1],
        seq=v[i_seq],
        r_n_m=r_n,
        euler_rad=euler,
        v_b_mps=v_b,
        omega_b_radps=omega_b,
        v_c_mps=v_c,
        v_n_mps=v_n,
        v_b_dot_mps2=v_b_dot_from_load_factor(n_b, omega_b, v_b, euler),
        n_b=n_b,
        v_cas_mps=v_cas,
        v_tas_mps=v_tas,
        v_gnd_mps=v_gnd,
        gamma_rad=gamma,
        chi_rad=chi,
        alpha_rad=alpha,
        beta_rad=beta,
        altitude_m=altitude,
        h_hat_m=h_hat,
        on_ground=bool(v[i_gnd]),
        phase=int(v[i_gnd + 1]),
        actuators=np.array(v[i_u : i_u + N_U]),
        wind_n_mps=np.array(v[i_wind : i_wind + 3]),
        power_kw=v[i_p],
        energy_kwh=v[i_p + 1],
    )
    return v[0], v[1], out


def outputs_to_state_cdr(o: AircraftOutputs, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/AircraftState of the outputs (frame_id 'map_ned'), the same message as
    outputs_to_state_msg; the actuators' header carries the same stamp."""
    vec = []
    for name in _STATE_VECTORS:
        vec += np.asarray(getattr(o, name), dtype=float).tolist()
    return codec(_STATE_TYPE).encode(
        (
            sec,
            nanosec,
            NED_FRAME,
            int(o.seq),
            *vec,
            *(float(getattr(o, n)) for n in _STATE_SCALARS),
            bool(o.on_ground),
            int(o.phase),
            sec,
            nanosec,
            "",
            *np.asarray(o.actuators, dtype=float).tolist(),
            *np.asarray(o.wind_n_mps, dtype=float).tolist(),
            float(o.power_kw),
            float(o.energy_kwh),
        )
    )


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
    return codec("tiltwing_msgs/msg/ActuatorCommand").encode((sec, nanosec, "", *u.tolist(), int(state_seq)))


def actuator_msg_to_u(msg) -> np.ndarray:
    """u (15, tiltwing_common.actuator_layout) of a tiltwing_msgs/ActuatorCommand (values not checked)."""
    return np.concatenate(
        [
            np.asarray(msg.thrust_n, float),
            np.asarray(msg.tilt_rad, float),
            np.asarray(msg.elevon_rad, float),
            [float(msg.airbrake_rad)],
        ]
    )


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
    """(position ENU (3), orientation quaternion (x, y, z, w) of base_link FLU in odom ENU)."""
    R = ENU_FROM_NED @ rotation_nb_matrix(outputs.euler_rad) @ FLU_FROM_FRD
    return ENU_FROM_NED @ np.asarray(outputs.r_n_m), quaternion_xyzw(R)


def outputs_to_odometry(outputs: AircraftOutputs, stamp_t):
    """nav_msgs/Odometry: pose of base_link (FLU) in odom (ENU), twist in base_link."""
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
