"""Forward velocity command filter (sec:pilotcontrol, Forward Velocity Command Filter).

    vdot^C_x,com = delta_x eta(h_HAT) * (vdot_x,max for delta_x >= 0, |vdot_x,min| sign for delta_x < 0)
    d v^C_x,d/dt = vdot^C_x,com                                  if v^C_x,d > V_h/t
                 = K_omega,vx (vdot^C_x,com - K_zeta,vx v^C_x,d)  otherwise      (eq:hover_damping)

with K_zeta,vx = vdot_x,max delta_th / V_h/t, so that the stick deflection delta_th holds exactly
V_h/t; larger deflections cross into the undamped acceleration command (transition, cruise).
Backward flight (v^C_x,d < 0 <= V_h/t) is always in the damped branch: a velocity command.
vdot_x,min is stored signed (negative); the paper writes it as a magnitude multiplied by delta_x.

Envelope: d v^C_x,d/dt stays in [vdot_x,min, vdot_x,max] (the damped branch alone would reach
K_omega vdot_x,max = 15 m/s^2 at full stick from rest) and within
[k_env (eta V_min - v^C_x,d), k_env (eta V_max - v^C_x,d)]: the speed limits, lowered near the
ground by the funnel, are approached smoothly (the acceleration command has no jump at V_max), and
a funnel limit that falls below v^C_x,d is reached by decelerating, never by a jump.
Units: m/s, m/s^2, frame C (eq:vc).
"""

from __future__ import annotations

from .hover_damping import HoverDamping


def forward_acceleration_command(dx: float, eta: float, vdot_max: float, vdot_min: float) -> float:
    """vdot^C_x,com (m/s^2) for the conditioned stick dx in [-1, 1] and the funnel factor eta."""
    return eta * (dx * vdot_max if dx >= 0.0 else -dx * vdot_min)


def forward_k_zeta(vdot_max: float, delta_th: float, v_ht: float) -> float:
    """K_zeta,vx = vdot_x,max delta_th / V_h/t (1/s)."""
    return vdot_max * delta_th / v_ht


class ForwardFilter:
    """v^C_x,d and its derivative from the longitudinal stick."""

    def __init__(
        self,
        vdot_max: float,
        vdot_min: float,
        delta_th: float,
        k_omega: float,
        v_ht: float,
        v_min: float,
        v_max: float,
        k_env: float = 1.0,
    ):
        self.vdot_max, self.vdot_min = float(vdot_max), float(vdot_min)
        self.v_min, self.v_max = float(v_min), float(v_max)
        self.k_env = float(k_env)
        self.hd = HoverDamping(v_ht, k_omega, forward_k_zeta(vdot_max, delta_th, v_ht))
        self.vdot_com = 0.0

    @property
    def v_x_d(self) -> float:
        return self.hd.r

    def reset(self, v_c_x_mps: float) -> None:
        """Initialise with the current forward speed (m/s), clipped to [V_min, V_max]."""
        self.hd.reset(min(self.v_max, max(self.v_min, v_c_x_mps)))
        self.vdot_com = 0.0

    def damped(self) -> bool:
        """True while the hover-damping (velocity-command) branch applies."""
        return self.hd.damped()

    def step(self, dx: float, eta: float, dt_s: float) -> tuple[float, float]:
        """Advance by dt_s; returns (v^C_x,d in m/s, its rate of change over the step in m/s^2)."""
        v_old = self.hd.r
        self.vdot_com = forward_acceleration_command(dx, eta, self.vdot_max, self.vdot_min)
        rate = (self.hd.step(self.vdot_com, dt_s) - v_old) / dt_s
        hi = min(self.vdot_max, self.k_env * (eta * self.v_max - v_old))
        lo = max(self.vdot_min, self.k_env * (eta * self.v_min - v_old))
        rate = max(min(rate, hi), lo)  # lo > hi above a funnel limit: decelerate at lo
        self.hd.r = v_old + rate * dt_s
        return self.hd.r, rate
