"""Actuator position and rate limits and time constants of the vehicle (sec:config, tab:Vars).

u = [T_1..8 (N), delta_w,1..2 (rad), delta_e,1..4 (rad), delta_ab (rad)], the layout of
tiltwing_common.actuator_layout (the kernels' U_* name the same entries; test_fdm_kernels checks it).
"""

from __future__ import annotations

import numpy as np

from tiltwing_common.actuator_layout import AIRBRAKE, ELEVON, N_U, THRUST, TILT


def actuator_limits(vehicle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lo[15], hi[15], rate_max[15]) in SI units: N, rad and N/s, rad/s."""
    val = vehicle.values
    lo, hi, rate = np.zeros(N_U), np.zeros(N_U), np.zeros(N_U)
    lo[THRUST], hi[THRUST], rate[THRUST] = 0.0, val["act.thrust_max_n"], val["act.thrust_rate_nps"]
    lo[TILT], hi[TILT], rate[TILT] = val["act.tilt_min_rad"], val["act.tilt_max_rad"], val["act.tilt_rate_radps"]
    e = val["act.elevon_max_rad"]
    lo[ELEVON], hi[ELEVON], rate[ELEVON] = -e, e, val["act.elevon_rate_radps"]
    lo[AIRBRAKE], hi[AIRBRAKE], rate[AIRBRAKE] = 0.0, val["act.airbrake_max_rad"], val["act.airbrake_rate_radps"]
    return lo, hi, rate


def actuator_time_constants(vehicle) -> np.ndarray:
    """First-order time constants (s) of the 15 actuators (motor/servo bandwidth)."""
    val = vehicle.values
    tau = np.zeros(N_U)
    tau[THRUST] = val["act.thrust_tau_s"]
    tau[TILT] = val["act.tilt_tau_s"]
    tau[ELEVON] = val["act.elevon_tau_s"]
    tau[AIRBRAKE] = val["act.airbrake_tau_s"]
    return tau


def actuator_step_gains(vehicle, dt_s: float) -> np.ndarray:
    """Share g = 1 - exp(-dt/tau) of a commanded change that each of the 15 first-order actuators
    delivers within one step of dt_s (s); the discretisation the plant's actuators step with
    (tiltwing_fdm.actuators)."""
    return 1.0 - np.exp(-float(dt_s) / actuator_time_constants(vehicle))


def idle_actuators(vehicle) -> np.ndarray:
    """On-ground idle: zero thrust, wings at the hover tilt limit, surfaces and air brake neutral."""
    lo, hi, _ = actuator_limits(vehicle)
    u = np.zeros(N_U)
    u[TILT] = hi[TILT]
    return u


def within_limits(u, vehicle, tol: float = 1e-9) -> np.ndarray:
    """Boolean mask of the 15 entries of u that are finite and inside [lo - tol, hi + tol]."""
    lo, hi, _ = actuator_limits(vehicle)
    u = np.asarray(u, dtype=float)
    return np.isfinite(u) & (u >= lo - tol) & (u <= hi + tol)
