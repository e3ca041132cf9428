"""Pseudo-control effectiveness for the control allocation (sec:fdm, fig:cascade).

nu = [f_x, f_z, m_x, m_y, m_z]: body-axis force (N) and moment about the CG (N m) of the
aero-propulsive model (stations, fuselage, fins, air brake; no gravity, no gear) at state x and
actual actuators u, and B = d nu / d u (5 x 15, layout of tiltwing_fdm.layout).

The model's structure keeps this cheap: thrust T_i acts only through station i (its thrust line,
reaction torque and the slipstream over its own strip), a tilt only through the 4 stations of its
wing, an elevon only through the 2 stations of its half wing, the air brake only through the
airframe term. Thrust-line loads are linear in T (exact column); the rest of each column is a
one-sided difference of just the affected strips (24 strip evaluations in all, instead of 15
evaluations of the whole model).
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
    st = fm.stations
    strip = fm.strip_loads
    sub = lambda a, b: [ai - bi for ai, bi in zip(a, b)]  # noqa: E731

    setups, thrust_loads, strips = [], [], []
    for i, s in enumerate(st):
        sp, tl = fm.station_setup(i, u[i], u[8 + s[4]], u[10 + s[5]])
        setups.append(sp)
        thrust_loads.append(tl)
        strips.append(strip(sp, ub, vb, wb, p, q, r, rho))
    af = fm.airframe(ub, vb, wb, p, q, r, rho, u[14])
    nu = np.array([af[0], af[2], af[3], af[4], af[5]]) + np.sum(thrust_loads, axis=0) + np.sum(strips, axis=0)

    cols = []
    two_a = 2.0 * fm.disc
    for i, s in enumerate(st):
        # thrust line and reaction torque are linear in T; the slipstream over strip i is not
        unit = fm.station_setup(i, 1.0, u[8 + s[4]], u[10 + s[5]])[1]
        sp = setups[i][:7] + ((u[i] + _H_THRUST_N) / two_a, setups[i][8])
        d = sub(strip(sp, ub, vb, wb, p, q, r, rho), strips[i])
        cols.append([a + b / _H_THRUST_N for a, b in zip(unit, d)])
    for w in range(2):
        tot = [0.0] * 5
        for i, s in enumerate(st):
            if s[4] == w:
                sp, tl = fm.station_setup(i, u[i], u[8 + w] + _H_ANGLE_RAD, u[10 + s[5]])
                sl = strip(sp, ub, vb, wb, p, q, r, rho)
                tot = [t + (a + b - c - e) for t, a, b, c, e in zip(tot, tl, sl, thrust_loads[i], strips[i])]
        cols.append([t / _H_ANGLE_RAD for t in tot])
    for k in range(4):
        tot = [0.0] * 5
        for i, s in enumerate(st):
            if s[5] == k:
                sp = setups[i][:8] + (u[10 + k] + _H_ANGLE_RAD,)
                tot = [t + d for t, d in zip(tot, sub(strip(sp, ub, vb, wb, p, q, r, rho), strips[i]))]
        cols.append([t / _H_ANGLE_RAD for t in tot])
    af2 = fm.airframe(ub, vb, wb, p, q, r, rho, u[14] + _H_ANGLE_RAD)
    cols.append([(af2[j] - af[j]) / _H_ANGLE_RAD for j in (0, 2, 3, 4, 5)])
    return nu, np.array(cols).T
