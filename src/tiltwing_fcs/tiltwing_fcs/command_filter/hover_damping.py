"""Hover damping (sec:pilotcontrol, eq:hover_damping, fig:hover_damping, fig:hover_damping_portrait).

    d r/dt = K_eff delta                            if r > r_th   (undamped acceleration command)
    d r/dt = K_omega (K_eff delta - K_zeta r)       if r <= r_th  (damped: an equilibrium per stick)

with equilibria delta = 0 (r > r_th) and r = K_eff delta / K_zeta (r <= r_th). The caller passes
the effective input u = K_eff delta (which may be a nonlinear function of the stick). The damped
branch is integrated exactly for an input held over the step; the undamped branch is a pure
integrator, so both are exact for piecewise-constant input. Units follow r (e.g. m/s for v^C_x).
"""

from __future__ import annotations

import math


def hover_damping_rate(r: float, u: float, r_th: float, k_omega: float, k_zeta: float) -> float:
    """d r/dt of eq:hover_damping for the effective input u = K_eff delta."""
    if r > r_th:
        return u
    return k_omega * (u - k_zeta * r)


def hover_damping_equilibrium(u: float, k_zeta: float) -> float:
    """Equilibrium r = K_eff delta / K_zeta of the damped branch."""
    return u / k_zeta


class HoverDamping:
    """State r of eq:hover_damping, initialised with the current state (reset)."""

    def __init__(self, r_th: float, k_omega: float, k_zeta: float, r: float = 0.0):
        self.r_th, self.k_omega, self.k_zeta = float(r_th), float(k_omega), float(k_zeta)
        self.r = float(r)

    def reset(self, r: float) -> None:
        self.r = float(r)

    def damped(self) -> bool:
        """True while the damped branch (r <= r_th) applies."""
        return self.r <= self.r_th

    def rate(self, u: float) -> float:
        return hover_damping_rate(self.r, u, self.r_th, self.k_omega, self.k_zeta)

    def step(self, u: float, dt_s: float) -> float:
        """Advance r by dt_s with the held input u; returns the new r."""
        r = self.r
        if r > self.r_th:
            r += u * dt_s
        elif self.k_zeta <= 0.0:
            r += self.k_omega * (u - self.k_zeta * r) * dt_s
        else:
            r_eq = u / self.k_zeta  # hover_damping_equilibrium
            r = r_eq + (r - r_eq) * math.exp(-self.k_omega * self.k_zeta * dt_s)
        self.r = r
        return r
