"""Compiled (numba) data preparation and read-out of the allocation QP of allocation.py.

Per step the allocation writes the QP data OSQP holds (the M block of A, c in l/u, q, the box in
l/u) from B, dnu and the actuator state, and after the solve turns the scaled solution back into
actuator commands with their achieved pseudo-controls, residual and limit flags. On 13 variables
and 5 rows those are some 30 small numpy calls; here they are two compiled loops.
The algebra is the one of allocation.py's module docstring, term by term:

    M  = B diag(range) / nu_scale          (written transposed into the CSC data of A)
    c  = (dnu - B (lo - u_lin)) / nu_scale  (rows of the equality M s - r = c)
    q  = -W_p^2 s_pref,   s_pref = (u_pref - lo) / range
    box: max(lo, u_prev - rate dt) .. min(hi, u_prev + rate dt), scaled to [0, 1]

All in one file for numba's cache (cache=True, __pycache__ next to this file). NUMBA_DISABLE_JIT=1
runs them as plain Python; ``prepare.py_func`` / ``finish.py_func`` are the interpreted reference
the tests compare against.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True)


@_jit
def prepare(
    B,
    dnu,
    u_lin,
    u_prev,
    u_pref,
    lo,
    hi,
    inv_range,
    rate_step,
    nu_scale,
    m_scale_t,
    neg_wp2,
    a_mt,
    l_,
    u_,
    q_,
    blo,
    bhi,
):
    """Write the step's QP data in place: a_mt (n x 5 view of A's data) = M^T, l_/u_ rows 0..4 = c,
    rows 5.. = scaled box, q_[:n] = -W_p^2 s_pref (q_[n:], the residual part, stays 0); blo/bhi = the box in physical units."""
    n, m = lo.shape[0], dnu.shape[0]
    for j in range(n):
        for i in range(m):
            a_mt[j, i] = B[i, j] * m_scale_t[j, i]
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += B[i, j] * (lo[j] - u_lin[j])
        c = (dnu[i] - acc) / nu_scale[i]
        l_[i] = c
        u_[i] = c
    for j in range(n):
        q_[j] = neg_wp2[j] * ((u_pref[j] - lo[j]) * inv_range[j])
        b_lo = max(lo[j], u_prev[j] - rate_step[j])
        b_hi = min(hi[j], u_prev[j] + rate_step[j])
        blo[j] = min(b_lo, b_hi)
        bhi[j] = max(b_lo, b_hi)
        l_[m + j] = (blo[j] - lo[j]) * inv_range[j]
        u_[m + j] = (bhi[j] - lo[j]) * inv_range[j]


@_jit
def finish(s, rng, lo, blo, bhi, B, u_lin, dnu, w_nu, lo_tol, hi_tol, tol):
    """(u, dnu_achieved, at_position_limit, at_rate_limit, residual_norm) of the scaled solution s:
    u = lo + range s clipped to the box, dnu_achieved = B (u - u_lin), residual
    || w_nu (dnu_achieved - dnu) ||, flags within tol of a position / of a rate bound."""
    n, m = lo.shape[0], dnu.shape[0]
    u = np.empty(n)
    at_pos = np.empty(n, dtype=np.bool_)
    at_rate = np.empty(n, dtype=np.bool_)
    for j in range(n):
        v = min(max(rng[j] * s[j] + lo[j], blo[j]), bhi[j])
        u[j] = v
        at_pos[j] = v <= lo_tol[j] or v >= hi_tol[j]
        at_rate[j] = (v <= blo[j] + tol[j] or v >= bhi[j] - tol[j]) and not at_pos[j]
    dnu_ach = np.empty(m)
    rr = 0.0
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += B[i, j] * (u[j] - u_lin[j])
        dnu_ach[i] = acc
        r = (acc - dnu[i]) * w_nu[i]
        rr += r * r
    return u, dnu_ach, at_pos, at_rate, math.sqrt(rr)


def warm_up() -> None:
    """Compile (first run: a few s) or load from the cache both kernels, with the argument types
    allocation.Allocator passes (float64 arrays; a_mt a strided view; B C- or Fortran-ordered)."""
    n, m = 13, 5
    B, v5, vn = np.ones((m, n)), np.ones(m), np.ones(n)
    data = np.zeros(n * (m + 1) + m)
    a_mt = data[: n * (m + 1)].reshape(n, m + 1)[:, :m]
    l_, u_, q_ = np.zeros(m + n), np.zeros(m + n), np.zeros(n + m)
    blo, bhi = np.zeros(n), np.zeros(n)
    for b in (B, np.asfortranarray(B)):  # the controller's B[:, ALLOC_IDX] is Fortran-ordered
        prepare(b, v5, vn, vn, vn, vn * 0.0, vn, vn, vn, v5, np.ones((n, m)), -vn, a_mt, l_, u_, q_, blo, bhi)
        finish(vn * 0.5, vn, vn * 0.0, blo, bhi, b, vn, v5, v5, vn * 1e-6, vn, vn * 1e-6)
