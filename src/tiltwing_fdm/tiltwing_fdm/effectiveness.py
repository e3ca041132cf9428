"""Pseudo-control effectiveness for the control allocation (sec:fdm, fig:cascade).

nu = [f_x, f_z, m_x, m_y, m_z]: body-axis force (N) and moment about the CG (N m) of the
aero-propulsive model (stations, fuselage, fins, air brake; no gravity, no gear) at state x and
actual actuators u, and B = d nu / d u (5 x 15, layout of tiltwing_fdm.layout).

The model's structure keeps this cheap: thrust T_i acts only through station i (its thrust line,
reaction torque and the slipstream over its own strip), a tilt only through the 4 stations of its
wing, an elevon only through the 2 stations of its half wing, the air brake only through the
airframe term. Each station gives its loads and their derivatives in its own T, tilt and elevon
in one analytic pass (ForceModel.station_jacobian); the air-brake column is analytic too
(ForceModel.airbrake_column). 8 station passes per call, no finite differences.
"""
from __future__ import annotations

import numpy as np

from .atmosphere import density
from .model import force_model


def pseudo_control_effectiveness(x12, u_actual, vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(nu (5), B (5 x 15)) at state x12 (12) and actual actuators u (15); see module doc."""
    fm = force_model(vehicle)
    x = x12.tolist() if isinstance(x12, np.ndarray) else [float(v) for v in x12]
    u = u_actual.tolist() if isinstance(u_actual, np.ndarray) else [float(v) for v in u_actual]
    ub, vb, wb, p, q, r = x[6:12]
    rho = density(-x[2])
    jac = fm.station_jacobian
    af = fm.airframe(ub, vb, wb, p, q, r, rho, u[14])
    fx, fz, mx, my, mz = af[0], af[2], af[3], af[4], af[5]
    thrust_cols = []                       # columns of B, each (f_x, f_z, m_x, m_y, m_z)
    tilt = [[0.0] * 5, [0.0] * 5]
    elev = [[0.0] * 5 for _ in range(4)]
    for i, s in enumerate(fm.stations):
        (a, b, c, d, e), dt, dd, de = jac(i, ub, vb, wb, p, q, r, rho, u[i], u[8 + s[4]], u[10 + s[5]])
        fx, fz, mx, my, mz = fx + a, fz + b, mx + c, my + d, mz + e
        thrust_cols += dt
        tw, te = tilt[s[4]], elev[s[5]]
        tw[0], tw[1], tw[2], tw[3], tw[4] = tw[0] + dd[0], tw[1] + dd[1], tw[2] + dd[2], tw[3] + dd[3], tw[4] + dd[4]
        te[0], te[1], te[2], te[3], te[4] = te[0] + de[0], te[1] + de[1], te[2] + de[2], te[3] + de[3], te[4] + de[4]
    flat = thrust_cols + tilt[0] + tilt[1] + elev[0] + elev[1] + elev[2] + elev[3]
    flat += fm.airbrake_column(ub, vb, wb, rho, u[14])
    return np.array((fx, fz, mx, my, mz)), np.fromiter(flat, float, 75).reshape(15, 5).T
