"""Linux force-feedback joystick bridge (evdev) for the active side stick (Force-Feedback subsection).

The cue (zero point delta_0 and resistance R per axis, plus the base resistance r_0) is rendered by
the device's own spring effect (FF_SPRING) and a constant damper (FF_DAMPER). Linux condition
effects act on the device X and Y axes only, so the stick axes x and y are rendered; the yaw twist z
has no law in the paper (delta_0,z = R_z = 0) and is read but not rendered.

Mapping (pure functions, tested): per rendered axis with sign s (stick axis to device axis),
    center           = round(s delta_0 * 32767)                   (s16)
    left/right_coeff = round((r_0 + (1 - r_0) R) * coeff_max * 32767)   (s16, stiffness as in the
                       virtual stick: it grows with R on top of the base resistance)
    left/right_saturation = round(saturation * 65535)             (u16)
Effects are re-uploaded only when a value changed by more than ``evdev.upload_tolerance`` of its
range and at most once per ``evdev.min_upload_interval_s`` (UploadLimiter), because each upload is
an ioctl the device driver may process slowly. The device part (find_ff_joystick, EvdevStick) needs
a real /dev/input/event* device.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tiltwing_common.params import Param

__all__ = [
    "EVDEV_PARAMS",
    "NoDeviceError",
    "condition_params",
    "spring_conditions",
    "damper_conditions",
    "make_effect",
    "UploadLimiter",
    "normalise_axis",
    "find_joystick",
    "EvdevStick",
]

S16, U16 = 32767, 65535
AXIS_NAMES = (
    "ABS_X",
    "ABS_Y",
    "ABS_Z",
    "ABS_RX",
    "ABS_RY",
    "ABS_RZ",
    "ABS_THROTTLE",
    "ABS_RUDDER",
    "ABS_HAT0X",
    "ABS_HAT0Y",
    "none",
)
EVDEV_PARAMS = [
    Param("evdev.device_path", "", doc="event device of the stick, e.g. /dev/input/event5; empty: first one found"),
    Param("evdev.axis_x", "ABS_Y", choices=AXIS_NAMES, doc="device axis of stick x (longitudinal)"),
    Param("evdev.axis_y", "ABS_X", choices=AXIS_NAMES, doc="device axis of stick y (lateral)"),
    Param("evdev.axis_z", "ABS_RZ", choices=AXIS_NAMES, doc="device axis of the yaw twist z"),
    Param("evdev.axis_heave", "ABS_HAT0Y", choices=AXIS_NAMES, doc="device axis of the heave switch (hat)"),
    Param("evdev.sign_x", -1.0, -1.0, 1.0, "", "device-to-stick sign of x (ABS_Y grows when pulled back)"),
    Param("evdev.sign_y", 1.0, -1.0, 1.0, "", "device-to-stick sign of y"),
    Param("evdev.sign_z", 1.0, -1.0, 1.0, "", "device-to-stick sign of z"),
    Param("evdev.sign_heave", -1.0, -1.0, 1.0, "", "device-to-switch sign of heave (hat up is negative)"),
    Param(
        "evdev.coeff_max", 1.0, 0.0, 1.0, "", "spring coefficient at full resistance, fraction of the device maximum"
    ),
    Param("evdev.saturation", 1.0, 0.0, 1.0, "", "spring force saturation, fraction of the device maximum"),
    Param("evdev.damper_coeff", 0.2, 0.0, 1.0, "", "damper coefficient, fraction of the device maximum"),
    Param("evdev.min_upload_interval_s", 0.05, 0.0, 10.0, "s", "shortest time between two effect uploads"),
    Param("evdev.upload_tolerance", 0.005, 0.0, 1.0, "", "change (fraction of range) that triggers an upload"),
]


class NoDeviceError(RuntimeError):
    """No (force-feedback) joystick could be opened; the message says what was looked at."""


def _s16(x: float) -> int:
    return int(max(-S16, min(S16, round(x * S16))))


def _u16(x: float) -> int:
    return int(max(0, min(U16, round(x * U16))))


def condition_params(
    zero_point: float, resistance: float, base_resistance: float, sign: float, coeff_max: float, saturation: float
) -> dict:
    """ff_condition_effect fields of one axis for the spring rendering delta_0 and R (see module doc)."""
    d0 = max(-1.0, min(1.0, zero_point)) if math.isfinite(zero_point) else 0.0
    r = max(0.0, min(1.0, resistance)) if math.isfinite(resistance) else 1.0
    coeff = _s16((base_resistance + (1.0 - base_resistance) * r) * coeff_max)
    sat = _u16(saturation)
    return {
        "center": _s16(sign * d0),
        "left_coeff": coeff,
        "right_coeff": coeff,
        "left_saturation": sat,
        "right_saturation": sat,
        "deadband": 0,
    }


def spring_conditions(
    zero_point: Sequence[float], resistance: Sequence[float], base_resistance: float, p: Mapping[str, Any]
) -> list[dict]:
    """[device X condition, device Y condition] of FF_SPRING for the stick cue; a device axis with no
    stick axis mapped to it gets a centred spring at base stiffness."""
    out = [
        condition_params(0.0, 0.0, base_resistance, 1.0, p["evdev.coeff_max"], p["evdev.saturation"]) for _ in range(2)
    ]
    for i, a in enumerate("xyz"):
        dev = p[f"evdev.axis_{a}"]
        if dev in ("ABS_X", "ABS_Y"):
            out[0 if dev == "ABS_X" else 1] = condition_params(
                zero_point[i],
                resistance[i],
                base_resistance,
                p[f"evdev.sign_{a}"],
                p["evdev.coeff_max"],
                p["evdev.saturation"],
            )
    return out


def damper_conditions(p: Mapping[str, Any]) -> list[dict]:
    """[device X, device Y] conditions of the constant FF_DAMPER."""
    c = _s16(p["evdev.damper_coeff"])
    return [
        {"center": 0, "left_coeff": c, "right_coeff": c, "left_saturation": U16, "right_saturation": U16, "deadband": 0}
        for _ in range(2)
    ]


def make_effect(effect_type: int, conditions: Sequence[Mapping[str, int]], effect_id: int = -1):
    """evdev.ff.Effect of a condition type (FF_SPRING, FF_DAMPER) playing until stopped."""
    from evdev import ff

    # replay length 0: play until stopped (how the kernel's ff-memless and common drivers read it)
    eff = ff.Effect(effect_type, effect_id, 0, ff.Trigger(0, 0), ff.Replay(0, 0))
    for k, c in enumerate(conditions):
        eff.u.ff_condition_effect[k] = ff.Condition(
            c["right_saturation"], c["left_saturation"], c["right_coeff"], c["left_coeff"], c["deadband"], c["center"]
        )
    return eff


@dataclass
class UploadLimiter:
    """Decides when to re-upload an effect: on a change beyond ``tolerance`` (fraction of the
    s16/u16 range) and not within ``min_interval_s`` of the previous upload."""

    min_interval_s: float = 0.05
    tolerance: float = 0.005
    _last_t: float | None = None
    _last: tuple | None = None

    def due(self, t_s: float, values: Sequence[Mapping[str, int]]) -> bool:
        flat = tuple(
            v
            for c in values
            for v in (c["center"], c["left_coeff"], c["right_coeff"], c["left_saturation"], c["right_saturation"])
        )
        if self._last is not None:
            if max(abs(a - b) for a, b in zip(flat, self._last)) <= self.tolerance * S16:
                return False
            if t_s - self._last_t < self.min_interval_s:
                return False
        self._last_t, self._last = t_s, flat
        return True


def normalise_axis(value: int, lo: int, hi: int, sign: float = 1.0) -> float:
    """Raw evdev axis value in [lo, hi] to a deflection in [-1, 1] (times sign)."""
    if hi <= lo:
        return 0.0
    x = 2.0 * (value - lo) / (hi - lo) - 1.0
    return max(-1.0, min(1.0, sign * x))


def find_joystick(path: str = "", require_ff: bool = True):
    """Open the joystick at ``path`` or the first event device with ABS_X and ABS_Y (and, with
    ``require_ff``, an FF_SPRING effect). Raises NoDeviceError saying what was looked at."""
    import evdev
    from evdev import ecodes

    what = "force-feedback joystick (ABS_X, ABS_Y and FF_SPRING)" if require_ff else "joystick (ABS_X and ABS_Y)"
    if path:
        candidates = [path]
    elif not os.path.isdir("/dev/input"):
        raise NoDeviceError(f"no {what} found: this machine has no /dev/input (no input devices at all)")
    else:
        candidates = evdev.list_devices()
    seen = []
    for cand in candidates:
        try:
            dev = evdev.InputDevice(cand)
        except OSError as exc:
            seen.append(f"{cand} ({exc.strerror})")
            continue
        caps = dev.capabilities(absinfo=False)
        has_abs = {ecodes.ABS_X, ecodes.ABS_Y} <= set(caps.get(ecodes.EV_ABS, []))
        has_ff = ecodes.FF_SPRING in caps.get(ecodes.EV_FF, [])
        if has_abs and (has_ff or not require_ff):
            return dev
        seen.append(f"{cand} '{dev.name}' ({'no ABS_X/ABS_Y' if not has_abs else 'no FF_SPRING'})")
        dev.close()
    detail = "; ".join(seen) if seen else "no readable /dev/input/event* devices"
    raise NoDeviceError(
        f"no {what} found ({detail}). Plug one in, make /dev/input/event* readable and "
        "writable for this user (group 'input'), or set evdev.device_path"
    )


class EvdevStick:
    """A real stick: reads its axes and renders the cue with FF_SPRING and FF_DAMPER effects."""

    def __init__(self, device, p: Mapping[str, Any], render_ff: bool = True):
        from evdev import ecodes

        self.dev, self.p, self.ec = device, p, ecodes
        self.values = {}
        self.ranges = {}
        for code, info in device.capabilities(absinfo=True).get(ecodes.EV_ABS, []):
            self.ranges[code] = (info.min, info.max)
            self.values[code] = info.value
        self.limiter = UploadLimiter(p.get("evdev.min_upload_interval_s", 0.05), p.get("evdev.upload_tolerance", 0.005))
        self.spring_id = self.damper_id = None
        if render_ff:
            self.damper_id = device.upload_effect(make_effect(ecodes.FF_DAMPER, damper_conditions(p)))
            device.write(ecodes.EV_FF, self.damper_id, 1)

    def _axis(self, name: str, sign: float) -> float:
        if name == "none":
            return 0.0
        code = getattr(self.ec, name)
        if code not in self.ranges:
            return 0.0
        lo, hi = self.ranges[code]
        return normalise_axis(self.values.get(code, 0), lo, hi, sign)

    def read(self) -> tuple[list, float]:
        """Drain pending events; ([dx, dy, dz] in [-1, 1], heave switch -1/0/+1)."""
        try:
            for ev in self.dev.read():
                if ev.type == self.ec.EV_ABS:
                    self.values[ev.code] = ev.value
        except BlockingIOError:
            pass
        p = self.p
        d = [self._axis(p[f"evdev.axis_{a}"], p[f"evdev.sign_{a}"]) for a in "xyz"]
        h = self._axis(p["evdev.axis_heave"], p["evdev.sign_heave"])
        return d, (1.0 if h >= 0.5 else -1.0 if h <= -0.5 else 0.0)

    def render(self, t_s: float, zero_point, resistance, base_resistance: float) -> bool:
        """Upload the spring for this cue if the limiter allows; True when uploaded."""
        conds = spring_conditions(zero_point, resistance, base_resistance, self.p)
        if not self.limiter.due(t_s, conds):
            return False
        eff = make_effect(self.ec.FF_SPRING, conds, -1 if self.spring_id is None else self.spring_id)
        first = self.spring_id is None
        self.spring_id = self.dev.upload_effect(eff)
        if first:
            self.dev.write(self.ec.EV_FF, self.spring_id, 1)
        return True

    def close(self) -> None:
        for eid in (self.spring_id, self.damper_id):
            if eid is not None:
                try:
                    self.dev.erase_effect(eid)
                except OSError:
                    pass
        self.dev.close()
