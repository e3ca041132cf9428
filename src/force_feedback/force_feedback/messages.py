"""Message conversions of the active_stick node: PilotHand -> HandInput, stick -> Inceptor,
cue -> ForceFeedbackCue (tiltwing_msgs), as message objects or serialized (``*_cdr``: the lockstep
chain publishes and takes bytes, tiltwing_common.cdr). Field meanings and units are those of the
.msg files."""

from __future__ import annotations

from tiltwing_common.cdr import codec
from tiltwing_msgs.msg import FcsCommand, ForceFeedbackCue, Inceptor, PilotHand

from .hand import HandInput

__all__ = [
    "hand_from_msg",
    "inceptor_msg",
    "cue_msg",
    "hand_from_cdr",
    "stamped_hand_from_cdr",
    "inceptor_cdr",
    "cue_cdr",
    "forward_accel_from_cdr",
]
_A_X = codec(FcsCommand).index("v_c_dot_d_mps2.x")


def hand_from_msg(msg) -> HandInput:
    """HandInput from a tiltwing_msgs/PilotHand."""
    return HandInput(
        hand_on=bool(msg.hand_on),
        mode=[int(m) for m in msg.mode],
        force_n=[float(f) for f in msg.force_n],
        position=[float(p) for p in msg.position],
        dh=float(msg.dh),
    )


def inceptor_msg(deflection, dh: float, hand_on: bool, stamp) -> Inceptor:
    """tiltwing_msgs/Inceptor from stick deflections [dx, dy, dz] and the heave switch."""
    m = Inceptor()
    m.header.stamp = stamp
    m.dx, m.dy, m.dz = (float(d) for d in deflection)
    m.dh = float(dh)
    m.hand_on = bool(hand_on)
    return m


def cue_msg(zero_point, resistance, base_resistance: float, stamp) -> ForceFeedbackCue:
    m = ForceFeedbackCue()
    m.header.stamp = stamp
    m.zero_point = [float(v) for v in zero_point]
    m.resistance = [float(v) for v in resistance]
    m.base_resistance = float(base_resistance)
    return m


def hand_from_cdr(data) -> HandInput:
    """HandInput from a serialized tiltwing_msgs/PilotHand (the values of hand_from_msg).
    Raises tiltwing_common.cdr.CdrError."""
    return stamped_hand_from_cdr(data)[1]


def stamped_hand_from_cdr(data) -> tuple[int, HandInput]:
    """(header stamp in integer nanoseconds, HandInput) from a serialized tiltwing_msgs/PilotHand.
    Raises tiltwing_common.cdr.CdrError."""
    v = codec(PilotHand).decode(data)
    hand = HandInput(hand_on=v[3], mode=list(v[4:7]), force_n=list(v[7:10]), position=list(v[10:13]), dh=v[13])
    return int(v[0]) * 1_000_000_000 + int(v[1]), hand


def forward_accel_from_cdr(data) -> float:
    """v_c_dot_d_mps2.x (commanded forward acceleration in C, m/s^2) of a serialized FcsCommand."""
    return codec(FcsCommand).decode(data)[_A_X]


def inceptor_cdr(deflection, dh: float, hand_on: bool, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/Inceptor (as inceptor_msg), stamped (sec, nanosec)."""
    dx, dy, dz = (float(d) for d in deflection)
    return codec(Inceptor).encode((sec, nanosec, "", dx, dy, dz, float(dh), bool(hand_on)))


def cue_cdr(zero_point, resistance, base_resistance: float, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/ForceFeedbackCue (as cue_msg), stamped (sec, nanosec)."""
    return codec(ForceFeedbackCue).encode(
        (sec, nanosec, "", *(float(v) for v in zero_point), *(float(v) for v in resistance), float(base_resistance))
    )
