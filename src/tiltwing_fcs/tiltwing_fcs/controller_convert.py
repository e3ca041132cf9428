"""ControllerStatusData -> tiltwing_msgs/ControllerStatus (field for field), as a message object or
serialized (status_to_cdr: the lockstep chain publishes bytes, tiltwing_common.cdr). No rclpy import."""

from __future__ import annotations


def status_to_msg(st, stamp, msg=None):
    """A ControllerStatus holding ``st`` (tiltwing_fcs.controller.ControllerStatusData)."""
    if msg is None:
        from tiltwing_msgs.msg import ControllerStatus

        msg = ControllerStatus()
    msg.header.stamp = stamp
    msg.state_seq = int(st.state_seq)
    msg.nu_desired = [float(v) for v in st.nu_desired]
    msg.nu_achieved = [float(v) for v in st.nu_achieved]
    msg.residual_norm = float(st.residual_norm)
    msg.solver_status = int(st.solver_status)
    msg.solver_status_text = str(st.solver_status_text)
    msg.iterations = int(st.iterations)
    msg.solve_time_s = float(st.solve_time_s)
    msg.hedge = [float(v) for v in st.hedge]
    msg.tilt_desired_rad = float(st.tilt_desired_rad)
    msg.pitch_support_rad = float(st.pitch_support_rad)
    msg.saturated = list(st.saturated)
    return msg


def status_to_cdr(st, sec: int, nanosec: int) -> bytes:
    """Serialized ControllerStatus holding ``st``, stamped (sec, nanosec); as status_to_msg."""
    from tiltwing_common.cdr import codec

    return codec("tiltwing_msgs/msg/ControllerStatus").encode(
        (
            sec,
            nanosec,
            "",
            int(st.state_seq),
            *(float(v) for v in st.nu_desired),
            *(float(v) for v in st.nu_achieved),
            float(st.residual_norm),
            int(st.solver_status),
            str(st.solver_status_text),
            int(st.iterations),
            float(st.solve_time_s),
            *(float(v) for v in st.hedge),
            float(st.tilt_desired_rad),
            float(st.pitch_support_rad),
            tuple(str(s) for s in st.saturated),
        )
    )


def stamp_ns(stamp) -> int:
    """builtin_interfaces/Time as integer nanoseconds (exact pairing key)."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
