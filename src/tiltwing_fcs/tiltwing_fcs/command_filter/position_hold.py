"""Optional outer position hold in hover (sec:pilotcontrol: "an outer position-hold loop can be
added", TRC: "a proportional control cascade ... for position control"). Off by default.

While active, the horizontal position r^N_xy (m) is captured once |v^C_xy| < capture speed and a
velocity correction dv^C_xy = K_p R_CN(psi) (r_hold - r^N_xy) (m/s), limited in norm to v_max, is
returned for the forward and sideward velocity commands. Inactive: no correction, hold dropped.
"""

from __future__ import annotations

import math

import numpy as np


class PositionHold:
    def __init__(self, k_p: float, v_max: float, capture_speed: float):
        self.k_p, self.v_max, self.capture = k_p, v_max, capture_speed
        self.r_hold: np.ndarray | None = None

    def reset(self) -> None:
        self.r_hold = None

    def step(self, active: bool, r_n_xy, psi_rad: float, v_c_xy) -> tuple[float, float]:
        """Velocity correction (dv_x, dv_y) in C (m/s), as Python floats."""
        if not active:
            self.r_hold = None
            return 0.0, 0.0
        r = np.asarray(r_n_xy, dtype=float)[:2]
        if self.r_hold is None:
            if float(np.hypot(*np.asarray(v_c_xy, dtype=float)[:2])) >= self.capture:
                return 0.0, 0.0
            self.r_hold = r.copy()
        e_n = self.r_hold - r
        c, s = math.cos(psi_rad), math.sin(psi_rad)
        dv = self.k_p * np.array([c * e_n[0] + s * e_n[1], -s * e_n[0] + c * e_n[1]])
        norm = float(np.hypot(*dv))
        dv = dv * (self.v_max / norm) if norm > self.v_max else dv
        return float(dv[0]), float(dv[1])
