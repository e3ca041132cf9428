"""Forward velocity command filter (sec:pilotcontrol): vdot_com cases, hover damping with
delta_th = 0.7 and K_omega = 3, funnel limit, backward flight as velocity command."""

import math

import pytest

from tiltwing_fcs.command_filter.forward import ForwardFilter, forward_acceleration_command

VMAX, VMIN, DTH, KOM, VHT = 5.0, -2.5, 0.7, 3.0, 10.0


def make(v0=0.0):
    f = ForwardFilter(VMAX, VMIN, DTH, KOM, VHT, -5.0, 70.0)
    f.reset(v0)
    return f


@pytest.mark.parametrize(
    "dx, eta, expected",
    [
        (0.5, 1.0, 2.5),
        (0.0, 1.0, 0.0),
        (-0.5, 1.0, -1.25),
        (-1.0, 1.0, -2.5),
        (1.0, 0.25, 1.25),
        (-1.0, 0.25, -0.625),
        (0.3, 0.0, 0.0),
    ],
)
def test_acceleration_command_both_signs_and_funnel(dx, eta, expected):
    assert forward_acceleration_command(dx, eta, VMAX, VMIN) == pytest.approx(expected)


def test_damped_step_below_and_at_v_ht():
    f = make(4.0)
    v, vdot = f.step(0.4, 1.0, 0.01)  # damped: v_eq = 2/0.35, decay 3*0.35
    v_eq = 2.0 / 0.35
    assert v == pytest.approx(v_eq + (4.0 - v_eq) * math.exp(-1.05 * 0.01))
    assert vdot == pytest.approx((v - 4.0) / 0.01)
    f = make(10.0)  # exactly V_h/t: still damped, moves down with 0.4
    v, _ = f.step(0.4, 1.0, 0.01)
    assert v < 10.0


def test_undamped_step_just_above_v_ht():
    f = make(10.01)
    v, vdot = f.step(0.4, 1.0, 0.01)
    assert vdot == pytest.approx(2.0) and v == pytest.approx(10.03)


def test_damped_rate_is_limited_to_the_acceleration_envelope():
    f = make(0.0)
    _, vdot = f.step(1.0, 1.0, 0.01)  # K_omega vdot_max = 15 m/s^2 unlimited
    assert vdot == pytest.approx(5.0)
    f = make(5.0)
    _, vdot = f.step(-1.0, 1.0, 0.01)  # 3 (-2.5 - 1.75) = -12.75 unlimited
    assert vdot == pytest.approx(-2.5)


def test_delta_th_holds_exactly_v_ht_and_more_leaves_hover():
    f = make(0.0)
    for _ in range(4000):
        f.step(0.7, 1.0, 0.01)
    assert f.v_x_d == pytest.approx(10.0, abs=1e-6) and f.damped()
    for _ in range(300):
        f.step(0.75, 1.0, 0.01)
    assert not f.damped() and f.v_x_d > 10.0


def test_backward_flight_is_a_velocity_command():
    f = make(0.0)
    for _ in range(2000):
        f.step(-0.5, 1.0, 0.01)
    assert f.damped() and f.v_x_d == pytest.approx(-1.25 / 0.35, abs=1e-6)  # -3.57 m/s held
    for _ in range(2000):
        f.step(-1.0, 1.0, 0.01)
    assert f.v_x_d == pytest.approx(-5.0)  # equilibrium -7.1 m/s beyond V_min: held at V_min


def test_speed_limit_is_approached_without_an_acceleration_jump():
    f = make(60.0)
    v, vdot = f.step(1.0, 1.0, 0.1)
    assert vdot == pytest.approx(5.0)  # k_env (70 - 60) = 10 > vdot_max
    f = make(67.0)
    v, vdot = f.step(1.0, 1.0, 0.1)
    assert vdot == pytest.approx(1.0 * (70.0 - 67.0)) and v == pytest.approx(67.3)
    for _ in range(200):
        v, vdot = f.step(1.0, 1.0, 0.1)
    assert 69.99 < v <= 70.0


def test_released_stick_in_cruise_keeps_the_speed():
    f = make(50.0)
    for _ in range(100):
        f.step(0.0, 1.0, 0.01)
    assert f.v_x_d == 50.0


def test_funnel_lowers_the_speed_limit_by_decelerating():
    f = make(25.0)  # eta 0.25 -> limit 17.5 m/s
    v, vdot = f.step(0.0, 0.25, 0.1)  # k_env (17.5 - 25) = -7.5 beyond vdot_min
    assert vdot == pytest.approx(-2.5) and v == pytest.approx(24.75)
    f = make(19.0)
    v, vdot = f.step(0.0, 0.25, 0.1)
    assert vdot == pytest.approx(-1.5) and v == pytest.approx(18.85)
    for _ in range(200):
        v_prev = v
        v, _ = f.step(0.0, 0.25, 0.1)
        assert 17.5 <= v <= v_prev
    assert v == pytest.approx(17.5, abs=1e-3)
