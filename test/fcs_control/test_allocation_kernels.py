"""The compiled QP data preparation and read-out (tiltwing_fcs.allocation_kernels) against the
allocation's formulas written out with numpy (allocation.py module docstring)."""

from __future__ import annotations

import numpy as np
import pytest

from tiltwing_fcs.allocation import N_NU, Allocator, AllocatorConfig
from tiltwing_fcs.allocation_kernels import finish, prepare


@pytest.fixture(scope="module")
def alloc():
    n = 13
    lo = np.r_[np.zeros(8), np.full(4, -0.5), 0.0]
    hi = np.r_[np.full(8, 1250.0), np.full(4, 0.5), 1.2]
    rate = np.r_[np.full(8, 5000.0), np.full(4, 3.0), 1.0]
    return Allocator(
        AllocatorConfig(
            lo=lo,
            hi=hi,
            rate_max=rate,
            nu_scale=np.array([7355.0, 7355.0, 4000, 4000, 4000]),
            priority_weights=np.array([1.0, 10, 100, 100, 10]),
            pref_weights=np.full(n, 1e-3),
        ),
        0.01,
    )


def _case(rng, alloc):
    n = alloc.n
    B = rng.normal(scale=[[300.0]] * N_NU, size=(N_NU, n))
    u_lin = alloc.lo + rng.uniform(size=n) * alloc.range
    u_prev = np.clip(u_lin + rng.normal(scale=0.02, size=n) * alloc.range, alloc.lo, alloc.hi)
    u_pref = alloc.lo + rng.uniform(size=n) * alloc.range
    dnu = rng.normal(scale=2000.0, size=N_NU)
    return B, dnu, u_lin, u_prev, u_pref


def test_prepare_writes_m_c_q_and_the_rate_limited_box(alloc):
    rng = np.random.default_rng(4)
    for _ in range(50):
        B, dnu, u_lin, u_prev, u_pref = _case(rng, alloc)
        a = alloc
        prepare(
            B,
            dnu,
            u_lin,
            u_prev,
            u_pref,
            a.lo,
            a.hi,
            a._inv_range,
            a.rate_step,
            a.nu_scale,
            a._m_scale_t,
            a._neg_wp2,
            a._a_mt,
            a._l,
            a._u,
            a._q,
            a._blo,
            a._bhi,
        )
        M = B * a.range[None, :] / a.nu_scale[:, None]
        c = (dnu - B @ (a.lo - u_lin)) / a.nu_scale
        blo = np.maximum(a.lo, u_prev - a.rate_step)
        bhi = np.minimum(a.hi, u_prev + a.rate_step)
        np.testing.assert_allclose(a._a_mt.T, M, rtol=1e-14)
        np.testing.assert_allclose(a._l[:N_NU], c, rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(a._u[:N_NU], a._l[:N_NU])  # equality rows
        np.testing.assert_allclose(a._q[: a.n], -a.wp2 * (u_pref - a.lo) / a.range, rtol=1e-12, atol=1e-15)
        assert np.all(a._q[a.n :] == 0.0)
        np.testing.assert_allclose(a._l[N_NU:], (blo - a.lo) / a.range, atol=1e-15)
        np.testing.assert_allclose(a._u[N_NU:], (bhi - a.lo) / a.range, atol=1e-15)
        assert np.all(a._l[N_NU:] >= 0.0) and np.all(a._u[N_NU:] <= 1.0 + 1e-15)


def test_finish_clips_to_the_box_and_reports_the_achieved_change(alloc):
    rng = np.random.default_rng(5)
    a = alloc
    for _ in range(50):
        B, dnu, u_lin, u_prev, _ = _case(rng, a)
        blo = np.maximum(a.lo, u_prev - a.rate_step)
        bhi = np.minimum(a.hi, u_prev + a.rate_step)
        s = rng.uniform(-0.2, 1.2, size=a.n)  # partly outside the box
        u, dnu_ach, at_pos, at_rate, r_norm = finish(
            s, a.range, a.lo, blo, bhi, B, u_lin, dnu, a.w_nu, a._lo_tol, a._hi_tol, a._tol
        )
        u_ref = np.clip(a.lo + a.range * s, blo, bhi)
        np.testing.assert_allclose(u, u_ref, rtol=1e-15, atol=1e-12)
        np.testing.assert_allclose(dnu_ach, B @ (u_ref - u_lin), rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(r_norm, np.linalg.norm(a.w_nu * (B @ (u_ref - u_lin) - dnu)), rtol=1e-10)
        np.testing.assert_array_equal(at_pos, (u_ref <= a.lo + a._tol) | (u_ref >= a.hi - a._tol))
        at_box = (u_ref <= blo + a._tol) | (u_ref >= bhi - a._tol)
        np.testing.assert_array_equal(at_rate, at_box & ~at_pos)
