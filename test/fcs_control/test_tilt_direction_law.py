"""Tilt from the desired force direction (tilt_control.TiltControl, sec:config, fig:pitch): the
global thrust-direction step and its weight, against hand-derived values."""
import math

import pytest

from tiltwing_fcs.tilt_control import TiltControl

D2R = math.pi / 180.0
F_REF = 7355.0   # m g of the 750 kg vehicle, N


def law() -> TiltControl:
    return TiltControl(0.0, 90 * D2R, 30 * D2R, 0.01, 1.0, 10 * D2R, 30 * D2R, F_REF,
                       [0.0, 70.0], [90 * D2R, 0.0], 2.0, 30.0, 45.0)


def f_p_step(tc, f_x, f_z, delta):
    """direction step for a propulsive share f_p = (f_x, f_z) in B at zero thrust (e = f_p)."""
    return tc.direction_tilt_step(f_x, f_z, 0.0, delta)


@pytest.mark.parametrize("angle_deg", [10.0, 45.0, 80.0])
def test_step_points_the_thrust_line_along_an_attainable_force(angle_deg):
    """f_p of 1 m g at angle a above the body x axis (inside 0..90 deg): the step is a - delta."""
    tc, a = law(), angle_deg * D2R
    d = f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 30 * D2R)
    assert d == pytest.approx(a - 30 * D2R, rel=1e-12)


def test_thrust_already_on_the_line_gives_no_step():
    """The thrust itself is part of f_p = e + T x_W(delta): no error, no step."""
    tc = law()
    assert tc.direction_tilt_step(0.0, 0.0, 5000.0, 40 * D2R) == pytest.approx(0.0, abs=1e-12)


def test_force_just_outside_the_range_keeps_the_angle_for_pitch_support():
    """Backward-up f_p at 100 deg (hover, backward flight): the step goes past 90 deg, the
    excess becomes pitch support (fig:pitch_hover); weight 1 since the 90 deg direction delivers
    cos(10 deg) of the force."""
    tc, a = law(), 100 * D2R
    d = f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 90 * D2R)
    assert d == pytest.approx(10 * D2R, rel=1e-12)


@pytest.mark.parametrize("angle_deg", [-91.0, -100.0, -135.0, -170.0, 181.0])
def test_force_pointing_away_from_every_thrust_direction_gives_no_step(angle_deg):
    """f_p downwards or backward-down (the wing lifts more than wanted while decelerating): no
    thrust direction in 0..90 deg delivers any of it, so there is no direction step (the angle
    sits opposite the range there: it swung between -76 and +257 deg from one step to the next)."""
    tc, a = law(), angle_deg * D2R
    assert f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 11 * D2R) == 0.0


def test_weight_fades_continuously_towards_a_direction_nothing_can_deliver():
    """f_p of 0.5 m g at -89 deg (almost straight down, a little forward): the nearest attainable
    direction (0 deg, forward) delivers 0.5 m g cos(89 deg) of it, so the step is weighted by
    that over 0.1 m g, 5 cos(89 deg) = 0.087; the weight reaches 0 continuously at -90 deg."""
    tc = law()
    a = -89 * D2R
    d = f_p_step(tc, 0.5 * F_REF * math.cos(a), -0.5 * F_REF * math.sin(a), 11 * D2R)
    assert d == pytest.approx((a - 11 * D2R) * 5.0 * math.cos(a), rel=1e-9)
