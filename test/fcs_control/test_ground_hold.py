"""The controller's ground hold (CONTROLLER.md "Ground handling"), one controller step at a time
against hand-derived values: on the ground with no climb commanded each thrust falls towards
ground idle by ground.thrust_down_rate_nps * dt per step (their differences from the mean closing
at ground.thrust_equalise_rate_nps), the tilt rises to 90 deg at its rate
limit, elevons and air brake return to 0 at theirs, integrators and hedge are zero and the
references sit on the measured state; a commanded climb (h_dot_com above ground.liftoff_hdot_mps)
or the gear clear of the ground runs the normal law."""

from __future__ import annotations

import math

import numpy as np
import pytest
from tiltwing_model.limits import actuator_limits

from tiltwing_fcs.controller import Controller
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle

DT = 0.01


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def _landed(veh, u):
    """Outputs resting on the gear with actuators u (AircraftOutputs, on_ground true)."""
    m = TiltwingModel(veh, DT)
    m.reset(u=u)
    y = m.outputs()
    assert y.on_ground
    return y


def _touchdown_actuators(veh):
    u = trim_hover(veh).u.copy()
    u[8:10] = math.radians(80.0)  # wings short of hover
    u[10:14] = [0.1, -0.1, 0.05, -0.05]  # elevons deflected
    u[14] = 0.2  # air brake out
    return u


def test_ground_hold_steps_towards_idle_and_hover_tilt(veh):
    u0 = _touchdown_actuators(veh)
    y = _landed(veh, u0)
    # equalising off: each thrust's own fall is checked here, the equalising in the next test
    ctl = Controller(
        OnboardModel(veh), {"ground.thrust_down_rate_nps": 400.0, "ground.thrust_equalise_rate_nps": 0.0}, DT
    )
    ctl.reset(y)
    ctl.int_v = [1.0, -1.0, 2.0]
    ctl.hedge = np.ones(6)
    cmd = FilterOutput(
        t_s=y.t_s, v_c_d_mps=np.array([2.0, 1.0, 0.3]), euler_d_rad=np.array([0.2, 0.1, 0.5]), h_dot_com_mps=-0.3
    )  # sink held
    u, st = ctl.step(cmd, y)
    _, _, rate = actuator_limits(veh)
    assert ctl.ground_hold
    np.testing.assert_allclose(u[:8], u0[:8] - 400.0 * DT, rtol=0, atol=1e-9)
    np.testing.assert_allclose(u[8:10], math.radians(80.0) + rate[8] * DT, rtol=0, atol=1e-9)
    np.testing.assert_allclose(u[10:14], u0[10:14] - np.sign(u0[10:14]) * rate[10:14] * DT, rtol=0, atol=1e-9)
    assert u[14] == pytest.approx(0.2 - rate[14] * DT, abs=1e-9)
    assert ctl.int_v == [0.0, 0.0, 0.0] and not ctl.hedge.any()
    np.testing.assert_allclose(st.v_c_ref_mps, y.v_c_mps, atol=1e-12)
    np.testing.assert_allclose(st.euler_ref_rad, y.euler_rad, atol=1e-12)
    # held long enough: idle thrust, 90 deg, neutral surfaces, exactly (no overshoot of the targets)
    for _ in range(400):
        u, _ = ctl.step(cmd, y)
    assert np.all(u[:8] == 0.0) and np.all(u[10:] == 0.0)
    np.testing.assert_allclose(u[8:10], math.pi / 2, atol=1e-9)


@pytest.mark.parametrize(
    "h_dot_com, on_ground, hold", [(0.0, True, True), (0.1, True, True), (0.5, True, False), (-0.3, False, False)]
)
def test_ground_hold_only_on_the_ground_without_a_commanded_climb(veh, h_dot_com, on_ground, hold):
    y = _landed(veh, trim_hover(veh).u)
    if not on_ground:
        m = TiltwingModel(veh, DT)
        m.reset(r_n_m=(0.0, 0.0, -50.0), u=trim_hover(veh).u)
        y = m.outputs()
        assert not y.on_ground
    ctl = Controller(OnboardModel(veh), {"ground.liftoff_hdot_mps": 0.1}, DT)
    ctl.reset(y)
    _, st = ctl.step(FilterOutput(t_s=y.t_s, h_dot_com_mps=h_dot_com), y)
    assert ctl.ground_hold == hold
    assert st.solver_status_text.startswith("ground hold") == hold


def test_ground_hold_closes_thrust_differences_at_the_equalise_rate(veh):
    """Each thrust's difference from the mean of the eight shrinks by
    ground.thrust_equalise_rate_nps * dt per step (hand-derived), while the mean falls by
    ground.thrust_down_rate_nps * dt: a 300 N front/rear split is gone after 300 / 2000 s = 15 steps."""
    u0 = trim_hover(veh).u.copy()
    u0[:4] += 300.0
    u0[4:8] -= 300.0
    y = _landed(veh, u0)
    ctl = Controller(
        OnboardModel(veh), {"ground.thrust_down_rate_nps": 400.0, "ground.thrust_equalise_rate_nps": 2000.0}, DT
    )
    ctl.reset(y)
    ctl.u_prev = u0.copy()
    cmd = FilterOutput(t_s=y.t_s, h_dot_com_mps=0.0)
    mean0, d0 = u0[:8].mean(), u0[:8] - u0[:8].mean()
    for k in range(1, 31):
        u, _ = ctl.step(cmd, y)
        d_expected = np.sign(d0) * np.maximum(np.abs(d0) - 2000.0 * DT * k, 0.0)
        np.testing.assert_allclose(u[:8], mean0 - 400.0 * DT * k + d_expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    "equalise_nps, level_rad, worst_range_deg",
    [(2000.0, 0.0873, (0.0, 3.0)), (0.0, 0.5, (30.0, 360.0)), (0.0, 0.0873, (5.0, 15.0))],
)
def test_a_moment_commanded_at_touchdown_is_not_held_against_the_gear(veh, equalise_nps, level_rad, worst_range_deg):
    """Plant and controller in closed loop: landed with 4/5 of the hover thrust split 300 N per rotor
    front against rear (the air law's answer to a gust just before touchdown). With the split
    closing (2000 N/s) the aircraft stays within 3 deg of level. Held (rate 0) with the level
    condition out of the way (0.5 rad), the split tips it over backwards (beyond 30 deg): the test
    can tell the two apart. Held, but with ground.level_rad at 5 deg, the ground hold lets go past
    5 deg and the air law levels the aircraft again: more than 5 deg (it did pitch up), less than
    15 deg (it caught it)."""
    u0 = trim_hover(veh).u.copy()
    u0[:8] *= 0.8
    u0[:4] += 300.0
    u0[4:8] -= 300.0
    m = TiltwingModel(veh, DT)
    m.reset(u=u0)
    y = m.outputs()
    ctl = Controller(
        OnboardModel(veh),
        {
            "ground.thrust_down_rate_nps": 400.0,
            "ground.thrust_equalise_rate_nps": equalise_nps,
            "ground.level_rad": level_rad,
        },
        DT,
    )
    ctl.reset(y)
    ctl.u_prev = u0.copy()
    worst = 0.0
    for _ in range(400):
        u, _ = ctl.step(FilterOutput(t_s=y.t_s, h_dot_com_mps=0.0), y)
        m.step(u)
        y = m.outputs()
        worst = max(worst, abs(math.degrees(y.euler_rad[1])))
    assert worst_range_deg[0] < worst < worst_range_deg[1], worst
