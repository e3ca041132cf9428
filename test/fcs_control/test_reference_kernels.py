"""The compiled reference-model step (reference_kernels.pt2_step) against the per-channel float
loop it replaced in LimitedSecondOrder (written out below as _reference_step) and against its own
interpreted form (pt2_step.py_func), over random states, demands, hedges and bounds that put
channels on their value, rate and acceleration limits.
Tolerance 1e-12 relative plus 1e-12 absolute: the same IEEE operations in the same order (numba
without fastmath reorders none), so any larger difference is a change of the law."""

from __future__ import annotations

import math

import numpy as np

from tiltwing_fcs.reference_kernels import ACC_HI, ACC_LO, HI, K_ACC, K_RATE, LO, RATE_HI, RATE_LO, pt2_step

TOL = dict(rtol=1e-12, atol=1e-12)


def _reference_step(x, par, inp, dt):
    """The former LimitedSecondOrder.step_lists loop on lists of floats: (outputs (3, n), new state)."""
    sqrt = math.sqrt
    s_out, sd_out, acc_out, s_new, sd_new = [], [], [], [], []
    for i in range(x.shape[1]):
        s, sd = x[0, i], x[1, i]
        sdi, sddi, hi_, hri = inp[:, i]
        lo, hi, r_lo, r_hi, a_lo, a_hi, kr, ka = par[:, i]
        e = min(max(sdi, lo), hi) - s
        rate_c = min(max(kr * e + sddi, r_lo), r_hi)
        acc = min(max(ka * (rate_c - sd), a_lo), a_hi) - hi_
        s_pred = s + sd * dt
        d = hi - s_pred
        up = min(max(kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d)), r_lo), r_hi)
        d = s_pred - lo
        dn = max(min(-(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d))), r_hi), r_lo)
        acc = min(max(acc, (dn - sd) / dt), (up - sd) / dt)
        sd_next = sd + acc * dt
        d = hi - s
        up = min(max(kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d)), r_lo), r_hi)
        d = s - lo
        dn = max(min(-(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d))), r_hi), r_lo)
        sd_out.append(min(max(sd - hri, dn), up))
        s_new.append(s + min(max(0.5 * (sd + sd_next) - hri, dn), up) * dt)
        s_out.append(s)
        acc_out.append(acc)
        sd_new.append(sd_next)
    return np.array([s_out, sd_out, acc_out]), np.array([s_new, sd_new])


def _params(rng, n):
    par = np.empty((8, n))
    par[LO], par[HI] = -rng.uniform(0.5, 5.0, n), rng.uniform(0.5, 60.0, n)
    par[RATE_LO], par[RATE_HI] = -rng.uniform(0.1, 5.0, n), rng.uniform(0.1, 5.0, n)
    par[ACC_LO], par[ACC_HI] = -rng.uniform(0.1, 5.0, n), rng.uniform(0.1, 5.0, n)
    omega, zeta = rng.uniform(0.5, 3.0, n), rng.uniform(0.5, 1.2, n)
    par[K_RATE], par[K_ACC] = omega / (2.0 * zeta), 2.0 * zeta * omega
    return par


def test_compiled_step_matches_interpreted_step():
    rng = np.random.default_rng(5)
    for _ in range(20):
        n = 3
        par = _params(rng, n)
        x_c = np.vstack((rng.uniform(par[LO], par[HI]), rng.uniform(par[RATE_LO], par[RATE_HI])))
        x_p = x_c.copy()
        for _ in range(300):
            inp = np.vstack(
                (
                    rng.uniform(par[LO] - 2.0, par[HI] + 2.0),  # demands beyond the value bounds too
                    rng.normal(0.0, 2.0, n),
                    rng.normal(0.0, 0.5, n),
                    rng.normal(0.0, 0.5, n),
                )
            )
            out_c, out_p = np.zeros((3, n)), np.zeros((3, n))
            out_r, x_r = _reference_step(x_c, par, inp, 0.01)
            pt2_step(x_c, par, inp, 0.01, out_c)
            getattr(pt2_step, "py_func", pt2_step)(x_p, par, inp, 0.01, out_p)  # NUMBA_DISABLE_JIT: no py_func
            np.testing.assert_allclose(out_c, out_r, **TOL)
            np.testing.assert_allclose(x_c, x_r, **TOL)
            np.testing.assert_allclose(out_p, out_r, **TOL)
            np.testing.assert_allclose(x_p, x_r, **TOL)
