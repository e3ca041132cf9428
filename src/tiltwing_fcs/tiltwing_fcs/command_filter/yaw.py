"""Yaw/course command filter (sec:pilotcontrol, Yaw/Course Command Filter).

    psi_dot_com = psi_dot_max ([1 - v^C_x / V_h/t]_0^1)^2 delta_z
    d psi'_d/dt = psi_dot_com  (+ psi_dot_c of eq:phi_dot_turn if integrate_turn_rate)
    psi_d       = psi'_d + [(v^C_x - V_h/t)/(V_t/c - V_h/t)]_0^1 beta^K

The paper's (v_x/V_h/t - 1)^2 is clipped so that the yaw stick fades out when entering the
transition and stays out (it would grow again above V_h/t) and is not amplified in backward flight.
beta^K is the wind-correction angle: the direction of the air-relative velocity (heading plus
sideslip, psi + beta) minus the flight-path course chi over ground, wrapped to [-pi, pi). In still
air it is zero whatever the sideslip, so psi_d does not feed a transient sideslip back into the
heading; with wind it is the crab angle that keeps the course chi = psi'_d in cruise. In hover
(weight 0) the heading is held.
psi_d is continuous (not wrapped). Units rad, rad/s.
"""

from __future__ import annotations

from tiltwing_common.frames import wrap_pi

from .funnel import clip01
from .lateral import course_blend


def yaw_fade(v_c_x: float, v_ht: float) -> float:
    """([1 - v^C_x / V_h/t]_0^1)^2: 1 in stationary hover, 0 from V_h/t on."""
    return clip01(1.0 - v_c_x / v_ht) ** 2


def wind_correction_angle(psi_rad: float, beta_rad: float, chi_rad: float) -> float:
    """beta^K = psi + beta - chi wrapped to [-pi, pi) (rad): air-relative minus ground course."""
    return wrap_pi(psi_rad + beta_rad - chi_rad)


class YawFilter:
    """psi_d and its rate from the yaw stick, the turn rate and the wind-correction angle."""

    def __init__(self, p: dict):
        self.v_ht, self.v_tc = p["phase.v_ht_mps"], p["phase.v_tc_mps"]
        self.psi_dot_max = p["yaw.psi_dot_max_radps"]
        self.integrate_turn = p["yaw.integrate_turn_rate"]
        self.psi_prime = 0.0
        self.psi_dot_com = 0.0

    def reset(self, psi_rad: float, beta_k_rad: float, v_c_x: float) -> None:
        """Initialise so that psi_d equals the current heading psi."""
        self.psi_prime = psi_rad - course_blend(v_c_x, self.v_ht, self.v_tc) * beta_k_rad
        self.psi_dot_com = 0.0

    def step(self, dz: float, v_c_x: float, beta_k_rad: float, psi_dot_c: float, dt_s: float) -> tuple[float, float]:
        """Advance by dt_s; returns (psi_d in rad, psi_dot_d in rad/s)."""
        self.psi_dot_com = self.psi_dot_max * yaw_fade(v_c_x, self.v_ht) * dz
        rate = self.psi_dot_com + (psi_dot_c if self.integrate_turn else 0.0)
        rate = min(max(rate, -self.psi_dot_max), self.psi_dot_max)
        self.psi_prime += rate * dt_s
        return self.psi_prime + course_blend(v_c_x, self.v_ht, self.v_tc) * beta_k_rad, rate
