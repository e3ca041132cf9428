"""Virtual active side stick: per axis a mass-spring-damper around the cue's zero point.

Force-Feedback subsection of sec:pilotcontrol: the stick's spring pulls each axis (x, y, z;
deflection delta in [-1, 1], dimensionless) to the zero point delta_0, with a stiffness that grows
with the resistance R on top of the base resistance r_0 (cue.base_resistance, paper 0.25):

    k(R) = k_max (r_0 + (1 - r_0) R)                       [N per full deflection]
    m delta'' = -k (delta - delta_0) - c delta' + f_hand,   c = 2 zeta sqrt(k m)

so a released stick (f_hand = 0) returns to delta_0 by itself as a second-order system with
natural frequency sqrt(k/m) and the given damping ratio zeta (what case 2c of sec:res:ocp relies
on). The hand either pushes (MODE_FORCE: f_hand = force_n) or holds a position p through a grip of
stiffness k_g and damping c_g = 2 zeta_g sqrt(k_g m) (MODE_POSITION:
f_hand = k_g (p - delta) - c_g delta'); the equilibrium is then (k delta_0 + k_g p)/(k + k_g).
The felt force reported is f_hand, the force the hand exerts (and feels back), in N.

Discretisation: with the inputs held over a step (zero-order hold) the linear system is propagated
exactly (closed-form transition of the damped oscillator), so any step size and grip stiffness
is stable and the samples equal the continuous response. Hard stops at +-1 are inelastic.
The per-axis arithmetic is the compiled kernel stick_kernels.stick_axes (one call per step).
The heave switch dh is a three-position switch (-1, 0, +1, threshold stick.heave_threshold) with
no feedback; it stays where the hand set it, also with the hand off the stick. No rclpy here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tiltwing_common.params import Param, Schema

from .cue_laws import CUE_SCHEMA
from .hand import MODE_POSITION, validate_hand
from .stick_kernels import propagate, stick_axes, stiffness_law, warm_up

__all__ = ["STICK_SCHEMA", "StickOutput", "VirtualStick", "heave_switch", "propagate"]

STICK_SCHEMA = Schema(
    "active_stick",
    [
        Param(
            "stick.mass_kg",
            0.2,
            1e-4,
            100.0,
            "kg",
            "equivalent grip mass referred to a full deflection (N s^2 per unit deflection)",
        ),
        Param("stick.stiffness_max_n", 40.0, 0.01, 1e5, "N", "spring stiffness at resistance 1, N per full deflection"),
        Param("stick.damping_ratio", 0.7, 0.0, 10.0, "", "damping ratio zeta of the released stick"),
        Param(
            "stick.grip_stiffness_n",
            2000.0,
            0.01,
            1e7,
            "N",
            "hand grip stiffness in MODE_POSITION, N per full deflection",
        ),
        Param("stick.grip_damping_ratio", 0.7, 0.0, 10.0, "", "grip damping ratio zeta_g (c_g = 2 zeta_g sqrt(k_g m))"),
        Param("stick.heave_threshold", 0.5, 0.01, 1.0, "", "|dh| from which the heave switch leaves its centre"),
    ],
)


def heave_switch(dh: float, threshold: float = 0.5) -> float:
    """Three-position heave switch: -1 (sink), 0 (hold), +1 (climb) from a hand value dh."""
    return 1.0 if dh >= threshold else -1.0 if dh <= -threshold else 0.0


@dataclass
class StickOutput:
    """Stick deflections [dx, dy, dz] in [-1, 1], heave switch dh, rates (1/s), felt force (N)."""

    deflection: list = field(default_factory=lambda: [0.0] * 3)
    rate_per_s: list = field(default_factory=lambda: [0.0] * 3)
    felt_force_n: list = field(default_factory=lambda: [0.0] * 3)
    dh: float = 0.0
    hand_on: bool = False


class VirtualStick:
    """Three-axis virtual active stick stepped at a fixed dt_s (see module docstring)."""

    def __init__(self, params: Mapping[str, Any] | None = None, dt_s: float = 0.01):
        names = set(STICK_SCHEMA.names()) | {"cue.base_resistance"}
        own = {k: v for k, v in (params or {}).items() if k in names}
        p = STICK_SCHEMA.resolve({k: v for k, v in own.items() if k.startswith("stick.")}, where="stick")
        self.base_resistance = CUE_SCHEMA.get("cue.base_resistance").check(
            own.get("cue.base_resistance", CUE_SCHEMA.get("cue.base_resistance").default), "stick"
        )
        if not (dt_s > 0.0 and math.isfinite(dt_s)):
            raise ValueError(f"virtual stick: dt_s = {dt_s!r} must be a positive number of seconds")
        self.dt_s = float(dt_s)
        self.m = p["stick.mass_kg"]
        self.k_max = p["stick.stiffness_max_n"]
        self.zeta = p["stick.damping_ratio"]
        self.k_g = p["stick.grip_stiffness_n"]
        self.c_g = 2.0 * p["stick.grip_damping_ratio"] * math.sqrt(self.k_g * self.m)
        self.heave_threshold = p["stick.heave_threshold"]
        self.x = [0.0] * 3
        self.v = [0.0] * 3
        self.dh = 0.0
        warm_up()

    def reset(self, deflection: Sequence[float] = (0.0, 0.0, 0.0), dh: float = 0.0) -> None:
        """Put the stick at rest at ``deflection`` (clipped to [-1, 1])."""
        self.x = [max(-1.0, min(1.0, float(d))) for d in deflection]
        self.v = [0.0] * 3
        self.dh = heave_switch(dh, self.heave_threshold)

    def stiffness(self, resistance: float) -> float:
        """Spring stiffness k(R) = k_max (r_0 + (1 - r_0) R), N per full deflection (R clipped to [0, 1])."""
        return stiffness_law(float(resistance), self.k_max, self.base_resistance)

    def step(
        self, hand, zero_point: Sequence[float], resistance: Sequence[float], dt_s: float | None = None
    ) -> StickOutput:
        """Advance dt_s (default: the constructor's) with the hand (HandInput-like) and the cue held
        constant; return the stick. Raises ValueError for an unusable hand input (NaN, bad mode);
        a NaN zero point counts as 0.
        """
        validate_hand(hand)
        dt = self.dt_s if dt_s is None else float(dt_s)
        if not (dt >= 0.0 and math.isfinite(dt)):
            raise ValueError(f"virtual stick: dt_s = {dt_s!r} must be a non-negative number of seconds")
        hand_on = bool(hand.hand_on)
        mode, force, position = hand.mode, hand.force_n, hand.position
        held = [hand_on and int(mi) == MODE_POSITION for mi in mode]
        h = [float(position[i]) if held[i] else float(force[i]) if hand_on else 0.0 for i in range(3)]
        x, v = self.x, self.v
        x0, x1, x2, v0, v1, v2, f0, f1, f2 = stick_axes(
            x[0], x[1], x[2], v[0], v[1], v[2], *zero_point, *resistance, hand_on, *held, *h, dt,
            self.m, self.k_max, self.base_resistance, self.zeta, self.k_g, self.c_g,
        )  # fmt: skip
        self.x, self.v = [x0, x1, x2], [v0, v1, v2]
        self.dh = heave_switch(float(hand.dh), self.heave_threshold)
        return StickOutput([x0, x1, x2], [v0, v1, v2], [f0, f1, f2], self.dh, hand_on)
