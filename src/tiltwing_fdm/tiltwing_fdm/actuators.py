"""Actuator dynamics: first-order bandwidth, rate limit and position limit per channel.

Per step of dt: target = clip(u_cmd, lo, hi); du = (target - u)(1 - exp(-dt / tau)) limited to
+-rate_max dt; u <- clip(u + du, lo, hi). Thrust: motor dynamics; tilt, elevons, air brake: servos
(sec:config; tilt about 30 deg/s as tab:Vars). With tilt_aligned both tilt commands are replaced by
their mean (the paper's aligned-tilt assumption). The step is compiled in
tiltwing_fdm.kernels.actuator_step.
"""

from __future__ import annotations

import numpy as np
from tiltwing_model.limits import actuator_limits, actuator_step_gains

from tiltwing_common.actuator_layout import N_U

from . import kernels as K


class Actuators:
    """Discrete first-order, rate- and position-limited actuators (units of
    tiltwing_common.actuator_layout)."""

    def __init__(self, vehicle, dt_s: float) -> None:
        self.lo, self.hi, rate = actuator_limits(vehicle)
        self.gain = actuator_step_gains(vehicle, dt_s)
        self.dmax = rate * dt_s
        self.aligned = bool(vehicle["wing.tilt_aligned"])
        self.u = np.zeros(N_U)
        self.k = np.vstack([self.lo, self.hi, self.gain, self.dmax])  # packed for the kernels

    def reset(self, u: np.ndarray) -> None:
        self.u = np.clip(np.asarray(u, dtype=float), self.lo, self.hi)

    def step(self, u_cmd: np.ndarray) -> np.ndarray:
        """Advance one step towards u_cmd (15) and return the new actual positions."""
        self.u = K.actuator_step(self.u, np.ascontiguousarray(u_cmd, dtype=float), self.k, self.aligned)
        return self.u
