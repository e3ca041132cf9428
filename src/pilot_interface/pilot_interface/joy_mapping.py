"""Joystick axes and buttons (the sensor_msgs/Joy convention of the ROS ``joy`` package) to the
pilot's hand on the active stick (tab:inceptor_assignment: x, y, z stick axes and the heave switch).

``joy`` reports axes in [-1, 1] (a stick pushed forward or to the left is usually +1) and buttons
as 0/1. The mapping parameters pick one axis index per stick axis and a scale (its sign turns the
axis around), and either two buttons or one axis (a hat) for the heave switch. The hand holds the
joystick's position (MODE_POSITION); a ``button_release`` held down takes the hand off the stick.
No rclpy here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from force_feedback.hand import MODE_POSITION, HandInput
from tiltwing_common.params import Param

__all__ = ["JOY_PARAMS", "JoyMappingError", "joy_to_hand"]

JOY_PARAMS = [
    Param("joy.axis_x", 1, -1, 63, "", "Joy axis index for the longitudinal stick x (+ forward); -1 unused"),
    Param("joy.axis_y", 0, -1, 63, "", "Joy axis index for the lateral stick y (+ right); -1 unused"),
    Param("joy.axis_z", 2, -1, 63, "", "Joy axis index for the yaw twist z (+ right); -1 unused"),
    Param("joy.scale_x", 1.0, -10.0, 10.0, "", "factor on axis_x (negative flips it)"),
    Param("joy.scale_y", -1.0, -10.0, 10.0, "", "factor on axis_y (joy: left is +, stick y: right is +)"),
    Param("joy.scale_z", -1.0, -10.0, 10.0, "", "factor on axis_z (joy: twist left is +)"),
    Param("joy.button_climb", 4, -1, 127, "", "button for heave +1 (climb) while held; -1 unused"),
    Param("joy.button_sink", 2, -1, 127, "", "button for heave -1 (sink) while held; -1 unused"),
    Param("joy.axis_heave", -1, -1, 63, "", "axis (e.g. a hat) for the heave switch instead of buttons; -1 unused"),
    Param("joy.scale_heave", 1.0, -10.0, 10.0, "", "factor on axis_heave (+ = climb)"),
    Param("joy.button_release", -1, -1, 127, "", "button that takes the hand off the stick while held; -1 unused"),
]


class JoyMappingError(ValueError):
    """The Joy message does not hold an axis or button the mapping asks for."""


def _axis(axes: Sequence[float], index: int, name: str) -> float:
    if index < 0:
        return 0.0
    if index >= len(axes):
        raise JoyMappingError(f"{name} = {index}, but the Joy message has only {len(axes)} axes")
    v = float(axes[index])
    return v if math.isfinite(v) else 0.0


def _button(buttons: Sequence[int], index: int, name: str) -> bool:
    if index < 0:
        return False
    if index >= len(buttons):
        raise JoyMappingError(f"{name} = {index}, but the Joy message has only {len(buttons)} buttons")
    return bool(buttons[index])


def joy_to_hand(axes: Sequence[float], buttons: Sequence[int], p: Mapping[str, Any]) -> HandInput:
    """HandInput (position mode, deflections clipped to [-1, 1], dh in {-1, 0, 1}) from Joy axes
    and buttons with the JOY_PARAMS mapping ``p``. Raises JoyMappingError naming the parameter."""
    pos = []
    for a in "xyz":
        v = p[f"joy.scale_{a}"] * _axis(axes, p[f"joy.axis_{a}"], f"joy.axis_{a}")
        pos.append(max(-1.0, min(1.0, v)))
    climb = _button(buttons, p["joy.button_climb"], "joy.button_climb")
    sink = _button(buttons, p["joy.button_sink"], "joy.button_sink")
    dh = float(climb) - float(sink)
    if p["joy.axis_heave"] >= 0 and dh == 0.0:
        h = p["joy.scale_heave"] * _axis(axes, p["joy.axis_heave"], "joy.axis_heave")
        dh = 1.0 if h >= 0.5 else -1.0 if h <= -0.5 else 0.0
    released = _button(buttons, p["joy.button_release"], "joy.button_release")
    return HandInput(hand_on=not released, mode=[MODE_POSITION] * 3, position=pos, dh=dh)
