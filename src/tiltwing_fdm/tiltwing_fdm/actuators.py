"""Actuator dynamics: first-order bandwidth, rate limit and position limit per channel.

Per step of dt: target = clip(u_cmd, lo, hi); du = (target - u)(1 - exp(-dt / tau)) limited to
+-rate_max dt; u <- clip(u + du, lo, hi). Thrust: motor dynamics; tilt, elevons, air brake: servos
(sec:config; tilt about 30 deg/s as tab:Vars). With tilt_aligned both tilt commands are replaced by
their mean (the paper's aligned-tilt assumption).
"""
from __future__ import annotations

import numpy as np

from .layout import N_U, TILT
from .limits import actuator_limits, actuator_time_constants


class Actuators:
    """Discrete first-order, rate- and position-limited actuators (units of tiltwing_fdm.layout)."""

    def __init__(self, vehicle, dt_s: float) -> None:
        self.lo, self.hi, rate = actuator_limits(vehicle)
        self.gain = 1.0 - np.exp(-dt_s / actuator_time_constants(vehicle))
        self.dmax = rate * dt_s
        self.aligned = bool(vehicle.p["wing.tilt_aligned"])
        self.u = np.zeros(N_U)

    def reset(self, u: np.ndarray) -> None:
        self.u = np.clip(np.asarray(u, dtype=float), self.lo, self.hi)

    def step(self, u_cmd: np.ndarray) -> np.ndarray:
        """Advance one step towards u_cmd (15) and return the new actual positions."""
        mn, mx = np.minimum, np.maximum      # faster than np.clip on 15 values
        target = mn(mx(u_cmd, self.lo), self.hi)
        if self.aligned:
            target[TILT] = 0.5 * (target[8] + target[9])
        du = mn(mx((target - self.u) * self.gain, -self.dmax), self.dmax)
        self.u = mn(mx(self.u + du, self.lo), self.hi)
        return self.u
