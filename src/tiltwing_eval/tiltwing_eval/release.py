"""Stick release anywhere (requirement 2 of sec:req): what the aircraft must settle to, measured.

Requirement 2: absence of input continues the current flight state; the side stick can be
released at any time. The command filter (sec:pilotcontrol) defines the state it continues:

* hover damping active (forward channel a velocity command, v^C_x,d <= V_h/t, i.e. FilterOutput
  channel_mode[0] == CMD_VELOCITY): stationary hover, v^C -> 0;
* above V_h/t (forward channel an acceleration command, transition and cruise): steady speed at the
  desired speed frozen at release, wings level, constant heading (straight flight), altitude held;
* except where the active stick's zero point is off centre beyond the stick's dead zone
  (force_feedback.cue_laws: inside the transition band, widened by the capture margin, while an
  acceleration is commanded, "push through the transition"): the released stick rests at that zero
  point, so the transition continues in its direction and ends in stationary hover (zero point
  aft, decelerating) or in steady straight cruise above V_t/c (zero point forward, accelerating);
* a zero point off centre but inside the dead zone (the last 0.5 m/s of a ramp of the widened
  band, or a commanded acceleration that has just changed sign): the stick's own return from the
  pilot's last deflection decides whether the transition goes on, so either end state is right:
  stationary hover or steady straight flight.

A release is "hand off the stick, heave switch centred" (no input at all): HandInput.off(0).
``settled_figures`` measures the final window of a release flight; the bands that judge them are
the caller's (test/mission states them). SI units, radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from force_feedback.hand import HandInput
from tiltwing_common.frames import euler_rates_stack
from tiltwing_fcs.interfaces import CMD_VELOCITY

HOVER_EXPECTED, STEADY_EXPECTED = "stationary hover", "steady straight flight"
CRUISE_EXPECTED = "steady straight cruise"
HOVER_OR_STEADY = "stationary hover or steady straight flight"


class HandOff:
    """A pilot that never touches the stick or the heave switch."""

    def step(self, t_s, outputs) -> HandInput:
        return HandInput.off(0.0)


def expected_state(channel_mode_vx: int, zero_point_x: float = 0.0, dead_zone: float = 0.1) -> str:
    """What the aircraft settles to after a release (module docstring), from the forward channel's
    mode and the longitudinal zero point of the active stick at release (beyond the stick's dead
    zone it acts as a held deflection)."""
    if int(channel_mode_vx) == CMD_VELOCITY or zero_point_x < -dead_zone:
        return HOVER_EXPECTED
    if zero_point_x > dead_zone:
        return CRUISE_EXPECTED
    if zero_point_x != 0.0:
        return HOVER_OR_STEADY
    return STEADY_EXPECTED


@dataclass
class SettledFigures:
    """Final-window figures of a release flight (window = last ``window_s`` seconds)."""

    v_c_end_mps: np.ndarray  # v^C at the end, m/s
    v_x_change_mps: float  # v^C_x change over the window, m/s
    max_abs_v_yz_mps: float  # max |v^C_y|, |v^C_z| in the window, m/s
    max_abs_phi_rad: float  # in the window
    max_abs_theta_rad: float  # in the window
    max_abs_psi_dot_radps: float  # in the window
    max_abs_omega_radps: float  # in the window, any axis
    altitude_change_m: float  # over the window, m
    on_ground_end: bool


def settled_figures(traj: dict, window_s: float = 5.0) -> SettledFigures:
    t = np.asarray(traj["t"], float)
    w = t >= t[-1] - window_s
    v = traj["y.v_c_mps"][w]
    e = traj["y.euler_rad"][w]
    om = traj["y.omega_b_radps"][w]
    h = traj["y.altitude_m"][w]
    return SettledFigures(
        v_c_end_mps=v[-1].copy(),
        v_x_change_mps=float(v[-1, 0] - v[0, 0]),
        max_abs_v_yz_mps=float(np.max(np.abs(v[:, 1:]))),
        max_abs_phi_rad=float(np.max(np.abs(e[:, 0]))),
        max_abs_theta_rad=float(np.max(np.abs(e[:, 1]))),
        max_abs_psi_dot_radps=float(np.max(np.abs(euler_rates_stack(e, om)[:, 2]))),
        max_abs_omega_radps=float(np.max(np.abs(om))),
        altitude_change_m=float(h[-1] - h[0]),
        on_ground_end=bool(traj["y.on_ground"][-1]),
    )
