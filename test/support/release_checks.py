"""The end state of a stick release, judged against what the command filter and the active stick
define (tiltwing_eval.release), with the engineering bands of the release tests.

Bands over the last 5 s of a 30 s release flight:
* stationary hover: |v^C| <= 0.1 m/s per axis and |omega^B| <= 0.2 deg/s (a hover a pilot would
  call stationary; the closed loop settles to about 1 mm/s, so the band is not tight against it),
  and no touchdown of its own where the release was airborne;
* steady straight flight: v^C_x change <= 0.05 m/s, |v^C_y|, |v^C_z| <= 0.1 m/s, |phi| <= 0.5 deg,
  |psi_dot| <= 0.1 deg/s, altitude change <= 0.2 m, airborne, V_h/t < v^C_x <= V_max;
* steady straight cruise: the same at V_t/c <= v^C_x (the accelerating transition is complete).
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_eval.release import CRUISE_EXPECTED, HOVER_EXPECTED, HOVER_OR_STEADY, STEADY_EXPECTED, settled_figures

D2R = math.pi / 180.0
V_HT, V_TC, V_MAX = 10.0, 37.0, 70.0  # sec:config


def _hover_faults(f, airborne_at_release: bool) -> list[str]:
    faults = []
    if not np.all(np.abs(f.v_c_end_mps) <= 0.1):
        faults.append("v^C not stationary")
    if not (abs(f.v_x_change_mps) <= 0.1 and f.max_abs_v_yz_mps <= 0.1):
        faults.append("v^C still changing")
    if not f.max_abs_omega_radps <= 0.2 * D2R:
        faults.append("still rotating")
    if airborne_at_release and f.on_ground_end:
        faults.append("touched down by itself")
    return faults


def _steady_faults(f, v_low_mps: float) -> list[str]:
    faults = []
    if not v_low_mps < f.v_c_end_mps[0] <= V_MAX:
        faults.append(f"v^C_x {f.v_c_end_mps[0]:.2f} m/s outside ({v_low_mps:g}, {V_MAX:g}] m/s")
    if not (abs(f.v_x_change_mps) <= 0.05 and f.max_abs_v_yz_mps <= 0.1):
        faults.append("v^C not steady")
    if not (f.max_abs_phi_rad <= 0.5 * D2R and f.max_abs_psi_dot_radps <= 0.1 * D2R):
        faults.append("not straight and wings level")
    if not (abs(f.altitude_change_m) <= 0.2 and not f.on_ground_end):
        faults.append("altitude not held")
    return faults


def release_faults(traj: dict, expect: str, airborne_at_release: bool) -> list[str]:
    """What is wrong with the end of a release flight (empty: it reached ``expect``)."""
    f = settled_figures(traj, window_s=5.0)
    if expect == HOVER_EXPECTED:
        faults = _hover_faults(f, airborne_at_release)
    elif expect == CRUISE_EXPECTED:
        faults = _steady_faults(f, V_TC - 1e-9)
    elif expect == STEADY_EXPECTED:
        faults = _steady_faults(f, V_HT)
    elif expect == HOVER_OR_STEADY:
        hover, steady = _hover_faults(f, airborne_at_release), _steady_faults(f, V_HT)
        faults = [] if not hover or not steady else hover + steady
    else:
        raise ValueError(f"unknown expected state {expect!r}")
    return [f"{', '.join(faults)}: {f}"] if faults else []
