"""ISA constants (troposphere) of the model: air density for the strip loads and V_CAS.

The formulas are kernels.density and kernels.calibrated_airspeed; these constants are packed
into their prm vector (forces.ForceModel), not imported by the kernels (numba's cache would not
see a change here). G0 = 9.80665 m/s^2 is the ISA's own defining constant of the barometric
formula, part of the standard atmosphere, not the gravity of the model
(tiltwing_common.frames.G_MPS2, 9.81).
"""

from __future__ import annotations

import math

T0_K, P0_PA = 288.15, 101325.0
LAPSE_KPM, R_JPKGK, GAMMA, G0 = 0.0065, 287.05287, 1.4, 9.80665
RHO0_KGPM3 = P0_PA / (R_JPKGK * T0_K)  # 1.2250 kg/m^3
A0_MPS = math.sqrt(GAMMA * R_JPKGK * T0_K)
BARO_EXP = G0 / (LAPSE_KPM * R_JPKGK)  # exponent of p / p_0 = (T / T_0)^BARO_EXP
