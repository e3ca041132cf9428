"""Pseudo-control effectiveness for the control allocation (sec:fdm, fig:cascade).

nu = [f_x, f_z, m_x, m_y, m_z]: body-axis force (N) and moment about the CG (N m) of the
aero-propulsive model (stations, fuselage, fins, air brake; no gravity, no gear) at state x and
actual actuators u, and B = d nu / d u (5 x 15, layout of tiltwing_fdm.layout).

The model's structure keeps this cheap: thrust T_i acts only through station i (its thrust line,
reaction torque and the slipstream over its own strip), a tilt only through the 4 stations of its
wing, an elevon only through the 2 stations of its half wing, the air brake only through the
airframe term. Each column is a one-sided difference of just those terms (32 station
evaluations instead of 15 evaluations of the whole model).
"""
from __future__ import annotations

import numpy as np

from .atmosphere import density
from .model import force_model

_H_THRUST_N, _H_ANGLE_RAD = 0.5, 1e-5


def pseudo_control_effectiveness(x12, u_actual, vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(nu (5), B (5 x 15)) at state x12 (12) and actual actuators u (15); see module doc."""
    fm = force_model(vehicle)
    x = [float(v) for v in x12]
    u = [float(v) for v in u_actual]
    ub, vb, wb, p, q, r = x[6:12]
    rho = density(-x[2])
    tilt = (u[8], u[9])
    st = fm.stations

    def station(i, thrust=None, d=None, de=None):
        return fm.station(i, ub, vb, wb, p, q, r, rho, u[i] if thrust is None else thrust,
                          tilt[st[i][4]] if d is None else d, u[10 + st[i][5]] if de is None else de)

    base = [station(i) for i in range(8)]
    af = fm.airframe(ub, vb, wb, p, q, r, rho, u[14])
    nu = np.array([af[0], af[2], af[3], af[4], af[5]]) + np.sum(base, axis=0)
    B = np.zeros((5, 15))
    for i in range(8):
        B[:, i] = (np.array(station(i, thrust=u[i] + _H_THRUST_N)) - base[i]) / _H_THRUST_N
    for w in range(2):
        members = [i for i in range(8) if st[i][4] == w]
        d = tilt[w] + _H_ANGLE_RAD
        B[:, 8 + w] = sum(np.array(station(i, d=d)) - base[i] for i in members) / _H_ANGLE_RAD
    for k in range(4):
        members = [i for i in range(8) if st[i][5] == k]
        de = u[10 + k] + _H_ANGLE_RAD
        B[:, 10 + k] = sum(np.array(station(i, de=de)) - base[i] for i in members) / _H_ANGLE_RAD
    af2 = fm.airframe(ub, vb, wb, p, q, r, rho, u[14] + _H_ANGLE_RAD)
    B[:, 14] = (np.array([af2[0], af2[2], af2[3], af2[4], af2[5]])
                - np.array([af[0], af[2], af[3], af[4], af[5]])) / _H_ANGLE_RAD
    return nu, B
