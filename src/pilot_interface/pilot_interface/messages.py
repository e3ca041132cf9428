"""Message conversions of the pilot nodes: HandInput -> tiltwing_msgs/PilotHand (fields and units as
in the .msg file)."""

from __future__ import annotations

from tiltwing_msgs.msg import PilotHand

__all__ = ["hand_to_msg", "hand_to_cdr"]


def hand_to_msg(hand, stamp) -> PilotHand:
    m = PilotHand()
    m.header.stamp = stamp
    m.hand_on = bool(hand.hand_on)
    m.mode = [int(v) for v in hand.mode]
    m.force_n = [float(v) for v in hand.force_n]
    m.position = [float(v) for v in hand.position]
    m.dh = float(hand.dh)
    return m


def hand_to_cdr(hand, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/PilotHand (as hand_to_msg), stamped (sec, nanosec); the scripted
    pilot publishes bytes on the lockstep chain (tiltwing_common.cdr says why)."""
    from tiltwing_common.cdr import codec

    return codec(PilotHand).encode(
        (
            sec,
            nanosec,
            "",
            bool(hand.hand_on),
            *(int(v) for v in hand.mode),
            *(float(v) for v in hand.force_n),
            *(float(v) for v in hand.position),
            float(hand.dh),
        )
    )
