"""Case 1 (closed loop, input straight into the reference model, sec:res:ocp) on a coarse grid.

The optimum must meet x_0..x_3, its aircraft must fly its reference (the exact-tracking stand-in
of the NDI, tiltwing_ocp.closed_loop), the reference must keep the reference model's limits and
start at rest, and the closed loop may not be faster than the open-loop aircraft (case 0 solves
a relaxation of case 1: every case-1 trajectory is a case-0 trajectory).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from tiltwing_ocp.bounds import case0_spec
from tiltwing_ocp.closed_loop import CHANNELS, ClosedLoop
from tiltwing_ocp.collocation import Transcription
from tiltwing_ocp.dynamics import SymbolicModel
from tiltwing_ocp.report import v_control_frame_np

N = 8


@pytest.fixture(scope="module")
def model():
    return SymbolicModel()


@pytest.fixture(scope="module")
def solved(model):
    cl = ClosedLoop()
    tr = Transcription(model, cl.spec(model.vehicle), N, case="1", ext=cl)
    return tr, tr.solve(verbose=False)


def test_case1_coarse_grid_meets_the_boundary_conditions_and_tracks(solved):
    tr, sol = solved
    assert sol.success, (sol.status, sol.worst)
    x, xe = sol.x, sol.x_ext
    vc = v_control_frame_np(x)
    tol = 1e-3  # IPOPT's 1e-6 on constraints scaled by 50-300
    assert abs(x[0, 2] + 30.0) < tol and np.all(np.abs(x[0, 6:12]) < tol)
    for k, (z, v, psi) in {
        1: (-200.0, 50.0, 0.0),
        2: (-200.0, 50.0, math.pi / 2),
        3: (-30.0, 0.0, math.pi / 2),
    }.items():
        i = (k * N - 1) if k else 0
        assert abs(x[i, 2] - z) < tol and np.allclose(vc[i], [v, 0.0, 0.0], atol=tol), (k, x[i, 2], vc[i])
        assert abs(x[i, 3]) < tol and abs(x[i, 5] - psi) < tol
    # exact tracking of the reference model (v^C_x, v^C_z, phi, theta, psi)
    tracked = np.column_stack([vc[:, 0], vc[:, 2], x[:, 3], x[:, 4], x[:, 5]])
    ref = xe[:, 0::2]
    assert np.allclose(tracked, ref, atol=1e-4 * 50.0), np.max(np.abs(tracked - ref), axis=0)
    # the reference starts at rest and keeps its rate bounds (the model's limits)
    assert np.all(np.abs(xe[0, 1::2]) < 1e-6)
    for k, c in enumerate(CHANNELS):
        lo, hi, rlo, rhi = tr.ext.lim[c][:4]
        assert np.all(xe[:, 2 * k + 1] >= rlo - 1e-6) and np.all(xe[:, 2 * k + 1] <= rhi + 1e-6), c


def test_closed_loop_is_not_faster_than_open_loop(solved, model):
    tr1, sol1 = solved
    tr0 = Transcription(model, case0_spec(model.vehicle), N)
    sol0 = tr0.solve(w0=tr0.pack(sol1.phase_s, *_split(tr1, sol1, 11)), verbose=False)
    assert sol0.success
    # both are local optima of nonconvex problems: case 0 warm-started from case 1's optimum
    # (feasible for case 0) can only improve on it, up to IPOPT's tolerance
    assert sol0.t_f <= sol1.t_f + 1e-3, (sol0.t_f, sol1.t_f)


def _split(tr, sol, nu0):
    """(X, U) of a case-1 solution restricted to the aircraft's states and case 0's controls."""
    X = np.stack([sol.x[p * tr.N : (p + 1) * tr.N].T for p in range(3)])
    U = np.stack([sol.u[p * tr.N : (p + 1) * tr.N, :nu0].T for p in range(3)])
    return X, U
