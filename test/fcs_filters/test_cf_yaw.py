"""Yaw/course command filter: yaw-rate fade with speed, heading hold in hover, course hold with
the wind-correction angle in cruise."""

import math

import pytest

from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA
from tiltwing_fcs.command_filter.yaw import YawFilter, wind_correction_angle, yaw_fade

PSI_MAX = math.radians(15.0)


@pytest.mark.parametrize("v, fade", [(0.0, 1.0), (5.0, 0.25), (9.0, 0.01), (10.0, 0.0), (20.0, 0.0), (-5.0, 1.0)])
def test_yaw_fade_vanishes_at_v_ht(v, fade):
    assert yaw_fade(v, 10.0) == pytest.approx(fade)


def make(**over):
    p = COMMAND_FILTER_SCHEMA.resolve(over)
    return YawFilter(p)


def test_heading_rate_and_heading_hold_in_hover():
    y = make()
    y.reset(0.5, 0.3, 0.0)
    psi_d, rate = y.step(1.0, 0.0, 0.3, 0.0, 1.0)
    assert rate == pytest.approx(PSI_MAX) and psi_d == pytest.approx(0.5 + PSI_MAX)
    psi_d, rate = y.step(-0.5, 5.0, 0.3, 0.0, 1.0)
    assert rate == pytest.approx(-0.5 * 0.25 * PSI_MAX)
    psi_hold = psi_d
    for _ in range(100):
        psi_d, rate = y.step(0.0, 2.0, 0.3, 0.0, 0.1)
    assert psi_d == psi_hold and rate == 0.0


def test_yaw_stick_has_no_effect_from_v_ht_on():
    y = make()
    y.reset(0.0, 0.0, 10.0)
    assert y.step(1.0, 10.0, 0.0, 0.0, 1.0) == (0.0, 0.0)


def test_course_hold_adds_the_wind_correction_angle():
    y = make()
    y.reset(1.0, 0.1, 50.0)  # psi_d starts at the current heading
    assert y.step(0.0, 50.0, 0.1, 0.0, 0.01)[0] == pytest.approx(1.0)
    assert y.step(0.0, 50.0, 0.2, 0.0, 0.01)[0] == pytest.approx(1.1)  # crab more, same course
    assert y.step(0.0, 23.5, 0.2, 0.0, 0.01)[0] == pytest.approx(0.9 + 0.5 * 0.2)


def test_turn_rate_enters_psi_d_only_when_configured():
    y = make()
    y.reset(0.0, 0.0, 50.0)
    assert y.step(0.0, 50.0, 0.0, 0.1, 1.0) == (0.0, 0.0)
    y = make(**{"yaw.integrate_turn_rate": True})
    y.reset(0.0, 0.0, 50.0)
    assert y.step(0.0, 50.0, 0.0, 0.1, 1.0) == pytest.approx((0.1, 0.1))


def test_wind_correction_angle_is_air_minus_ground_course_and_wraps():
    assert wind_correction_angle(0.3, -0.1, 0.2) == 0.0  # still air: any sideslip gives 0
    assert wind_correction_angle(0.3, 0.0, 0.2) == pytest.approx(0.1)  # crab into the wind
    assert wind_correction_angle(3.1, 0.0, -3.1) == pytest.approx(6.2 - 2 * math.pi)
    assert wind_correction_angle(math.pi, 0.0, 0.0) == pytest.approx(-math.pi)  # [-pi, pi) (frames.wrap_pi)
