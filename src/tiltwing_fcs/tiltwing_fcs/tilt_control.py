"""Tilt commanded by feedback from the desired force direction, with pitch-supported tilting
(sec:fdm "controls the tilt-angle directly via feedback", sec:config, fig:pitch).

Force direction -> tilt (one Newton step per control step, incremental on the measured force):
the x-z body force error e = f_des - f_meas (N) is split over the two slow-but-strong directions,
total thrust T_sum (column b_T = d f/d T_sum with the thrust spread evenly) and the common wing
tilt delta (column b_delta = d f/d delta of both wings: thrust-line rotation plus the wing's
aerodynamic share, from the onboard model's effectiveness), by damped least squares:
    [dT, d_delta] = argmin |b_T dT + b_delta d_delta - e|^2 + lambda (dT^2 + (f_ref d_delta)^2).
The thrust part is left to the allocation; the tilt part gives the thrust-line inclination the
aircraft needs relative to the desired pitch theta_d (the wing incidence in C is theta + delta):
    iota_d = delta_actual + d_delta + (theta - theta_d).
The tilt command is iota_d clipped to the 0..90 deg range and rate limited per step. Whatever the
tilt cannot deliver (range end, rate limit) is handed to pitch (pitch-supported tilting, PCH-like):
    theta_support = k_ps clip(iota_d - delta_cmd, -theta_support_max, theta_support_max),
added to theta_d at the pitch reference model's input; pitch rotates thrust line and wing alike,
so one radian of pitch replaces one radian of tilt in hover (fig:pitch_hover: backward motion,
nose up) and in cruise (fig:pitch_cruise: less incidence, nose down). What pitch cannot cover either
shows as an allocation residual and is fed back to the reference models as hedging.
Units: N, rad, s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class TiltOutput:
    """Tilt command (rad, both wings), pitch support (rad) and the unclipped demand iota_d (rad)."""

    delta_cmd_rad: float
    theta_support_rad: float
    iota_desired_rad: float


class TiltControl:
    """Force-direction tilt feedback and pitch support (module docstring)."""

    def __init__(self, lo_rad: float, hi_rad: float, rate_radps: float, dt_s: float,
                 pitch_support_gain: float, pitch_support_max_rad: float, step_max_rad: float,
                 f_ref_n: float):
        self.lo, self.hi = float(lo_rad), float(hi_rad)
        self.rate_step = float(rate_radps) * float(dt_s)
        self.k_ps = float(pitch_support_gain)
        self.sup_max = float(pitch_support_max_rad)
        self.step_max = float(step_max_rad)
        self.f_ref = float(f_ref_n)
        self.delta_cmd = self.hi

    def reset(self, delta_rad: float) -> None:
        self.delta_cmd = min(max(float(delta_rad), self.lo), self.hi)

    def newton_tilt_step(self, e_x: float, e_z: float, bT_x: float, bT_z: float,
                         bd_x: float, bd_z: float) -> float:
        """d_delta (rad) of the damped least-squares split of the force error (module docstring)."""
        fr = self.f_ref
        lam = 1e-4
        # normal equations of the 2x2 problem in (dT, f_ref d_delta), regularised
        a11 = bT_x * bT_x + bT_z * bT_z + lam
        a12 = (bT_x * bd_x + bT_z * bd_z) / fr
        a22 = (bd_x * bd_x + bd_z * bd_z) / (fr * fr) + lam
        r1 = bT_x * e_x + bT_z * e_z
        r2 = (bd_x * e_x + bd_z * e_z) / fr
        det = a11 * a22 - a12 * a12
        d_scaled = (a11 * r2 - a12 * r1) / det
        return max(-self.step_max, min(self.step_max, d_scaled / fr))

    def step(self, e_x: float, e_z: float, bT_x: float, bT_z: float, bd_x: float, bd_z: float,
             delta_actual_rad: float, theta_rad: float, theta_d_rad: float) -> TiltOutput:
        """Tilt command and pitch support for the x-z force error (e_x, e_z) in B (N)."""
        d_delta = self.newton_tilt_step(e_x, e_z, bT_x, bT_z, bd_x, bd_z)
        iota = delta_actual_rad + d_delta + (theta_rad - theta_d_rad)
        target = min(max(iota, self.lo), self.hi)
        prev = self.delta_cmd
        self.delta_cmd = min(max(target, prev - self.rate_step), prev + self.rate_step)
        sup = self.k_ps * min(max(iota - self.delta_cmd, -self.sup_max), self.sup_max)
        if not math.isfinite(sup):
            sup = 0.0
        return TiltOutput(self.delta_cmd, sup, iota)
