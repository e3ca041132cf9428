"""Lateral velocity command filter (sec:pilotcontrol, Lateral Velocity Command Filter).

The lateral stick commands one quantity throughout the envelope, the lateral acceleration
vdot^C_y,c = delta_y a_y,max(v^C_x) (m/s^2). Its effectiveness a_y,max blends linearly over the
transition from the hover value to g tan(phi_turn,max) (a nonlinear K_eff, eq:hover_damping).
It is split into a coordinated turn and a sideward part:

    psi_dot_c = 0                          if v^C_x <= V_h/t          (eq:phi_dot_turn)
              = vdot^C_y,c / v^C_x         otherwise (limited to psi_dot_max)
    sideward  = eta(h_HAT) (vdot^C_y,c - psi_dot_c v^C_x)   (HAT scaling on the sideward part only)

The sideward part drives a hover-damped sideward velocity v^C_y,d (always damped:
d v_y,d/dt = K_omega,vy (sideward - K_zeta,vy v_y,d), K_zeta,vy = a_y,hover / v_y,max), which the
TRC (eq:trc_filter) tracks (|d v_y,d/dt| <= vdot_y_max, |v_y,d| <= v_y,max); the TRC feedback fades out over the transition (weight 1 - w_c,
w_c = [(v_x - V_h/t)/(V_t/c - V_h/t)]_0^1), as v^C_y is not controllable in cruise. Then

    phi_c = arctan( vdot^C_y,c,TRC / (g - vdot^C_z,d) ),    phi_d = phi_c + arctan(psi_dot_c v^C_x / g)

(the paper's "g + vdot_z" with z up; C has z down). |phi_d| <= phi_max.
"""

from __future__ import annotations

import math

from .funnel import clip01
from .hover_damping import HoverDamping
from .trc import G, TrcFilter


def turn_rate_command(a_y_c: float, v_c_x: float, v_ht: float, psi_dot_max: float) -> float:
    """psi_dot_c (rad/s) of eq:phi_dot_turn for the lateral acceleration command a_y_c (m/s^2)."""
    if v_c_x <= v_ht:
        return 0.0
    return min(max(a_y_c / v_c_x, -psi_dot_max), psi_dot_max)


def course_blend(v_c_x: float, v_ht: float, v_tc: float) -> float:
    """w_c = [(v^C_x - V_h/t) / (V_t/c - V_h/t)]_0^1: 0 in hover, 1 from V_t/c on."""
    return clip01((v_c_x - v_ht) / (v_tc - v_ht))


def lateral_effectiveness(v_c_x: float, a_hover: float, phi_turn_max: float, v_ht: float, v_tc: float) -> float:
    """a_y,max (m/s^2) at full lateral stick: a_hover in hover, g tan(phi_turn_max) in cruise."""
    w = course_blend(v_c_x, v_ht, v_tc)
    return (1.0 - w) * a_hover + w * G * math.tan(phi_turn_max)


def roll_command(
    a_sideward: float, vdot_z_c: float, psi_dot_c: float, v_c_x: float, phi_max: float
) -> tuple[float, float]:
    """(phi_c, phi_d) in rad from the sideward acceleration (m/s^2), vdot^C_z (m/s^2, down) and the
    turn rate psi_dot_c (rad/s) at forward speed v^C_x (m/s); phi_d limited to +-phi_max."""
    phi_c = math.atan(a_sideward / (G - vdot_z_c))
    phi_d = phi_c + math.atan(psi_dot_c * v_c_x / G)
    return phi_c, min(max(phi_d, -phi_max), phi_max)


class LateralFilter:
    """phi_d, psi_dot_c and v^C_y,d from the lateral stick."""

    def __init__(self, p: dict):
        self.v_ht, self.v_tc = p["phase.v_ht_mps"], p["phase.v_tc_mps"]
        self.a_hover, self.phi_turn = p["lateral.a_y_hover_max_mps2"], p["lateral.phi_turn_max_rad"]
        self.v_y_max = p["lateral.v_y_max_mps"]
        self.psi_dot_max = p["yaw.psi_dot_max_radps"]
        self.phi_max = p["limits.phi_max_rad"]
        self.a_sd_max = p["lateral.vdot_y_max_mps2"]
        self.hd = HoverDamping(math.inf, p["lateral.k_omega"], self.a_hover / self.v_y_max)
        self.trc = TrcFilter(
            p["lateral.trc_k_p"], p["lateral.trc_k_i"], p["lateral.trc_k_ff"], p["lateral.trc_tau_s"], self.a_sd_max
        )
        self.a_y_c = self.psi_dot_c = self.a_trc = 0.0
        self.v_y_d_dot = 0.0

    @property
    def v_y_d(self) -> float:
        return self.hd.r

    def reset(self, v_c_y_mps: float) -> None:
        """Initialise v^C_y,d and the TRC with the current sideward speed (m/s)."""
        self.hd.reset(min(max(v_c_y_mps, -self.v_y_max), self.v_y_max))
        self.trc.reset([v_c_y_mps])
        self.a_y_c = self.psi_dot_c = self.a_trc = self.v_y_d_dot = 0.0

    def step(
        self, dy: float, eta: float, v_c_x: float, v_c_y: float, vdot_z_c: float, dt_s: float, v_y_offset: float = 0.0
    ) -> float:
        """Advance by dt_s; returns phi_d (rad). ``v_y_offset`` (m/s) is added to the TRC's v_y,d
        (outer position hold); psi_dot_c, v_y_d, a_trc and a_y_c are kept as attributes."""
        w_c = course_blend(v_c_x, self.v_ht, self.v_tc)
        # lateral_effectiveness with the course blend w_c computed once for it and the TRC weight
        self.a_y_c = dy * ((1.0 - w_c) * self.a_hover + w_c * G * math.tan(self.phi_turn))
        self.psi_dot_c = turn_rate_command(self.a_y_c, v_c_x, self.v_ht, self.psi_dot_max)
        a_turn = self.psi_dot_c * v_c_x
        sideward = eta * (self.a_y_c - a_turn)
        v_old = self.hd.r
        dv_max = self.a_sd_max * dt_s
        v_y_d = min(max(self.hd.step(sideward, dt_s), v_old - dv_max), v_old + dv_max)
        v_y_d = min(max(v_y_d, -self.v_y_max), self.v_y_max)
        self.hd.r = v_y_d
        self.v_y_d_dot = (v_y_d - v_old) / dt_s
        a = self.trc.step_scalar(v_y_d + v_y_offset, v_c_y, dt_s, 1.0 - w_c)
        self.a_trc = min(max(a, -self.a_sd_max), self.a_sd_max)
        return roll_command(self.a_trc, vdot_z_c, self.psi_dot_c, v_c_x, self.phi_max)[1]
