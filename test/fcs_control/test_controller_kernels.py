"""The controller's compiled step (controller_kernels) against plain Python.

* _hypot against math.hypot, which the direction law called before it was compiled: the C
  library's hypot differs from the interpreter's in the last bit for some inputs, the emulation
  must not. Tolerance 2 ulp (rtol 4.5e-16): the interpreter's own algorithm changed between
  versions (3.12 squares with fma), each correctly rounded in nearly all cases.
* tilt_step against the Python formula it replaced, composed here of TiltControl.scheduled,
  newton_tilt_step and direction_tilt_step, over random force errors, speeds and tilts that hit
  the range, the rate limit, the thrust bounds and both laws' blend. Tolerance 1e-12 relative plus
  1e-12 absolute: the same IEEE operations in the same order; libm's asin/cos/sin may differ by an
  ulp between the compiled and the interpreted call on some hosts.
* the whole air step with every kernel compiled against the same step with every kernel
  interpreted (each dispatcher of controller_kernels replaced by its py_func), fed the same
  inputs, recorded from the paper mission's take-off and transition with wind, turbulence and
  sensors on: command u and every status number agree to 1e-9 relative plus 1e-9 absolute (in
  N, N m, rad: far below anything the law resolves; the same operations, so only libm's ulps,
  carried through one step's arithmetic and the allocation QP's tolerance-bounded solve, which
  sees the same data, can differ)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

import tiltwing_fcs.controller as C
import tiltwing_fcs.controller_kernels as K
from tiltwing_fcs.tilt_control import TiltControl

D2R = math.pi / 180.0
SCHED_V = [0.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 35.5, 37.0, 40.0, 50.0, 60.0, 70.0]
SCHED_D = [1.5708, 1.2434, 1.0666, 0.8936, 0.7362, 0.6007, 0.4889, 0.4712, 0.2094, 0.1419, 0.0791, 0.0443, 0.0234]


def test_hypot_is_the_interpreters():
    rng = np.random.default_rng(7)
    for scale in (1e-310, 1e-3, 1.0, 1e4, 1e300):
        for a, b in rng.normal(size=(20000, 2)) * scale:
            assert K._hypot(a, b) == pytest.approx(math.hypot(a, b), rel=4.5e-16, abs=0.0)
    for a, b in ((0.0, 0.0), (-0.0, 3.0), (3.0, -4.0), (math.inf, 1.0), (1e308, 1e308)):
        assert K._hypot(a, b) == math.hypot(a, b)
    assert math.isnan(K._hypot(math.nan, 1.0))


def _python_tilt_step(tc: TiltControl, e_x, e_z, bT_x, bT_z, bd_x, bd_z, t_sum, t_sum_max, delta, theta, theta_d, v_x):
    """The tilt step as TiltControl computed it in Python (tilt_control module docstring)."""
    d_pref = tc.scheduled(v_x) - delta
    r = v_x / tc.v_dir_full
    w_pref = tc.w_sched * min(1.0, r * r)
    d_newton = tc.newton_tilt_step(e_x, e_z, bT_x, bT_z, bd_x, bd_z, t_sum, t_sum_max, d_pref, w_pref)
    beta = min(max((tc.v_dir_off - v_x) / (tc.v_dir_off - tc.v_dir_full), 0.0), 1.0) ** 2
    d_delta = d_newton
    if beta > 0.0:
        d_dir = tc.direction_tilt_step(e_x, e_z, t_sum, delta)
        d_delta = (1.0 - beta) * d_newton + beta * max(-tc.step_max, min(tc.step_max, d_dir))
    iota = delta + d_delta + (theta - theta_d)
    prev = tc.delta_cmd
    cmd = min(max(min(max(iota, tc.lo), tc.hi), prev - tc.rate_step), prev + tc.rate_step)
    sup = tc.k_ps * min(max(iota - cmd, -tc.sup_max), tc.sup_max)
    return cmd, (sup if math.isfinite(sup) else 0.0), iota


def test_tilt_step_is_the_python_formula():
    tc = TiltControl(0.0, 90 * D2R, 20 * D2R, 0.01, 1.0, 10 * D2R, 30 * D2R, 14000.0, SCHED_V, SCHED_D, 2.0, 30.0, 45.0)
    rng = np.random.default_rng(3)
    t_max = 8 * 2000.0
    for _ in range(5000):
        e_x, e_z = rng.normal(size=2) * rng.choice([10.0, 3000.0, 30000.0])
        bT_x, bT_z = rng.normal(size=2) * rng.choice([0.0, 1.0])
        bd_x, bd_z = rng.normal(size=2) * rng.choice([0.0, 1e3, 3e4])
        t_sum = rng.choice([0.0, t_max, rng.uniform(0.0, t_max)])
        delta, v_x = rng.uniform(0.0, 90 * D2R), rng.uniform(-10.0, 80.0)
        theta, theta_d = rng.normal(size=2) * 0.1
        prev = rng.uniform(0.0, 90 * D2R)
        args = (e_x, e_z, bT_x, bT_z, bd_x, bd_z, t_sum, t_max, delta, theta, theta_d, v_x)
        tc.delta_cmd = prev
        want = _python_tilt_step(tc, *args)
        got = tc.step(*args)
        assert (got.delta_cmd_rad, got.theta_support_rad, got.iota_desired_rad) == pytest.approx(
            want, rel=1e-12, abs=1e-12
        )
        assert tc.delta_cmd == got.delta_cmd_rad


def _interpreted(monkeypatch) -> None:
    """Every kernel of controller_kernels run as plain Python (their calls to each other too)."""
    for name in dir(K):
        f = getattr(K, name)
        if isinstance(f, numba.core.registry.CPUDispatcher):
            monkeypatch.setattr(K, name, f.py_func)


def _recorded_inputs(t_end_s: float):
    """(command, sensed outputs) of every controller step of the paper mission up to t_end_s,
    everything on, with the controller that flew it."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from bench_chain import bench_params

    from tiltwing_tools import sim_chain

    seen, orig = [], C.Controller.step

    def step(self, cmd, outputs):
        seen.append((cmd, outputs))
        return orig(self, cmd, outputs)

    C.Controller.step = step
    try:
        sim_chain.fly_mission(t_end_s=t_end_s, params=bench_params(True, True))
    finally:
        C.Controller.step = orig
    return seen


def test_air_step_compiled_equals_interpreted(monkeypatch):
    from tiltwing_common.params import find_params_dir, load_params_file
    from tiltwing_fcs.onboard_model import OnboardModel

    seen = _recorded_inputs(60.0)  # take-off, hover and the start of the transition
    params = load_params_file(Path(find_params_dir()) / "controller.yaml", C.CONTROLLER_SCHEMA)
    onboard = OnboardModel.from_file()
    compiled = C.Controller(onboard, params)
    compiled.reset(seen[0][1])
    out_c = [compiled.step(c, y) for c, y in seen]
    _interpreted(monkeypatch)
    interp = C.Controller(onboard, params)
    interp.reset(seen[0][1])
    out_i = [interp.step(c, y) for c, y in seen]
    n_air = 0
    for (u_c, s_c), (u_i, s_i), (_, y) in zip(out_c, out_i, seen):
        tol = dict(rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(u_c, u_i, **tol)
        for f in ("nu_desired", "nu_achieved", "hedge", "v_c_ref_mps", "euler_ref_rad"):
            np.testing.assert_allclose(getattr(s_c, f), getattr(s_i, f), **tol, err_msg=f)
        for f in ("tilt_desired_rad", "pitch_support_rad", "residual_norm"):
            assert getattr(s_c, f) == pytest.approx(getattr(s_i, f), **{"rel": 1e-9, "abs": 1e-9}), f
        assert s_c.saturated == s_i.saturated and s_c.solver_status == s_i.solver_status
        n_air += not y.on_ground
    assert n_air > 1000  # the air law ran (not only the ground hold)
