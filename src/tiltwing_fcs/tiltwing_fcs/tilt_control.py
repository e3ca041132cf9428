"""Tilt commanded by feedback from the desired force direction, with pitch-supported tilting
(sec:fdm "controls the tilt-angle directly via feedback", sec:config, fig:pitch).

Force direction -> tilt (one Newton step per control step, incremental on the measured force):
the x-z body force error e = f_des - f_meas (N) is split over the two slow-but-strong directions,
total thrust T_sum (column b_T = d f/d T_sum with the thrust spread evenly) and the common wing
tilt delta (column b_delta = d f/d delta of both wings: thrust-line rotation plus the wing's
aerodynamic share, from the onboard model's effectiveness), by damped least squares:
    [dT, d_delta] = argmin |b_T dT + b_delta d_delta - e|^2 + lambda dT^2   (lambda = 1e-4),
with T_sum + dT kept in [0, T_sum,max] (at idle thrust, deceleration is the tilt's job alone),
plus a pull w_s min(1, (v^C_x / v_direction_full)^2) (delta + d_delta - delta_sched(v^C_x))^2
towards the transition corridor's tilt at the current speed (the continuous level-trim branch,
tiltwing_fdm.trim.trim_corridor; a preferred setting, like the allocation's; absent in hover): where thrust and tilt act along nearly the same line (wing near or
past stall), the force error no longer fixes the tilt and this term keeps it on the transition
corridor instead of letting it settle on a stalled branch. With the wing attached the force term
(|d f / d delta| of tens of kN/rad) dominates it.
The thrust part is left to the allocation; the tilt part gives the thrust-line inclination the
aircraft needs relative to the desired pitch theta_d (the wing incidence in C is theta + delta):
    iota_d = delta_actual + d_delta + (theta - theta_d).
At low speed, where thrust carries the weight and the wing may be stalled (the local Newton step
then sees thrust and tilt acting along one line and cannot find the corridor), the tilt step is
blended smoothly (weight beta = ((v_direction_off - v^C_x) / (v_direction_off - v_direction_full))^2
clipped to [0, 1], so that it is small where the wing carries the aircraft) into the global direction
law: point the thrust line along the line of action of the propulsive share
f_p = f_des - f_aero = e + T_sum x_W(delta), i.e. with a = the signed angle from the thrust line
x_W(delta) to f_p (positive towards hover),
    d_delta = asin(sin a)   (= a for |a| <= pi/2, sign(a) (pi - |a|) beyond),
the angle to the nearer of f_p and -f_p. It is continuous in f_p everywhere (no cut of an angle
range): thrust (T >= 0, along x_W only) delivers the component of f_p on its line, so for f_p
behind the thrust's normal the line is turned towards -f_p and the allocation reduces thrust, and
f_p opposite the thrust line (decelerating at idle thrust) gives no step; the Newton step and the
schedule set the tilt there. Both are feedback from the desired force direction.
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
from bisect import bisect_left
from dataclasses import dataclass

import numpy as np

from .controller_kernels import (
    N_TPAR,
    T_FREF,
    T_HI,
    T_KPS,
    T_LO,
    T_RATE,
    T_STEPMAX,
    T_SUPMAX,
    T_VFULL,
    T_VOFF,
    T_WSCHED,
    tilt_step,
    warm_up,
)


@dataclass(slots=True)
class TiltOutput:
    """Tilt command (rad, both wings), pitch support (rad) and the unclipped demand iota_d (rad)."""

    delta_cmd_rad: float
    theta_support_rad: float
    iota_desired_rad: float


class TiltControl:
    """Force-direction tilt feedback and pitch support (module docstring)."""

    def __init__(
        self,
        lo_rad: float,
        hi_rad: float,
        rate_radps: float,
        dt_s: float,
        pitch_support_gain: float,
        pitch_support_max_rad: float,
        step_max_rad: float,
        f_ref_n: float,
        schedule_v_mps,
        schedule_rad,
        schedule_weight: float,
        v_direction_full_mps: float,
        v_direction_off_mps: float,
    ):
        self.lo, self.hi = float(lo_rad), float(hi_rad)
        self.rate_step = float(rate_radps) * float(dt_s)
        self.k_ps = float(pitch_support_gain)
        self.sup_max = float(pitch_support_max_rad)
        self.step_max = float(step_max_rad)
        self.f_ref = float(f_ref_n)
        self.sched_v = [float(v) for v in schedule_v_mps]
        self.sched_d = [float(d) for d in schedule_rad]
        if len(self.sched_v) != len(self.sched_d) or any(b <= a for a, b in zip(self.sched_v, self.sched_v[1:])):
            raise ValueError("tilt schedule: speeds must increase and match the tilts in number")
        self.w_sched = float(schedule_weight)
        self.v_dir_full, self.v_dir_off = float(v_direction_full_mps), float(v_direction_off_mps)
        if not self.v_dir_off > self.v_dir_full:
            raise ValueError("tilt: v_direction_off must be above v_direction_full")
        # the compiled step's (controller_kernels.tilt_step) constants, schedule and state [delta_cmd]
        tp = np.zeros(N_TPAR)
        tp[T_LO], tp[T_HI], tp[T_RATE], tp[T_KPS], tp[T_SUPMAX] = (
            self.lo,
            self.hi,
            self.rate_step,
            self.k_ps,
            self.sup_max,
        )
        tp[T_STEPMAX], tp[T_FREF], tp[T_WSCHED], tp[T_VFULL], tp[T_VOFF] = (
            self.step_max,
            self.f_ref,
            self.w_sched,
            self.v_dir_full,
            self.v_dir_off,
        )
        self._par, self._sched_v, self._sched_d = tp, np.array(self.sched_v), np.array(self.sched_d)
        self._state = np.array([self.hi])
        warm_up()

    @property
    def delta_cmd(self) -> float:
        """The last tilt command (rad, both wings)."""
        return float(self._state[0])

    @delta_cmd.setter
    def delta_cmd(self, value: float) -> None:
        self._state[0] = value

    def reset(self, delta_rad: float) -> None:
        self.delta_cmd = min(max(float(delta_rad), self.lo), self.hi)

    def scheduled(self, v_x_mps: float) -> float:
        """Preferred tilt (rad) at forward speed v_x (m/s): linear in the schedule, held at its ends."""
        v, d = self.sched_v, self.sched_d
        if v_x_mps <= v[0]:
            return d[0]
        i = bisect_left(v, v_x_mps)  # first i with v_x <= v[i]
        if i == len(v):
            return d[-1]
        f = (v_x_mps - v[i - 1]) / (v[i] - v[i - 1])
        return d[i - 1] + f * (d[i] - d[i - 1])

    def newton_tilt_step(
        self,
        e_x: float,
        e_z: float,
        bT_x: float,
        bT_z: float,
        bd_x: float,
        bd_z: float,
        t_sum: float,
        t_sum_max: float,
        d_pref: float,
        w_pref: float,
    ) -> float:
        """d_delta (rad) of the damped least-squares split of the force error (module docstring);
        the total thrust stays in [0, t_sum_max]: if the split asks for more or less, the thrust
        change is fixed at that bound and the tilt takes the remaining error alone. d_pref (rad) is
        the step to the preferred (scheduled) tilt, with weight w_pref (dimensionless: the force
        error counts in units of f_ref, the tilt in rad)."""
        fr, lam, w = self.f_ref, 1e-4, w_pref
        # normal equations in (dT, f_ref d_delta), regularised
        a11 = bT_x * bT_x + bT_z * bT_z + lam
        a12 = (bT_x * bd_x + bT_z * bd_z) / fr
        a22 = (bd_x * bd_x + bd_z * bd_z) / (fr * fr) + w
        r1 = bT_x * e_x + bT_z * e_z
        r2 = (bd_x * e_x + bd_z * e_z) / fr + w * fr * d_pref
        det = a11 * a22 - a12 * a12
        if not det > 0.0:  # no thrust and no schedule pull (on the gear): no step
            return 0.0
        d_t = (a22 * r1 - a12 * r2) / det
        d_scaled = (a11 * r2 - a12 * r1) / det
        if not 0.0 <= t_sum + d_t <= t_sum_max:
            d_t = min(max(t_sum + d_t, 0.0), t_sum_max) - t_sum
            d_scaled = (r2 - a12 * d_t) / a22
        return max(-self.step_max, min(self.step_max, d_scaled / fr))

    def direction_tilt_step(self, e_x: float, e_z: float, t_sum: float, delta: float) -> float:
        """d_delta (rad) that points the thrust line along the line of action of the propulsive
        share of the desired force f_p = f_des - f_aero = e + T_sum x_W(delta) (x-z body axes, N):
        asin of the sine of the angle from x_W(delta) = (cos delta, -sin delta) to f_p, in
        [-pi/2, pi/2] and continuous in f_p (module docstring). The step fades out as |f_p| falls
        below 0.1 f_ref (no direction without a force, e.g. on the gear)."""
        fx = e_x + t_sum * math.cos(delta)
        fz = e_z - t_sum * math.sin(delta)
        n = math.hypot(fx, fz)
        if n == 0.0:
            return 0.0
        # x_W x f_p (y component, sign flipped so that positive turns the line towards hover) / |f_p|
        sin_a = (-fz * math.cos(delta) - fx * math.sin(delta)) / n
        return math.asin(max(-1.0, min(1.0, sin_a))) * min(1.0, n / (0.1 * self.f_ref))

    def step(
        self,
        e_x: float,
        e_z: float,
        bT_x: float,
        bT_z: float,
        bd_x: float,
        bd_z: float,
        t_sum: float,
        t_sum_max: float,
        delta_actual_rad: float,
        theta_rad: float,
        theta_d_rad: float,
        v_x_mps: float,
    ) -> TiltOutput:
        """Tilt command and pitch support for the x-z force error (e_x, e_z) in B (N), with the
        current total thrust t_sum and its maximum (N) and the forward speed v^C_x (m/s): the pull
        to the schedule scheduled(v_x) with weight w_s min(1, (v_x / v_direction_full)^2), the
        Newton step (newton_tilt_step) blended with weight beta into the direction law
        (direction_tilt_step), the demand iota_d, its clipped and rate-limited command and the
        pitch support (0 if not finite). Compiled: controller_kernels.tilt_step, the same
        arithmetic as the three methods above (a test compares)."""
        cmd, sup, iota = tilt_step(
            self._par, self._sched_v, self._sched_d, self._state,
            *(float(v) for v in (e_x, e_z, bT_x, bT_z, bd_x, bd_z, t_sum, t_sum_max, delta_actual_rad, theta_rad)),
            float(theta_d_rad), float(v_x_mps),
        )  # fmt: skip
        return TiltOutput(cmd, sup, iota)
