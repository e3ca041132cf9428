"""Translational rate command (sec:pilotcontrol, TRC, eq:trc_filter, fig:translational_rate_control).

    vdot^C_c = (K_P + K_I/s) (v_f - v^C) + K_FF s/(K_TRC s + 1) v^C_d,   v_f = v^C_d / (K_TRC s + 1)

per horizontal axis (m/s in, m/s^2 out, frame C), and its dynamic inversion to attitude:

    phi_c   = arcsin( vdot_y,c / (g - vdot_z,c) )
    theta_c = arctan( (vdot_x,c cos(phi) tan(d_tilt) + vdot_z,c - g)
                      / (vdot_x,c + (vdot_z,c - g) cos(phi) tan(d_tilt)) )

Discretisation: v_f is the exact step response of the first-order model (held v_d); the
feed-forward is K_FF dv_f/dt = K_FF (v_d - v_f)/K_TRC evaluated at the start of the step; the
error uses the updated v_f; the integral is forward Euler. The PI part can be scaled by a weight
w in [0, 1] (the lateral filter fades the feedback out where v^C_y is not controllable, cruise);
the integral then accumulates w e dt, so it does not wind up.
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_common.frames import G_MPS2

G = G_MPS2  # g of tab:nomenclature (tiltwing_common.frames)


class TrcFilter:
    """eq:trc_filter for n axes (numpy arrays), with the integrator limited to |K_I i| <= a_max."""

    def __init__(self, k_p: float, k_i: float, k_ff: float, tau_s: float, a_max: float, n: int = 1):
        self.k_p, self.k_i, self.k_ff, self.tau = k_p, k_i, k_ff, tau_s
        self.a_max = a_max
        self.v_f = np.zeros(n)
        self.integ = np.zeros(n)

    def reset(self, v_c_mps) -> None:
        """Initialise the reference model with the current velocity, integral zero."""
        self.v_f = np.array(v_c_mps, dtype=float).reshape(self.v_f.shape)
        self.integ = np.zeros_like(self.v_f)

    def step(self, v_d, v, dt_s: float, w_fb: float = 1.0) -> np.ndarray:
        """Commanded acceleration vdot^C_c (m/s^2) after dt_s for desired v_d and measured v (m/s)."""
        v_d = np.asarray(v_d, dtype=float)
        ff = self.k_ff * (v_d - self.v_f) / self.tau
        self.v_f = self.v_f + (1.0 - math.exp(-dt_s / self.tau)) * (v_d - self.v_f)
        e = self.v_f - np.asarray(v, dtype=float)
        self.integ = self.integ + w_fb * e * dt_s
        if self.k_i > 0.0:
            lim = self.a_max / self.k_i
            self.integ = np.clip(self.integ, -lim, lim)
        return w_fb * (self.k_p * e + self.k_i * self.integ) + ff

    def step_scalar(self, v_d: float, v: float, dt_s: float, w_fb: float = 1.0) -> float:
        """step() for a filter of one axis (n = 1) in plain floats: the same operations, without
        the numpy calls that cost more than the arithmetic on one element (the state arrays are
        updated in place)."""
        v_f, integ = self.v_f.item(0), self.integ.item(0)
        ff = self.k_ff * (v_d - v_f) / self.tau
        v_f = v_f + (1.0 - math.exp(-dt_s / self.tau)) * (v_d - v_f)
        e = v_f - v
        integ = integ + w_fb * e * dt_s
        if self.k_i > 0.0:
            lim = self.a_max / self.k_i
            integ = min(max(integ, -lim), lim)
        self.v_f[0], self.integ[0] = v_f, integ
        return w_fb * (self.k_p * e + self.k_i * integ) + ff


def trc_inversion(a_c_mps2, phi_rad: float, tilt_rad: float, g: float = G) -> tuple[float, float]:
    """(phi_c, theta_c) in rad from the commanded acceleration [x, y, z] in C (m/s^2, z down),
    the current roll phi and wing tilt delta_tilt (rad), as the TRC inversion of the paper."""
    ax, ay, az = (float(a) for a in a_c_mps2)
    phi_c = math.asin(max(-1.0, min(1.0, ay / (g - az))))
    k = math.cos(phi_rad) * math.tan(tilt_rad)
    num = ax * k + az - g
    den = ax + (az - g) * k
    theta_c = math.copysign(math.pi / 2, num) if den == 0.0 else math.atan(num / den)
    return phi_c, theta_c
