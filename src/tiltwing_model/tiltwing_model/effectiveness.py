"""Pseudo-control effectiveness for the control allocation (sec:fdm, fig:cascade).

nu = [f_x, f_z, m_x, m_y, m_z]: body-axis force (N) and moment about the CG (N m) of the
aero-propulsive model (stations, fuselage, fins, air brake; no gravity, no gear) at state x and
actual actuators u, and B = d nu / d u (5 x 15, layout of tiltwing_common.actuator_layout).

The model's structure keeps this cheap: thrust T_i acts only through station i (its thrust line,
reaction torque and the slipstream over its own strip), a tilt only through the 4 stations of its
wing, an elevon only through the 2 stations of its half wing, the air brake only through the
airframe term. Each station gives its loads and their derivatives in its own T, tilt and elevon
in one analytic pass (ForceModel.station_jacobian); the air-brake column is analytic too
(ForceModel.airbrake_column). 8 station passes per call, no finite differences, compiled as
tiltwing_model.kernels.effectiveness.
"""

from __future__ import annotations

import numpy as np

from .forces import force_model


def pseudo_control_effectiveness(x12, u_actual, vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(nu (5), B (5 x 15)) at state x12 (12) and actual actuators u (15) of ``vehicle``'s model
    (forces.force_model); see the module doc."""
    return force_model(vehicle).effectiveness(x12, u_actual)
