"""FilterOutput <-> tiltwing_msgs/FcsCommand (field for field, SI units, radians), as message
objects or serialized (``*_cdr``: the lockstep chain publishes and takes bytes, tiltwing_common.cdr),
and the serialized tiltwing_msgs/Inceptor the command filter takes.

Imports the generated message module only, never rclpy; not imported by the package __init__, so
the pure core works without a built workspace.
"""

from __future__ import annotations

import numpy as np

from tiltwing_common.cdr import codec

from ..interfaces import FilterOutput


def _vec(msg_vec) -> np.ndarray:
    return np.array([msg_vec.x, msg_vec.y, msg_vec.z], dtype=float)


def _set_vec(msg_vec, v) -> None:
    msg_vec.x, msg_vec.y, msg_vec.z = (float(a) for a in v)


def filter_output_to_msg(out: FilterOutput, msg=None):
    """A tiltwing_msgs/FcsCommand holding ``out`` (header.stamp left for the caller)."""
    if msg is None:
        from tiltwing_msgs.msg import FcsCommand

        msg = FcsCommand()
    _set_vec(msg.v_c_d_mps, out.v_c_d_mps)
    _set_vec(msg.v_c_dot_d_mps2, out.v_c_dot_d_mps2)
    _set_vec(msg.euler_d_rad, out.euler_d_rad)
    _set_vec(msg.euler_dot_d_radps, out.euler_dot_d_radps)
    msg.channel_mode = [int(m) for m in out.channel_mode]
    msg.h_com_m = float(out.h_com_m)
    msg.h_dot_com_mps = float(out.h_dot_com_mps)
    msg.psi_dot_c_radps = float(out.psi_dot_c_radps)
    msg.phase = int(out.phase)
    msg.hat_funnel_eta = float(out.hat_funnel_eta)
    msg.stick_conditioned = [float(s) for s in out.stick_conditioned]
    msg.stick_released = bool(out.stick_released)
    return msg


def msg_to_filter_output(msg) -> FilterOutput:
    """The FilterOutput carried by a tiltwing_msgs/FcsCommand (t_s from header.stamp)."""
    st = msg.header.stamp
    return FilterOutput(
        t_s=st.sec + 1e-9 * st.nanosec,
        v_c_d_mps=_vec(msg.v_c_d_mps),
        v_c_dot_d_mps2=_vec(msg.v_c_dot_d_mps2),
        euler_d_rad=_vec(msg.euler_d_rad),
        euler_dot_d_radps=_vec(msg.euler_dot_d_radps),
        channel_mode=[int(m) for m in msg.channel_mode],
        h_com_m=msg.h_com_m,
        h_dot_com_mps=msg.h_dot_com_mps,
        psi_dot_c_radps=msg.psi_dot_c_radps,
        phase=int(msg.phase),
        hat_funnel_eta=msg.hat_funnel_eta,
        stick_conditioned=np.array(msg.stick_conditioned, dtype=float),
        stick_released=bool(msg.stick_released),
    )


def filter_output_to_cdr(out: FilterOutput, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/FcsCommand holding ``out``, stamped (sec, nanosec)."""
    return codec("tiltwing_msgs/msg/FcsCommand").encode(
        (
            sec,
            nanosec,
            "",
            *(float(a) for v in (out.v_c_d_mps, out.v_c_dot_d_mps2, out.euler_d_rad, out.euler_dot_d_radps) for a in v),
            *(int(m) for m in out.channel_mode),
            float(out.h_com_m),
            float(out.h_dot_com_mps),
            float(out.psi_dot_c_radps),
            int(out.phase),
            float(out.hat_funnel_eta),
            *(float(s) for s in out.stick_conditioned),
            bool(out.stick_released),
        )
    )


def filter_output_from_cdr(data) -> tuple[int, int, FilterOutput]:
    """(stamp sec, stamp nanosec, FilterOutput) of a serialized tiltwing_msgs/FcsCommand, the same
    values as msg_to_filter_output of the message. Raises tiltwing_common.cdr.CdrError."""
    v = codec("tiltwing_msgs/msg/FcsCommand").decode(data)
    return (
        v[0],
        v[1],
        FilterOutput(
            t_s=v[0] + 1e-9 * v[1],
            v_c_d_mps=np.array(v[3:6]),
            v_c_dot_d_mps2=np.array(v[6:9]),
            euler_d_rad=np.array(v[9:12]),
            euler_dot_d_radps=np.array(v[12:15]),
            channel_mode=list(v[15:21]),
            h_com_m=v[21],
            h_dot_com_mps=v[22],
            psi_dot_c_radps=v[23],
            phase=v[24],
            hat_funnel_eta=v[25],
            stick_conditioned=np.array(v[26:30]),
            stick_released=v[30],
        ),
    )


def inceptor_from_cdr(data) -> tuple[int, int, tuple[float, float, float, float], bool]:
    """(stamp sec, stamp nanosec, (dx, dy, dz, dh), hand_on) of a serialized tiltwing_msgs/Inceptor.
    Raises tiltwing_common.cdr.CdrError."""
    v = codec("tiltwing_msgs/msg/Inceptor").decode(data)
    return v[0], v[1], v[3:7], v[7]
