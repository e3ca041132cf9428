"""HandInput: the pilot's hand on the active side stick (mirrors tiltwing_msgs/PilotHand).

Per stick axis x (longitudinal, + forward), y (lateral, + right), z (yaw twist, + right) the hand
either applies a force (MODE_FORCE, N, + in the + deflection direction) or holds a position
(MODE_POSITION, deflection in [-1, 1]) through a grip of finite stiffness. ``hand_on = False``:
hand off the stick, which then returns to its zero point by itself. ``dh``: heave switch,
-1 sink, 0 hold, +1 climb. No rclpy here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["MODE_FORCE", "MODE_POSITION", "HandInput", "validate_hand"]

MODE_FORCE, MODE_POSITION = 0, 1


@dataclass
class HandInput:
    """What the hand does to the stick during one step (see module docstring for units)."""

    hand_on: bool = False
    mode: list = field(default_factory=lambda: [MODE_FORCE] * 3)
    force_n: list = field(default_factory=lambda: [0.0] * 3)
    position: list = field(default_factory=lambda: [0.0] * 3)
    dh: float = 0.0

    @classmethod
    def off(cls, dh: float = 0.0) -> HandInput:
        """Hand off the stick (heave switch left at ``dh``)."""
        return cls(hand_on=False, dh=dh)

    @classmethod
    def holding(cls, x: float = 0.0, y: float = 0.0, z: float = 0.0, dh: float = 0.0) -> HandInput:
        """Hand on, holding deflections x, y, z on every axis (MODE_POSITION)."""
        return cls(hand_on=True, mode=[MODE_POSITION] * 3, position=[x, y, z], dh=dh)


_MODES = (MODE_FORCE, MODE_POSITION)


def validate_hand(hand) -> None:
    """Raise ValueError naming the field when a HandInput-like value is unusable (NaN, bad mode).

    The common case (three modes, forces and positions, all valid) is checked in one pass; any
    failure there is handed to the field-by-field check, which names what is wrong."""
    try:
        m0, m1, m2 = hand.mode
        f0, f1, f2 = hand.force_n
        p0, p1, p2 = hand.position
        isfinite = math.isfinite
        if (
            int(m0) in _MODES
            and int(m1) in _MODES
            and int(m2) in _MODES
            and isfinite(f0)
            and isfinite(f1)
            and isfinite(f2)
            and isfinite(p0)
            and isfinite(p1)
            and isfinite(p2)
            and isfinite(hand.dh)
        ):
            return
    except (TypeError, ValueError):
        pass
    _validate_fields(hand)


def _validate_fields(hand) -> None:
    """validate_hand field by field: the first unusable field raises ValueError naming it."""
    for name in ("mode", "force_n", "position"):
        if len(getattr(hand, name)) != 3:
            raise ValueError(f"hand input: {name} needs 3 values (x, y, z)")
    for i, m in enumerate(hand.mode):
        if int(m) not in (MODE_FORCE, MODE_POSITION):
            raise ValueError(f"hand input: mode[{i}] = {m!r} is neither MODE_FORCE (0) nor MODE_POSITION (1)")
    for name in ("force_n", "position"):
        for i, v in enumerate(getattr(hand, name)):
            if not math.isfinite(float(v)):
                raise ValueError(f"hand input: {name}[{i}] = {v!r} is not finite")
    if not math.isfinite(float(hand.dh)):
        raise ValueError(f"hand input: dh = {hand.dh!r} is not finite")
