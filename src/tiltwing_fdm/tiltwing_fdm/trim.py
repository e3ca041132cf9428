"""Trim of the tandem tilt-wing: hover and level flight at a given airspeed (sec:config).

Level, unaccelerated, wings-level flight at airspeed V (m/s) and fuselage pitch theta (rad,
default 0): v^B = V (cos theta, 0, sin theta), so alpha = theta and gamma = 0. Symmetric inputs:
thrust T_front (props 1-4), T_rear (5-8), elevons front pair delta_f, rear pair delta_r, one tilt
for both wings (the paper's aligned-tilt assumption), no air brake. The trim solves
f_x = f_z = m_y = 0 (body, gravity included) with these five unknowns inside the actuator limits,
choosing among the solutions the one with the least total thrust, elevon deflection and
front/rear thrust split (SLSQP from scipy). Hover fixes the tilt at its upper limit (90 deg).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from tiltwing_model.forces import force_model
from tiltwing_model.limits import actuator_limits

from tiltwing_common.actuator_layout import ELEVON, N_U, THRUST, TILT
from tiltwing_common.frames import rotation_nb
from tiltwing_common.phases import PhaseBoundaries


@dataclass
class TrimResult:
    """Trimmed actuators u (15, tiltwing_common.actuator_layout), pitch and angle of attack (rad),
    the norm of the remaining body loads [f (N); m (N m)] with gravity, and whether trim is within limits."""

    u: np.ndarray
    theta_rad: float
    alpha_rad: float
    residual: float
    ok: bool
    v_mps: float = 0.0
    altitude_m: float = 100.0

    def state(self) -> np.ndarray:
        """12-state of this trim at north = east = 0 (for TiltwingModel.reset)."""
        th = self.theta_rad
        return np.array(
            [
                0.0,
                0.0,
                -self.altitude_m,
                0.0,
                th,
                0.0,
                self.v_mps * math.cos(th),
                0.0,
                self.v_mps * math.sin(th),
                0.0,
                0.0,
                0.0,
            ]
        )


# largest tilt change per m/s of the corridor (trim_corridor): at 10 deg per m/s the tilt's 30 deg/s
# (tab:Vars) follows the corridor while the speed changes at up to 3 m/s^2, above the mean
# deceleration through 30-40 m/s in closed loop (2.3-2.4 m/s^2; fdm README "Trim")
TILT_SLOPE_MAX_RADPMPS = math.radians(10.0)


def _u_from(z: np.ndarray) -> np.ndarray:
    tilt, tf, tr, ef, er = z
    u = np.zeros(N_U)
    u[0:4], u[4:8] = tf, tr
    u[TILT] = tilt
    u[10:12], u[12:14] = ef, er
    return u


def _loads_with_gravity(vehicle, x: list, u: np.ndarray) -> np.ndarray:
    fm = force_model(vehicle)
    R = rotation_nb(x[3], x[4], x[5])
    f, m, _ = fm.loads(x, tuple(u.tolist()), R)
    w = vehicle.mass_kg * vehicle.g_mps2
    return np.array([f[0] + w * R[6], f[1] + w * R[7], f[2] + w * R[8], m[0], m[1], m[2]])


def _solve(
    vehicle,
    v_mps: float,
    theta_rad: float,
    altitude_m: float,
    tilt_fixed: float | None,
    z0: np.ndarray | None = None,
    tilt_range: tuple[float, float] | None = None,
    only_z0: bool = False,
) -> TrimResult:
    """Least-effort trim (module docstring). tilt_fixed pins the tilt; tilt_range (rad) narrows
    its bounds; z0 is tried first, and with only_z0 the generic starts are replaced by z0 with its
    tilt moved to either end and the middle of tilt_range (continuation, trim_corridor)."""
    lo, hi, _ = actuator_limits(vehicle)
    x = [
        0.0,
        0.0,
        -altitude_m,
        0.0,
        theta_rad,
        0.0,
        v_mps * math.cos(theta_rad),
        0.0,
        v_mps * math.sin(theta_rad),
        0.0,
        0.0,
        0.0,
    ]
    w = vehicle.mass_kg * vehicle.g_mps2
    tmax, emax = hi[THRUST][0], hi[ELEVON][0]
    scale = np.array([w, w, w * 1.0])
    t_lo, t_hi = (lo[8], hi[8]) if tilt_range is None else (max(lo[8], tilt_range[0]), min(hi[8], tilt_range[1]))
    bounds = [
        (t_lo, t_hi) if tilt_fixed is None else (tilt_fixed, tilt_fixed),
        (lo[0], hi[0]),
        (lo[4], hi[4]),
        (lo[10], hi[10]),
        (lo[12], hi[12]),
    ]

    def eqs(z):
        r = _loads_with_gravity(vehicle, x, _u_from(z))
        return r[[0, 2, 4]] / scale

    def cost(z):
        return ((z[1] + z[2]) * 4.0 / w) ** 2 + (z[3] / emax) ** 2 + (z[4] / emax) ** 2 + ((z[1] - z[2]) / tmax) ** 2

    starts = [] if z0 is None else [np.asarray(z0, dtype=float)]
    if only_z0 and z0 is not None:
        for t in (t_lo, 0.5 * (t_lo + t_hi), t_hi):
            zs = np.array(z0, dtype=float)
            zs[0] = t
            starts.append(zs)
            starts.append(np.array([t, zs[1], zs[2], 0.0, 0.0]))
    else:
        tilts = [tilt_fixed] if tilt_fixed is not None else [hi[8], 0.7, 0.15]
        starts += [np.array([t, f * w / 8, f * w / 8, 0.0, 0.0]) for t in tilts for f in (1.0, 0.15)]
    best = None  # (infeasible?, cost, z, residual norm)
    for start in starts:
        res = minimize(
            cost,
            start,
            method="SLSQP",
            bounds=bounds,
            constraints=[{"type": "eq", "fun": eqs}],
            options={"maxiter": 200, "ftol": 1e-12},
        )
        z = np.clip(res.x, [b[0] for b in bounds], [b[1] for b in bounds])
        rn = float(np.linalg.norm(_loads_with_gravity(vehicle, x, _u_from(z))))
        cand = (rn >= 1e-3 * w, cost(z) if rn < 1e-3 * w else rn, z, rn)
        if best is None or cand[:2] < best[:2]:
            best = cand
    _, _, z, rn = best
    u = _u_from(z)
    ok = bool(rn < 1e-3 * w and np.all(u >= lo - 1e-9) and np.all(u <= hi + 1e-9))
    return TrimResult(
        u=u, theta_rad=theta_rad, alpha_rad=theta_rad, residual=rn, ok=ok, v_mps=v_mps, altitude_m=altitude_m
    )


def trim_hover(vehicle, altitude_m: float = 100.0) -> TrimResult:
    """Hover trim out of ground effect: tilt at its upper limit (90 deg), level attitude, zero
    velocity; thrust front/rear and elevons from f_x = f_z = m_y = 0."""
    lo, hi, _ = actuator_limits(vehicle)
    return _solve(vehicle, 0.0, 0.0, altitude_m, tilt_fixed=float(hi[8]))


def trim_cruise(
    vehicle, v_mps: float, theta_rad: float = 0.0, altitude_m: float = 100.0, z0: np.ndarray | None = None
) -> TrimResult:
    """Level-flight trim at airspeed v_mps (m/s) and fuselage pitch theta_rad: tilt (both wings),
    thrust front/rear and elevons front/rear from f_x = f_z = m_y = 0 within the actuator limits."""
    if not math.isfinite(v_mps) or v_mps < 0.0:
        raise ValueError(f"v_mps = {v_mps} must be finite and >= 0")
    return _solve(vehicle, float(v_mps), float(theta_rad), altitude_m, None, z0)


def trim_corridor(
    vehicle,
    v_max_mps: float = 70.0,
    dv_mps: float = 0.5,
    tilt_slope_max_radpmps: float = TILT_SLOPE_MAX_RADPMPS,
    phases: PhaseBoundaries = PhaseBoundaries(),  # noqa: B008 - frozen: a shared default stays as it is
    altitude_m: float = 100.0,
) -> list[TrimResult]:
    """The transition corridor: level-flight trims at fuselage pitch 0 from hover (0 m/s) to
    v_max_mps in steps of dv_mps (m/s), by continuation in speed. Each trim starts from the one
    before, and its tilt stays within s dv of it (s = tilt_slope_max_radpmps, rad per m/s) and
    below the line that reaches the cruise bound at V_t/c with that slope,
        delta <= delta_c,max + s max(0, V_t/c - V)          (sec:config: 12 deg at 37 m/s),
    so the branch is continuous and is in cruise at V_t/c; within these bounds the least-effort
    trim (module docstring) is taken.
    Why: level trim exists on two bands of tilt, thrust-borne (wing stalled, sum T/W 0.5-0.8) and
    wing-borne (sum T/W about 0.11), which between 24 and 35.5 m/s are separated by tilts with no
    level trim within the actuator limits; from 36 m/s on they join (fdm README "Trim"). The
    least-effort trim of one speed jumps between the bands, and a continuation by least effort
    alone stays on the thrust-borne band to 41 m/s (26 deg at 37 m/s). The cruise line makes the
    branch leave it where the bands join, at the slope bound.
    The first speed without a trim within these bounds ends the list: no continuous branch on."""
    if not (math.isfinite(v_max_mps) and v_max_mps > 0.0 and dv_mps > 0.0 and tilt_slope_max_radpmps > 0.0):
        raise ValueError("v_max_mps, dv_mps and tilt_slope_max_radpmps must be finite and > 0")
    s = float(tilt_slope_max_radpmps)
    out = [trim_hover(vehicle, altitude_m)]
    n = int(math.ceil(v_max_mps / dv_mps - 1e-9))
    for k in range(1, n + 1):
        v = min(k * dv_mps, v_max_mps)
        prev = out[-1]
        step = s * (v - prev.v_mps)
        z0 = np.array([prev.u[TILT][0], prev.u[0], prev.u[4], prev.u[10], prev.u[12]])
        cruise_line = phases.tilt_cruise_max_rad + s * max(0.0, phases.v_tc_mps - v)
        t_range = (z0[0] - step, min(z0[0] + step, cruise_line))
        if t_range[1] < t_range[0]:
            break  # above the cruise line by more than one step
        r = _solve(vehicle, v, 0.0, altitude_m, None, z0, t_range, only_z0=True)
        if not r.ok:
            break
        out.append(r)
    return out
