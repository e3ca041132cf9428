"""Parameter schemas of the pilot nodes (params/pilot.yaml): scripted_pilot, recorded_pilot,
joy_pilot, joystick_pilot, keyboard_pilot. No rclpy here."""

from __future__ import annotations

from force_feedback.evdev_bridge import EVDEV_PARAMS
from tiltwing_common.lockstep import PARTNER_PARAMS
from tiltwing_common.params import Param, Schema

from .joy_mapping import JOY_PARAMS
from .keyboard import KEYBOARD_PARAMS

__all__ = ["SCRIPTED_SCHEMA", "RECORDED_SCHEMA", "JOY_SCHEMA", "JOYSTICK_SCHEMA", "KEYBOARD_SCHEMA"]

RATE = Param("rate_hz", 50.0, 1.0, 1000.0, "Hz", "rate of /pilot/hand (simulation time)")

SCRIPTED_SCHEMA = Schema(
    "scripted_pilot",
    [
        RATE,
        Param("script_path", "", doc="mission script (YAML); empty: params/missions/paper_mission.yaml"),
        Param("exit_when_done", False, doc="exit when the script ends: 0 complete, 1 when a segment timed out"),
        *PARTNER_PARAMS,
    ],
)
RECORDED_SCHEMA = Schema(
    "recorded_pilot",
    [
        RATE,
        Param(
            "hand_path",
            "",
            doc="hand recording to fly (CSV of pilot_interface.recorded_pilot, written by tiltwing refly)",
        ),
        Param("exit_when_done", False, doc="exit 0 once simulation time has passed the recording's last sample"),
        *PARTNER_PARAMS,
    ],
)
JOY_SCHEMA = Schema("joy_pilot", [RATE] + JOY_PARAMS)
_DEVICE = [
    p
    for p in EVDEV_PARAMS
    if p.name
    in (
        "evdev.device_path",
        "evdev.axis_x",
        "evdev.axis_y",
        "evdev.axis_z",
        "evdev.axis_heave",
        "evdev.sign_x",
        "evdev.sign_y",
        "evdev.sign_z",
        "evdev.sign_heave",
    )
]
JOYSTICK_SCHEMA = Schema("joystick_pilot", [RATE] + _DEVICE)
KEYBOARD_SCHEMA = Schema("keyboard_pilot", [RATE] + KEYBOARD_PARAMS)
