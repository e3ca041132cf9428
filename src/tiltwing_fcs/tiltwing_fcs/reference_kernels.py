"""Compiled (numba) step of the limited second-order reference models of reference_model.py.

One step of LimitedSecondOrder (eq:pt2_filter with value, rate and acceleration bounds, the hedge
and the braking rate towards the value bounds; reference_model's module docstring) for every
channel, on the state and parameters held as arrays. Per step and channel these are some forty
scalar operations, which the interpreter spends most of its time dispatching.

All in one file for numba's cache (cache=True, __pycache__ next to this file). NUMBA_DISABLE_JIT=1
runs it as plain Python; ``pt2_step.py_func`` is the interpreted reference the tests compare against.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True)

# rows of the parameter array: value, rate and acceleration bounds, then the rate gain
# k_rate = omega_0 / (2 zeta) and the acceleration gain k_acc = 2 zeta omega_0
LO, HI, RATE_LO, RATE_HI, ACC_LO, ACC_HI, K_RATE, K_ACC = range(8)


@_jit
def pt2_step(x, par, inp, dt, out):
    """Advance every channel i by dt (s) in place and write its outputs at the current step.

    x (2, n): sigma, sigma_dot (updated); par (8, n): rows LO..K_ACC; inp (4, n): sigma_d,
    sigma_dot_d, hedge (on sigma_ddot), hedge_rate (on sigma_dot); out (3, n): sigma, the
    reported sigma_dot (hedged, bounded) and sigma_ddot of the current step."""
    sqrt = math.sqrt
    for i in range(x.shape[1]):
        s, sd = x[0, i], x[1, i]
        sdi, sddi, hi_, hri = inp[0, i], inp[1, i], inp[2, i], inp[3, i]
        lo, hi, r_lo, r_hi = par[LO, i], par[HI, i], par[RATE_LO, i], par[RATE_HI, i]
        a_lo, a_hi, kr, ka = par[ACC_LO, i], par[ACC_HI, i], par[K_RATE, i], par[K_ACC, i]
        # clip(x, a, b) written as two comparisons
        v = lo if sdi < lo else sdi
        e = (hi if v > hi else v) - s
        v = kr * e + sddi
        v = r_lo if v < r_lo else v
        rate_c = r_hi if v > r_hi else v
        v = ka * (rate_c - sd)
        v = a_lo if v < a_lo else v
        acc = (a_hi if v > a_hi else v) - hi_
        # exact rate limit on sigma_dot after the step, hedge included, tightened near the value
        # bounds to the braking rate b(d) = min(k d, sqrt(a d)) (k d for d <= 0): no overshoot
        s_pred = s + sd * dt
        d = hi - s_pred
        up = kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d))
        up = r_lo if up < r_lo else (r_hi if up > r_hi else up)
        d = s_pred - lo
        dn = -(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d)))
        dn = r_hi if dn > r_hi else (r_lo if dn < r_lo else dn)
        v = (dn - sd) / dt
        acc = v if acc < v else acc
        v = (up - sd) / dt
        acc = v if acc > v else acc
        sd_next = sd + acc * dt
        # the hedged rate obeys the same bounds (the reference never outruns tab:Vars)
        d = hi - s
        up = kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d))
        up = r_lo if up < r_lo else (r_hi if up > r_hi else up)
        d = s - lo
        dn = -(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d)))
        dn = r_hi if dn > r_hi else (r_lo if dn < r_lo else dn)
        v = sd - hri
        v = dn if v < dn else v
        out[0, i] = s
        out[1, i] = up if v > up else v
        out[2, i] = acc
        v = 0.5 * (sd + sd_next) - hri
        v = dn if v < dn else v
        x[0, i] = s + (up if v > up else v) * dt
        x[1, i] = sd_next


def warm_up() -> None:
    """Compile (first run: a few s) or load from the cache the kernel, with the argument types
    LimitedSecondOrder passes (C-ordered float64 arrays, float dt)."""
    n = 3
    par = np.ones((8, n))
    par[LO], par[RATE_LO], par[ACC_LO] = -1.0, -1.0, -1.0
    pt2_step(np.zeros((2, n)), par, np.zeros((4, n)), 0.01, np.zeros((3, n)))
