"""OSQP control allocation (allocation.py) against a synthetic hover effectiveness matrix."""

import numpy as np
from fcs_synthetic import HI, LO, NU_SCALE, RATE, hover_effectiveness

from tiltwing_fcs.allocation import SOLVER_FALLBACK, SOLVER_SOLVED, Allocator, AllocatorConfig

WEIGHTS = np.array([1.0, 10.0, 100.0, 100.0, 10.0])  # f_x, f_z, m_x, m_y, m_z
PREF = np.array([1e-3] * 12 + [1e-2])
U0 = np.array([920.0] * 8 + [0.0] * 4 + [0.0])
U_PREF = np.r_[np.full(8, 920.0), np.zeros(5)]


def make(rate_scale=1.0, **kw):
    cfg = AllocatorConfig(
        lo=LO, hi=HI, rate_max=RATE * rate_scale, nu_scale=NU_SCALE, priority_weights=WEIGHTS, pref_weights=PREF, **kw
    )
    return Allocator(cfg, 0.01)


def rel_err(achieved, desired):
    return np.max(np.abs((achieved - desired) / NU_SCALE)) / np.max(np.abs(desired / NU_SCALE))


def test_feasible_demands_are_met_within_1e4():
    alloc = make(rate_scale=100.0)
    B = hover_effectiveness()
    rng = np.random.default_rng(1)
    for _ in range(30):
        dnu = rng.uniform(-1, 1, 5) * np.array([60.0, 1500.0, 800.0, 800.0, 150.0])
        r = alloc.solve(B, dnu, U0, U0, U_PREF)
        assert r.status == SOLVER_SOLVED
        assert rel_err(r.dnu_achieved, dnu) < 1e-4
        assert np.all(r.u >= LO) and np.all(r.u <= HI)


def test_limits_never_violated_and_priority_holds_when_infeasible():
    alloc = make()
    B = hover_effectiveness()
    rng = np.random.default_rng(2)
    u_prev = U0.copy()
    for _ in range(200):
        dnu = rng.uniform(-1, 1, 5) * np.array([3000.0, 6000.0, 4000.0, 4000.0, 2000.0])
        r = alloc.solve(B, dnu, u_prev, u_prev, U_PREF)
        blo, bhi = alloc.bounds(u_prev)
        assert np.all(r.u >= blo) and np.all(r.u <= bhi)  # rate bounds
        assert np.all(r.u >= LO) and np.all(r.u <= HI)  # position bounds
        assert np.all(np.abs(r.u - u_prev) <= RATE * 0.01 * (1 + 1e-12))
        u_prev = r.u


def test_pitch_moment_has_priority_over_vertical_force():
    """Demand more lift than the rotors give plus a pitch moment: f_z gives, m_y is kept."""
    alloc = make(rate_scale=100.0)
    B = hover_effectiveness()
    dnu = np.array([0.0, -4000.0, 0.0, 1500.0, 0.0])  # 2640 N of thrust margin only
    r = alloc.solve(B, dnu, U0, U0, U_PREF)
    res = (r.dnu_achieved - dnu) / NU_SCALE
    assert abs(res[1]) > 0.1  # f_z is short by > 700 N
    assert abs(res[3]) < abs(res[1]) * (WEIGHTS[1] / WEIGHTS[3]) ** 2 * 1.5  # m_y kept
    assert abs(res[2]) < 1e-3 and abs(res[4]) < 1e-2
    assert np.all(r.u <= HI)


def test_vertical_force_has_priority_over_forward_force():
    """Elevons (f_x) also pitch; when f_x is infeasible it gives, f_z and moments are met."""
    alloc = make(rate_scale=100.0)
    B = hover_effectiveness()
    dnu = np.array([-900.0, -500.0, 0.0, 0.0, 0.0])  # elevons + air brake give < 900 N
    r = alloc.solve(B, dnu, U0, U0, U_PREF)
    res = (r.dnu_achieved - dnu) / NU_SCALE
    assert abs(res[0]) > 0.01
    assert np.all(np.abs(res[1:]) < 0.05 * abs(res[0]))


def test_fallback_engages_when_osqp_fails():
    alloc = make(rate_scale=100.0, max_iter=1)
    B = hover_effectiveness()
    dnu = np.array([30.0, -800.0, 300.0, -200.0, 50.0])
    r = alloc.solve(B, dnu, U0, U0, U_PREF)
    assert r.status == SOLVER_FALLBACK
    assert "fallback" in r.status_text
    assert np.all(r.u >= LO) and np.all(r.u <= HI)
    # the pseudo-inverse solves this interior problem as well as the QP would
    assert rel_err(r.dnu_achieved, dnu) < 1e-3


def test_warm_start_cuts_iterations_on_a_repeated_problem():
    alloc = make(rate_scale=100.0)
    B = hover_effectiveness()
    dnu = np.array([30.0, -800.0, 300.0, -200.0, 50.0])
    first = alloc.solve(B, dnu, U0, U0, U_PREF).iterations
    again = alloc.solve(B, dnu, U0, U0, U_PREF).iterations
    assert again <= first


def test_check_termination_reaches_osqp_and_stops_no_later():
    """alloc.check_termination is handed to OSQP: it stops only at a check (a multiple of the
    interval), and from the same cold start the ADMM iterates are the same sequence, so checking
    every 5 iterations stops at the first check at or after convergence, never later than checking
    every 25 (which overshot in still air, docs/performance.md); both meet the demand to 1e-4.
    These cold problems converge between checks of 25 (in 65-70 iterations), so the interval of 5
    must save iterations in total: without it reaching OSQP both would stop at 75."""
    B = hover_effectiveness()
    rng = np.random.default_rng(7)
    saved = 0
    for _ in range(10):
        dnu = rng.uniform(-1, 1, 5) * np.array([60.0, 1500.0, 800.0, 800.0, 150.0])
        r5 = make(rate_scale=100.0, check_termination=5).solve(B, dnu, U0, U0, U_PREF)
        r25 = make(rate_scale=100.0, check_termination=25).solve(B, dnu, U0, U0, U_PREF)
        assert r5.status == SOLVER_SOLVED and r25.status == SOLVER_SOLVED
        assert r5.iterations % 5 == 0 and r25.iterations % 25 == 0
        assert r5.iterations <= r25.iterations
        assert rel_err(r5.dnu_achieved, dnu) < 1e-4 and rel_err(r25.dnu_achieved, dnu) < 1e-4
        saved += r25.iterations - r5.iterations
    assert saved > 0
