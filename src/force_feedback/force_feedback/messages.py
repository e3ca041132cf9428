"""Message conversions of the active_stick node: PilotHand -> HandInput, stick -> Inceptor,
cue -> ForceFeedbackCue (tiltwing_msgs). Field meanings and units are those of the .msg files."""
from __future__ import annotations

from tiltwing_msgs.msg import ForceFeedbackCue, Inceptor

from .hand import HandInput

__all__ = ["hand_from_msg", "inceptor_msg", "cue_msg"]


def hand_from_msg(msg) -> HandInput:
    """HandInput from a tiltwing_msgs/PilotHand."""
    return HandInput(hand_on=bool(msg.hand_on), mode=[int(m) for m in msg.mode],
                     force_n=[float(f) for f in msg.force_n], position=[float(p) for p in msg.position],
                     dh=float(msg.dh))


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
