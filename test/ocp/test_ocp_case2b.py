"""Case 2b (command filter, inceptor inputs, J = t_f + the integral of the squared inceptors,
sec:res:ocp) on a coarse grid from the trim guess, as the warm start of ``tiltwing ocp
--coarse-start 8`` solves it: without the hover-damping crossing constraint, which a grid of
8-10 s intervals cannot honour (Piloted.coarse).

The point must be one IPOPT accepts (Solve_Succeeded, or its acceptable level with the
constraints met, tiltwing_ocp.piloted.Piloted.ipopt_options), meet x_0..x_3, keep the inceptors
within tab:Vars' +-1, carry the cost it was solved for, and be no quicker in the transitions
than the altitude filter lets it be: its commanded height h_com climbs at most at hdot_max and
sinks at most at |hdot_min| at every node, and the aircraft stays within h_err_max of it, so
the climb of 170 m takes at least (170 - 10) / 3 s and the descent at least (170 - 2 x 10) / 4 s
on any grid (params/command_filter.yaml).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from tiltwing_ocp.collocation import Transcription
from tiltwing_ocp.dynamics import SymbolicModel
from tiltwing_ocp.piloted import INCEPTORS, Piloted
from tiltwing_ocp.report import v_control_frame_np

N = 8


@pytest.fixture(scope="module")
def solved():
    model, ext = SymbolicModel(), Piloted("2b").coarse()
    tr = Transcription(model, ext.spec(model.vehicle), N, case="2b", ext=ext)
    return tr, tr.solve(verbose=False, max_iter=1500)


def test_case2b_coarse_grid_is_accepted_and_meets_the_boundary_conditions(solved):
    tr, sol = solved
    assert sol.success, (sol.status, sol.worst)
    assert sol.status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    x = sol.x
    vc = v_control_frame_np(x)
    # r_z, phi, psi at x_0..x_3 are fixed variable bounds (IPOPT keeps bounds to 1e-8 relative);
    # v^C is a constraint scaled by 50 m/s, accepted at 1e-3 scaled: 0.05 m/s, twice that here
    tol_bound, tol_v = 1e-3, 0.1
    assert abs(x[0, 2] + 30.0) < tol_bound and np.all(np.abs(vc[0]) < tol_v)
    for k, (z, v, psi) in {
        1: (-200.0, 50.0, 0.0),
        2: (-200.0, 50.0, math.pi / 2),
        3: (-30.0, 0.0, math.pi / 2),
    }.items():
        i = k * N - 1
        assert abs(x[i, 2] - z) < tol_bound, (k, x[i, 2])
        assert np.allclose(vc[i], [v, 0.0, 0.0], atol=tol_v), (k, vc[i])
        assert abs(x[i, 3]) < tol_bound and abs(x[i, 5] - psi) < tol_bound, (k, x[i, 3], x[i, 5])


def test_case2b_coarse_grid_keeps_the_inceptor_bounds_and_its_cost(solved):
    tr, sol = solved
    d = sol.u[:, [sol.control_names.index(f"delta_{i}") for i in INCEPTORS]]
    assert np.all(np.abs(d) <= 1.0 + 1e-6)  # tab:Vars' +-1, a variable bound
    # J = t_f + integral sum_i delta_i^2, trapezoidal per phase on the same nodes (rounding only)
    q = np.sum(d * d, axis=1)
    integral = 0.0
    for p, T in enumerate(sol.phase_s):
        seg = q[p * N : (p + 1) * N]
        integral += T / (N - 1) * (seg.sum() - 0.5 * (seg[0] + seg[-1]))
    assert sol.J == pytest.approx(sol.t_f + integral, rel=1e-9)
    assert integral > 0.0  # the climb and the turn need a stick off centre


def test_case2b_coarse_grid_is_no_quicker_than_the_altitude_filter_allows(solved):
    tr, sol = solved
    fp = tr.ext.fp
    climb = 170.0  # x_0 at 30 m, x_1 at 200 m
    # 1.01: the smooth |delta_h| (EPS_ABS = 0.02) times the gains' half difference (0.5 m/s) lets the
    # climb-rate stand-in exceed its limit by 0.01 m/s, 0.3 % of 3 m/s; 0.1 s: the h_com band is a
    # path constraint accepted at 1e-3 scaled (0.01 m of 10 m)
    assert sol.phase_s[0] >= (climb - fp.h_err) / (1.01 * fp.hdot_max) - 0.1, sol.phase_s
    assert sol.phase_s[2] >= (climb - 2.0 * fp.h_err) / (1.01 * abs(fp.hdot_min)) - 0.1, sol.phase_s
