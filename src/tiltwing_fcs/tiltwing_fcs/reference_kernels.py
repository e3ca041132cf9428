"""Compiled (numba) step of the limited second-order reference models of reference_model.py.

One step of LimitedSecondOrder (eq:pt2_filter with value, rate and acceleration bounds, the hedge
and the braking rate towards the value bounds; reference_model's module docstring) for every
channel, on the state and parameters held as arrays. Per step and channel these are some forty
scalar operations, which the interpreter spends most of its time dispatching.

inner_step is one step of reference_model.InnerReference (both models, the heading unwrapped onto
the running reference, the coordinated roll bound and the turn coordination), on the same arrays.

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


# entries of InnerReference's constant array: turn-coordination fade speeds, configured roll bounds, g
C_VMIN, C_VFULL, C_PHI_LO, C_PHI_HI, C_G = range(5)


@_jit
def inner_step(vx, vpar, vin, vout, ax, apar, ain, aout, cst, psi, dt, v_d, v_dot_d, e_d, e_dot_d, hedge6):
    """One step of InnerReference (reference_model.InnerReference.step_lists, module docstring
    there): velocity model vx/vpar with the hedge on its rate, Euler model ax/apar with the hedge on
    its acceleration; psi_d unwrapped onto the running heading reference, the roll value bound set
    to the coordinated roll bound, the coordination rate (bounded by the psi rate bound) added to
    the heading output and integrated in psi[0]. vin/ain (4, 3) are work arrays; the outputs are
    vout/aout (3, 3): sigma, sigma_dot, sigma_ddot per channel."""
    for i in range(3):
        vin[0, i] = v_d[i]
        vin[1, i] = v_dot_d[i]
        vin[2, i] = 0.0
        vin[3, i] = hedge6[i]
    pt2_step(vx, vpar, vin, dt, vout)
    psi_model = ax[0, 2]
    a = e_d[2] - psi_model
    e2 = psi_model + ((a + math.pi) % (2.0 * math.pi) - math.pi)  # frames.wrap_pi
    v_min, v_full, g = cst[C_VMIN], cst[C_VFULL], cst[C_G]
    span = v_full - v_min
    span = 1e-9 if 1e-9 > span else span
    v0 = vout[0, 0]
    v_eff = v_min if v_min > v0 else v0  # max(v, v_min)
    # coordinated roll bound (InnerReference.coordinated_roll_bound)
    w = (v0 - v_min) / span
    w = 0.0 if 0.0 > w else w
    w = 1.0 if 1.0 < w else w
    phi_lo, phi_hi = cst[C_PHI_LO], cst[C_PHI_HI]
    full = -phi_lo
    full = phi_hi if phi_hi > full else full
    if w == 0.0:
        b = full
    else:
        b = math.atan(apar[RATE_HI, 2] * v_eff / (g * w))
        b = b if b < full else full
    apar[LO, 0] = -b if -b > phi_lo else phi_lo
    apar[HI, 0] = b if b < phi_hi else phi_hi
    for i in range(3):
        ain[0, i] = e_d[i]
        ain[1, i] = e_dot_d[i]
        ain[2, i] = hedge6[3 + i]
        ain[3, i] = 0.0
    ain[0, 2] = e2
    pt2_step(ax, apar, ain, dt, aout)
    # turn coordination (reference_model.coordination_rate), within the psi rate bound
    rate = 0.0 if w == 0.0 else w * g * math.tan(aout[0, 0]) / v_eff
    lo = apar[RATE_LO, 2] - aout[1, 2]
    rate = lo if lo > rate else rate
    hi = apar[RATE_HI, 2] - aout[1, 2]
    rate = hi if hi < rate else rate
    aout[0, 2] += psi[0]
    aout[1, 2] += rate
    psi[0] += rate * dt


def warm_up() -> None:
    """Compile (first run: a few s) or load from the cache the kernel, with the argument types
    LimitedSecondOrder passes (C-ordered float64 arrays, float dt)."""
    n = 3
    par = np.ones((8, n))
    par[LO], par[RATE_LO], par[ACC_LO] = -1.0, -1.0, -1.0
    pt2_step(np.zeros((2, n)), par, np.zeros((4, n)), 0.01, np.zeros((3, n)))
    cst = np.array([10.0, 20.0, -0.5, 0.5, 9.81])
    v3 = np.zeros(3)
    for _ in range(2):  # first with fresh arrays, then with views (the controller's buffer slices)
        inner_step(
            np.zeros((2, n)), par.copy(), np.zeros((4, n)), np.zeros((3, n)),
            np.zeros((2, n)), par.copy(), np.zeros((4, n)), np.zeros((3, n)),
            cst, np.zeros(1), 0.01, v3, v3, v3, v3, np.zeros(6),
        )  # fmt: skip
        v3 = np.zeros(12)[3:6]
