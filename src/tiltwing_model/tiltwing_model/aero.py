"""Section data of the tilt wings' strip aerodynamics (sec:config), packed for the kernels.

The strip model itself (local velocity in the tilted wing frame W, slipstream, attached flow
blended into a flat plate) is kernels.strip_loads; its docstring states the equations. AeroCoeffs
names the section numbers it takes, derived from the vehicle data.
"""

from __future__ import annotations

import math
from typing import NamedTuple


class AeroCoeffs(NamedTuple):
    """Section data of the blended attached/flat-plate model (all per rad where angular)."""

    cl_alpha: float  # 3D lift slope, 1/rad
    alpha0: float  # zero-lift angle, rad
    alpha_stall: float  # blend centre, rad
    blend: float  # blend half-width, rad
    cd0: float
    k_induced: float  # 1 / (pi e AR)
    cd90: float
    cm0: float
    tau_e: float  # elevon: d alpha_eff / d delta_e, attached flow
    cm_e: float  # d C_m / d delta_e, 1/rad
    tau_e_stalled: float  # elevon: d alpha_eff / d delta_e on the flat-plate part

    @staticmethod
    def from_vehicle(vehicle) -> AeroCoeffs:
        val = vehicle.values
        return AeroCoeffs(
            cl_alpha=vehicle.cl_alpha_per_rad,
            alpha0=val["aero.alpha0_rad"],
            alpha_stall=val["aero.alpha_stall_rad"],
            blend=val["aero.stall_blend_rad"],
            cd0=val["aero.cd0"],
            k_induced=1.0 / (math.pi * val["aero.oswald"] * vehicle.aspect_ratio),
            cd90=val["aero.cd90"],
            cm0=val["aero.cm0"],
            tau_e=val["aero.elevon_tau"],
            cm_e=val["aero.elevon_cm_per_rad"],
            tau_e_stalled=val["aero.elevon_tau_stalled"],
        )
