"""ISA atmosphere (troposphere, 0..11 km) and calibrated airspeed, plain floats for speed.

Used by the strip model (sec:config) for the air density and by the outputs for V_CAS.
G0 = 9.80665 m/s^2 is the ISA's own defining constant of the barometric formula, part of the
standard atmosphere, not the gravity of the model (tiltwing_common.frames.G_MPS2, 9.81).
"""
from __future__ import annotations

import math

T0_K, P0_PA = 288.15, 101325.0
LAPSE_KPM, R_JPKGK, GAMMA, G0 = 0.0065, 287.05287, 1.4, 9.80665
RHO0_KGPM3 = P0_PA / (R_JPKGK * T0_K)   # 1.2250 kg/m^3
A0_MPS = math.sqrt(GAMMA * R_JPKGK * T0_K)
_EXP = G0 / (LAPSE_KPM * R_JPKGK)


def isa(h_m: float) -> tuple[float, float, float, float]:
    """(rho kg/m^3, p Pa, T K, speed of sound m/s) at geopotential altitude h_m (clamped to 0..11 km)."""
    h = min(max(h_m, -500.0), 11000.0)
    t = T0_K - LAPSE_KPM * h
    p = P0_PA * (t / T0_K) ** _EXP
    return p / (R_JPKGK * t), p, t, math.sqrt(GAMMA * R_JPKGK * t)


def density(h_m: float) -> float:
    """ISA air density, kg/m^3, at altitude h_m."""
    h = min(max(h_m, -500.0), 11000.0)
    t = T0_K - LAPSE_KPM * h
    return RHO0_KGPM3 * (t / T0_K) ** (_EXP - 1.0)


def calibrated_airspeed(v_tas_mps: float, h_m: float) -> float:
    """V_CAS, m/s, from true airspeed by the subsonic compressible pitot relation (ISA, no wind)."""
    _, p, _, a = isa(h_m)
    mach = v_tas_mps / a
    qc = p * ((1.0 + 0.2 * mach * mach) ** 3.5 - 1.0)
    return A0_MPS * math.sqrt(5.0 * ((qc / P0_PA + 1.0) ** (2.0 / 7.0) - 1.0))
