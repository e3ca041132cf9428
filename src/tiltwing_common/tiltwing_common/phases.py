"""Flight phases of the tandem tilt-wing (sec:config), reported by fdm and command filter alike.

Hover: V_min <= v^C_x <= V_h/t. Cruise: V_t/c <= v^C_x <= V_max and tilt <= 12 deg.
Transition: everything in between. The phase is information for the pilot, plots and tests;
no control law switches on it (requirement 3 of sec:req, "no mode switching").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

HOVER, TRANSITION, CRUISE = 0, 1, 2
NAMES = {HOVER: "hover", TRANSITION: "transition", CRUISE: "cruise"}


@dataclass(frozen=True)
class PhaseBoundaries:
    """Phase boundaries of sec:config, in m/s and rad."""

    v_min_mps: float = -5.0
    v_ht_mps: float = 10.0
    v_tc_mps: float = 37.0
    v_max_mps: float = 70.0
    tilt_cruise_max_rad: float = math.radians(12.0)


def flight_phase(v_c_x_mps: float, tilt_rad: float, b: PhaseBoundaries = PhaseBoundaries()) -> int:
    """Phase (HOVER, TRANSITION or CRUISE) from the control-frame forward speed v^C_x (m/s) and
    the wing tilt (rad, 0 = cruise, pi/2 = hover), by the boundaries of sec:config.

    Speeds below V_min count as hover (backward flight is a hover manoeuvre); above V_max as cruise.
    """
    if v_c_x_mps <= b.v_ht_mps:
        return HOVER
    if v_c_x_mps >= b.v_tc_mps and tilt_rad <= b.tilt_cruise_max_rad:
        return CRUISE
    return TRANSITION
