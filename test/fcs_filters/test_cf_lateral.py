"""Lateral command filter: sideward acceleration in hover blending into coordinated turns
(eq:phi_dot_turn, phi_d), HAT scaling on the sideward part only."""

import math

import pytest

from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA
from tiltwing_fcs.command_filter.lateral import (
    LateralFilter,
    course_blend,
    lateral_effectiveness,
    roll_command,
    turn_rate_command,
)
from tiltwing_fcs.command_filter.trc import G

PSI_MAX = math.radians(15.0)


@pytest.mark.parametrize(
    "a, v, expected",
    [
        (2.0, 5.0, 0.0),
        (2.0, 10.0, 0.0),  # hover, and exactly at V_h/t: no turn
        (2.0, 10.0 + 1e-9, 2.0 / (10.0 + 1e-9)),
        (2.0, 20.0, 0.1),
        (-2.0, 40.0, -0.05),
        (9.81, 15.0, PSI_MAX),
        (-9.81, 15.0, -PSI_MAX),
    ],
)  # limited to psi_dot_max
def test_turn_rate_command_cases(a, v, expected):
    assert turn_rate_command(a, v, 10.0, PSI_MAX) == pytest.approx(expected)


@pytest.mark.parametrize("v, w", [(0.0, 0.0), (10.0, 0.0), (23.5, 0.5), (37.0, 1.0), (60.0, 1.0)])
def test_course_blend(v, w):
    assert course_blend(v, 10.0, 37.0) == pytest.approx(w)


def test_stick_effectiveness_blends_from_hover_to_turn():
    g_tan30 = G * math.tan(math.radians(30.0))
    assert lateral_effectiveness(0.0, 2.5, math.radians(30), 10, 37) == pytest.approx(2.5)
    assert lateral_effectiveness(37.0, 2.5, math.radians(30), 10, 37) == pytest.approx(g_tan30)
    assert lateral_effectiveness(23.5, 2.5, math.radians(30), 10, 37) == pytest.approx((2.5 + g_tan30) / 2)


def test_roll_command_hover_cruise_and_limit():
    phi_c, phi_d = roll_command(G * math.tan(math.radians(10.0)), 0.0, 0.0, 0.0, math.radians(45))
    assert phi_c == pytest.approx(math.radians(10.0)) and phi_d == pytest.approx(phi_c)
    phi_c, phi_d = roll_command(0.0, 0.0, 0.1, 50.0, math.radians(45))  # coordinated turn
    assert phi_c == 0.0 and phi_d == pytest.approx(math.atan(5.0 / G))
    _, phi_d = roll_command(1.081, -1.0, 0.0, 0.0, math.radians(45))  # climbing: g - vdot_z
    assert phi_d == pytest.approx(math.atan(1.081 / (G + 1.0)))
    _, phi_d = roll_command(2 * G, 0.0, 0.0, 0.0, math.radians(45))
    assert phi_d == pytest.approx(math.radians(45))


def make(v_y=0.0):
    f = LateralFilter(COMMAND_FILTER_SCHEMA.defaults())
    f.reset(v_y)
    return f


@pytest.mark.parametrize("eta", [1.0, 0.25])
def test_cruise_turn_is_not_scaled_by_the_funnel(eta):
    f = make()
    a_y = 0.5 * G * math.tan(math.radians(30.0))
    phi_d = f.step(0.5, eta, 50.0, 0.0, 0.0, 0.01)
    assert f.psi_dot_c == pytest.approx(a_y / 50.0)
    assert phi_d == pytest.approx(math.atan(a_y / G))
    assert f.v_y_d == 0.0


@pytest.mark.parametrize("eta", [1.0, 0.25])
def test_hover_sideward_speed_is_hover_damped_and_funnel_scaled(eta):
    f = make()
    phi_d = f.step(1.0, eta, 0.0, 0.0, 0.0, 0.01)
    assert phi_d > 0.0 and f.psi_dot_c == 0.0
    for _ in range(1500):
        f.step(1.0, eta, 0.0, f.v_y_d, 0.0, 0.01)  # aircraft tracks v_y,d
    assert f.v_y_d == pytest.approx(eta * 5.0, rel=1e-6)  # eta a_hover / K_zeta,vy
    for _ in range(1500):
        phi_d = f.step(0.0, eta, 0.0, f.v_y_d, 0.0, 0.01)
    assert f.v_y_d == pytest.approx(0.0, abs=1e-6) and abs(phi_d) < 1e-3  # released: stops
