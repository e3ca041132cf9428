"""Stick conditioning on entry to the command filter (sec:pilotcontrol, Pilot Control Interface).

Each deflection delta in [-1, 1] (dimensionless) passes a dead zone from -d to d (d = 0.1),
is rescaled by 1/(1 - d) (= 1/0.9) so that full deflection stays 1, and is smoothed by the
first-order low-pass 1/(tau s + 1) with tau = 0.1 s, discretised exactly for a held input
(y_k+1 = y_k + (1 - exp(-dt/tau)) (u_k - y_k)).
"""

from __future__ import annotations

import math

import numpy as np


def dead_zone(delta: np.ndarray | float, width: float) -> np.ndarray:
    """Dead zone with rescale: 0 for |delta| <= width, else sign(delta) (|delta| - width)/(1 - width)."""
    d = np.asarray(delta, dtype=float)
    mag = np.clip((np.abs(d) - width) / (1.0 - width), 0.0, None)
    return np.sign(d) * mag


class StickConditioner:
    """Dead zone, rescale and low-pass of the four stick channels dx, dy, dz, dh.

    The low-pass state is kept as a list of Python floats (``y`` gives it as an array)."""

    def __init__(self, dead_zone_width: float = 0.1, tau_s: float = 0.1, n: int = 4):
        self.width = float(dead_zone_width)
        self.tau_s = float(tau_s)
        self._y = [0.0] * n

    @property
    def y(self) -> np.ndarray:
        """The low-pass state (conditioned deflections) as an array."""
        return np.array(self._y)

    def reset(self, value: np.ndarray | None = None) -> None:
        """Set the low-pass state (default: zero, the released stick)."""
        self._y = [0.0] * len(self._y) if value is None else [float(v) for v in np.asarray(value, dtype=float)]

    def step(self, stick, dt_s: float) -> list:
        """Conditioned stick (list of floats) after one step of dt_s seconds with the raw
        deflections ``stick``. Per channel in plain floats (the same operations as dead_zone on the
        clipped array)."""
        w = self.width
        u = []
        for d in stick.tolist() if isinstance(stick, np.ndarray) else stick:
            d = min(max(float(d), -1.0), 1.0)
            mag = max((abs(d) - w) / (1.0 - w), 0.0)
            u.append(mag if d > 0.0 else -mag if d < 0.0 else 0.0)
        if self.tau_s <= 0.0:
            self._y = u
        else:
            a = 1.0 - math.exp(-dt_s / self.tau_s)
            self._y = [y + a * (ui - y) for y, ui in zip(self._y, u)]
        return list(self._y)
