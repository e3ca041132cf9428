"""Pure-Python statements of the model's physics, for the tests only (sec:config).

The simulation and the onboard model run the compiled kernels (tiltwing_model.kernels,
tiltwing_fdm.kernels); these plain functions state the same physics one piece at a time, so a
test can check the fused kernels against an independent, readable composition: the blended
section coefficients and one strip's force, momentum theory's induced velocity, the ISA and a
generic RK4 step (the rotation R_NB's statement is tiltwing_common.frames.rotation_nb).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from tiltwing_model.aero import AeroCoeffs
from tiltwing_model.atmosphere import A0_MPS, BARO_EXP, GAMMA, LAPSE_KPM, P0_PA, R_JPKGK, RHO0_KGPM3, T0_K


# ---- strip aerodynamics ------------------------------------------------------------------------
def coefficients(alpha: float, delta_e: float, c: AeroCoeffs) -> tuple[float, float, float]:
    """(C_L, C_D, C_m) at angle of attack alpha (rad, any value in -pi..pi) and elevon delta_e (rad).

    Attached: C_L = a (alpha - alpha0 + tau delta_e), C_D = cd0 + k C_L^2, C_m = cm0 + cm_e delta_e.
    Flat plate at a_f = alpha + tau_s delta_e: C_L = cd90/2 sin(2 a_f), C_D = cd0 + cd90 sin^2 a_f,
    C_m = cm0 - cd90/4 sin a_f (the elevon still turns the flow of a stalled strip, less).
    Weight of the flat plate s = (1 + tanh((alpha^2 - alpha_s^2) / (2 alpha_s blend))) / 2: smooth in
    alpha, even, and the same at -pi and pi, so coefficients are continuous around the circle.
    """
    cla, a0, als, blend, cd0, k, cd90, cm0, tau, cme, tau_s = c
    x = (alpha * alpha - als * als) / (2.0 * als * blend)
    s = 0.5 * (1.0 + math.tanh(x)) if x < 40.0 else 1.0
    af = alpha + tau_s * delta_e
    sa = math.sin(af)
    cl_a = cla * (alpha - a0 + tau * delta_e)
    cd_a = cd0 + k * cl_a * cl_a
    cm_a = cm0 + cme * delta_e
    cl_f = cd90 * sa * math.cos(af)
    cd_f = cd0 + cd90 * sa * sa
    cm_f = cm0 - 0.25 * cd90 * sa
    t = 1.0 - s
    return t * cl_a + s * cl_f, t * cd_a + s * cd_f, t * cm_a + s * cm_f


def strip_force_w(
    u_f: float,
    w_f: float,
    u_slip: float,
    eta: float,
    delta_e: float,
    rho: float,
    area: float,
    chord: float,
    c: AeroCoeffs,
) -> tuple[float, float, float, float]:
    """Force (X_W, Z_W, N) and pitching moment about y_W (N m) of one strip, plus its alpha (rad).

    u_f, w_f: strip velocity relative to the air in W (m/s) without slipstream; u_slip: the
    slipstream's extra chordwise speed (m/s) over the immersed fraction eta of the strip area.
    Alpha comes from the area-weighted chordwise speed u_e = u_f + eta u_slip; the dynamic pressure
    is area-weighted: q = rho/2 [eta ((u_f + u_slip)^2 + w^2) + (1 - eta)(u_f^2 + w^2)].
    X_W = q S (C_L sin a - C_D cos a), Z_W = -q S (C_L cos a + C_D sin a), M = q S c C_m.
    """
    u_e = u_f + eta * u_slip
    ve2 = u_e * u_e + w_f * w_f
    if ve2 < 1e-12:
        return 0.0, 0.0, 0.0, 0.0
    us = u_f + u_slip
    w2 = w_f * w_f
    qs = 0.5 * rho * area * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
    alpha = math.atan2(w_f, u_e)
    cl, cd, cm = coefficients(alpha, delta_e, c)
    k = qs / math.sqrt(ve2)
    return k * (cl * w_f - cd * u_e), -k * (cl * u_e + cd * w_f), qs * chord * cm, alpha


# ---- propellers --------------------------------------------------------------------------------
def induced_velocity(thrust_n: float, v0_mps: float, rho: float, disc_area_m2: float) -> float:
    """Momentum-theory induced velocity at the disc, m/s (>= 0), for thrust >= 0 and axial inflow
    v0 (m/s, + into the disc): w = -V0/2 + sqrt(V0^2/4 + T/(2 rho A)); in axial descent (V0 < 0)
    the hover value (V0 taken as 0), so zero thrust always gives zero induced velocity."""
    h = 0.5 * max(v0_mps, 0.0)
    return -h + math.sqrt(h * h + max(thrust_n, 0.0) / (2.0 * rho * disc_area_m2))


# ---- atmosphere --------------------------------------------------------------------------------
def isa(h_m: float) -> tuple[float, float, float, float]:
    """(rho kg/m^3, p Pa, T K, speed of sound m/s) at geopotential altitude h_m (clamped to 0..11 km)."""
    h = min(max(h_m, -500.0), 11000.0)
    t = T0_K - LAPSE_KPM * h
    p = P0_PA * (t / T0_K) ** BARO_EXP
    return p / (R_JPKGK * t), p, t, math.sqrt(GAMMA * R_JPKGK * t)


def density(h_m: float) -> float:
    """ISA air density, kg/m^3, at altitude h_m."""
    h = min(max(h_m, -500.0), 11000.0)
    t = T0_K - LAPSE_KPM * h
    return RHO0_KGPM3 * (t / T0_K) ** (BARO_EXP - 1.0)


def calibrated_airspeed(v_tas_mps: float, h_m: float) -> float:
    """V_CAS, m/s, from true airspeed by the subsonic compressible pitot relation (ISA, no wind)."""
    _, p, _, a = isa(h_m)
    mach = v_tas_mps / a
    qc = p * ((1.0 + 0.2 * mach * mach) ** 3.5 - 1.0)
    return A0_MPS * math.sqrt(5.0 * ((qc / P0_PA + 1.0) ** (2.0 / 7.0) - 1.0))


# ---- rigid body --------------------------------------------------------------------------------
def rk4_step(f: Callable[[list], list], x: list, dt: float) -> list:
    """One classical fixed-step RK4 step of dx/dt = f(x) over dt (s), plain float lists."""
    k1 = f(x)
    h = 0.5 * dt
    k2 = f([a + h * b for a, b in zip(x, k1)])
    k3 = f([a + h * b for a, b in zip(x, k2)])
    k4 = f([a + dt * b for a, b in zip(x, k3)])
    s = dt / 6.0
    return [a + s * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
