"""Case 0 (open-loop aircraft, sec:res:ocp) on a coarse grid, and the problem's failure paths.

8 nodes per phase solve in seconds; the optimum must meet x_0..x_3, its trapezoidal defects and
its bounds, and a re-evaluation of the symbolic dynamics at its nodes must agree with the
simulation's derivative there (the smoothing is small along the optimum). A problem whose bounds
contradict each other is rejected before solving with the bounds' names; a problem IPOPT cannot
solve exits 1, says IPOPT's status and the most violated constraint, and writes no result file.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from tiltwing_ocp.bounds import Bound, InfeasibleBounds, case0_spec, check_feasible
from tiltwing_ocp.cli import solve_and_write
from tiltwing_ocp.collocation import Transcription
from tiltwing_ocp.dynamics import SymbolicModel
from tiltwing_ocp.report import v_control_frame_np

from tiltwing_ocp import sim

N = 8


@pytest.fixture(scope="module")
def model():
    return SymbolicModel()


@pytest.fixture(scope="module")
def solved(model):
    tr = Transcription(model, case0_spec(model.vehicle), N)
    return tr, tr.solve(verbose=False)


def test_case0_coarse_grid_meets_the_boundary_conditions(solved):
    tr, sol = solved
    assert sol.success, (sol.status, sol.worst)
    x = sol.x
    vc = v_control_frame_np(x)
    nodes = {0: 0, 1: N - 1, 2: 2 * N - 1, 3: 3 * N - 1}
    # IPOPT's tolerance 1e-6 on scaled constraints (scales 50-300): 1e-3 m and m/s are met
    tol = 1e-3
    assert abs(x[0, 2] + 30.0) < tol and np.all(np.abs(x[0, 6:12]) < tol) and abs(x[0, 4]) < tol
    for k, (z, v, psi) in {
        1: (-200.0, 50.0, 0.0),
        2: (-200.0, 50.0, math.pi / 2),
        3: (-30.0, 0.0, math.pi / 2),
    }.items():
        i = nodes[k]
        assert abs(x[i, 2] - z) < tol, (k, x[i, 2])
        assert np.allclose(vc[i], [v, 0.0, 0.0], atol=tol), (k, vc[i])
        assert abs(x[i, 3]) < tol and abs(x[i, 5] - psi) < tol, (k, x[i, 3], x[i, 5])
    assert 1.0 <= sol.t_f <= 300.0
    assert all(p > 0.5 for p in sol.phase_s)


def test_case0_optimum_is_flyable_by_the_simulation_model(solved, model):
    tr, sol = solved
    # the simulation's derivative at the optimum's nodes against the smooth model's: the
    # stand-ins change the dynamics along the optimum by well under 1 % of each rate's scale
    worst = 0.0
    for x, u in zip(sol.x, sol.u15):
        ref = sim.sim_derivative(model.vehicle, x, u)
        f = np.asarray(model.f(x, u)).ravel()
        worst = max(worst, float(np.max(np.abs(f - ref) / np.maximum(np.abs(ref), 1.0))))
    assert worst < 1e-2, worst
    # every propeller within 0..T_max and every bound of tab:Vars kept (small slack: IPOPT's tol)
    lo, hi, _ = sim.actuator_limits(model.vehicle)
    assert np.all(sol.u15[:, :8] >= -1e-3) and np.all(sol.u15[:, :8] <= hi[0] + 1e-3)
    for j, b in enumerate(tr.spec.states):
        assert np.all(sol.x[:, j] >= b.lo - 1e-6 * max(1.0, abs(b.lo))), b.name
        assert np.all(sol.x[:, j] <= b.hi + 1e-6 * max(1.0, abs(b.hi))), b.name


def test_contradicting_bounds_are_rejected_by_name(model):
    spec = case0_spec(model.vehicle)
    spec.states[4] = Bound("theta_rad", "rad", 0.3, 0.1, -0.1, 0.1)  # lower above upper
    spec.boundary[1]["r_n_z_m"] = -400.0  # below r_z's bound -220
    spec.tf_hi = 0.5  # below 1 s lower bound
    with pytest.raises(InfeasibleBounds) as exc:
        check_feasible(spec)
    msg = str(exc.value)
    assert "theta_rad: lower bound 0.3 > upper bound 0.1" in msg
    assert "boundary x_1 r_n_z_m = -400" in msg
    assert "t_f: lower bound 1 s > upper bound 0.5 s" in msg
    with pytest.raises(InfeasibleBounds):
        Transcription(model, spec, N)


def test_unsolvable_problem_fails_loudly_and_writes_nothing(model, tmp_path, capsys):
    # consistent bounds, but climbing 170 m at |r_z rate| <= 1 m/s within t_f <= 60 s is impossible
    spec = case0_spec(model.vehicle)
    spec.states[2].rate_lo, spec.states[2].rate_hi = -1.0, 1.0
    spec.tf_hi = 60.0
    check_feasible(spec)  # the pre-check cannot see this one
    tr = Transcription(model, spec, 5)
    out = tmp_path / "out"
    out.mkdir()
    (out / "ocp_0.json").write_text("{}")  # a stale result from an earlier run must not survive
    rc, sol = solve_and_write(tr, str(out), "test", max_iter=150, verbose=False)
    err = capsys.readouterr().err
    assert rc == 1 and sol is None
    assert "FAILED, IPOPT status" in err and "most violated:" in err, err
    assert not os.path.exists(out / "ocp_0.json")
