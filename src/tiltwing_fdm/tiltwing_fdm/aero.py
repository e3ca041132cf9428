"""Minimal strip aerodynamics of the tilt wings (sec:config), plain floats.

Each wing strip sits in the slipstream of one propeller. Its local velocity (free stream, body
rotation, slipstream) is resolved in the tilted wing frame W (x_W along the chord towards the
leading edge, z_W normal to it, y_W = y_B): x_W = (cos d, 0, -sin d)_B, z_W = (sin d, 0, cos d)_B
for the tilt d (0 = cruise, pi/2 = hover). Lift and drag follow an attached-flow model (3D lift
slope, induced drag, elevon as an alpha shift) blended smoothly into flat-plate behaviour, so the
force is continuous over alpha in -180..180 deg.

coefficients() and strip_force_w() are the reference statement of the model;
kernels.strip_loads (compiled, behind forces.ForceModel.strip_loads) runs the same algebra fused
into one function (the model's innermost loop), and test_fdm_aero_prop checks the two agree.
"""
from __future__ import annotations

import math
from typing import NamedTuple


class AeroCoeffs(NamedTuple):
    """Section data of the blended attached/flat-plate model (all per rad where angular)."""

    cl_alpha: float      # 3D lift slope, 1/rad
    alpha0: float        # zero-lift angle, rad
    alpha_stall: float   # blend centre, rad
    blend: float         # blend half-width, rad
    cd0: float
    k_induced: float     # 1 / (pi e AR)
    cd90: float
    cm0: float
    tau_e: float         # elevon: d alpha_eff / d delta_e, attached flow
    cm_e: float          # d C_m / d delta_e, 1/rad
    tau_e_stalled: float  # elevon: d alpha_eff / d delta_e on the flat-plate part

    @staticmethod
    def from_vehicle(v) -> "AeroCoeffs":
        p = v.p
        return AeroCoeffs(v.cl_alpha_per_rad, p["aero.alpha0_rad"], p["aero.alpha_stall_rad"],
                          p["aero.stall_blend_rad"], p["aero.cd0"],
                          1.0 / (math.pi * p["aero.oswald"] * v.aspect_ratio), p["aero.cd90"],
                          p["aero.cm0"], p["aero.elevon_tau"], p["aero.elevon_cm_per_rad"],
                          p["aero.elevon_tau_stalled"])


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


def strip_force_w(u_f: float, w_f: float, u_slip: float, eta: float, delta_e: float, rho: float,
                  area: float, chord: float, c: AeroCoeffs) -> tuple[float, float, float, float]:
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
