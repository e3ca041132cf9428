"""Tilt from the desired force direction (tilt_control.TiltControl, sec:config, fig:pitch): the
global thrust-direction step and the preferred-tilt schedule, against hand-derived values."""
import math

import pytest

from tiltwing_fcs.tilt_control import TiltControl

D2R = math.pi / 180.0
F_REF = 7355.0   # m g of the 750 kg vehicle, N
SCHED_V = [0.0, 10.0, 30.0, 70.0]
SCHED_D = [90 * D2R, 70 * D2R, 13 * D2R, 1 * D2R]


def law() -> TiltControl:
    return TiltControl(0.0, 90 * D2R, 30 * D2R, 0.01, 1.0, 10 * D2R, 30 * D2R, F_REF,
                       SCHED_V, SCHED_D, 2.0, 30.0, 45.0)


def f_p_step(tc, f_x, f_z, delta):
    """direction step for a propulsive share f_p = (f_x, f_z) in B at zero thrust (e = f_p)."""
    return tc.direction_tilt_step(f_x, f_z, 0.0, delta)


@pytest.mark.parametrize("angle_deg", [10.0, 45.0, 80.0])
def test_step_points_the_thrust_line_along_the_force(angle_deg):
    """f_p of 1 m g at angle a above the body x axis: the step is a - delta."""
    tc, a = law(), angle_deg * D2R
    d = f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 30 * D2R)
    assert d == pytest.approx(a - 30 * D2R, rel=1e-12)


def test_thrust_already_on_the_line_gives_no_step():
    """The thrust itself is part of f_p = e + T x_W(delta): no error, no step."""
    tc = law()
    assert tc.direction_tilt_step(0.0, 0.0, 5000.0, 40 * D2R) == pytest.approx(0.0, abs=1e-12)


def test_force_past_the_range_end_keeps_the_angle_for_pitch_support():
    """Backward-up f_p at 100 deg (hover, backward flight): the step goes past 90 deg; the excess
    becomes pitch support (fig:pitch_hover)."""
    tc, a = law(), 100 * D2R
    assert f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 90 * D2R) == pytest.approx(10 * D2R, rel=1e-12)


def test_step_fades_with_the_force_below_a_tenth_of_m_g():
    """|f_p| = 0.05 m g at 45 deg: half of the step (fade |f_p| / (0.1 f_ref))."""
    tc, a = law(), 45 * D2R
    d = f_p_step(tc, 0.05 * F_REF * math.cos(a), -0.05 * F_REF * math.sin(a), 30 * D2R)
    assert d == pytest.approx(0.5 * 15 * D2R, rel=1e-12)


@pytest.mark.parametrize("angle_deg", [-89.0, -91.0])
def test_downward_force_sits_on_the_cut_of_the_angle(angle_deg):
    """The known defect (test_cf_closed_loop xfail): f_p just either side of straight down gives
    steps of opposite sign and nearly 2 pi apart (-89 - 11 = -100 deg, 269 - 11 = 258 deg)."""
    tc, a = law(), angle_deg * D2R
    d = f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 11 * D2R)
    want = (a if a >= -0.5 * math.pi else a + 2 * math.pi) - 11 * D2R
    assert d == pytest.approx(want, rel=1e-12)


@pytest.mark.parametrize("v,want_deg", [(-3.0, 90.0), (0.0, 90.0), (5.0, 80.0), (10.0, 70.0), (20.0, 41.5),
                                        (30.0, 13.0), (50.0, 7.0), (70.0, 1.0), (80.0, 1.0)])
def test_schedule_is_linear_between_its_points_and_held_at_its_ends(v, want_deg):
    assert law().scheduled(v) == pytest.approx(want_deg * D2R, rel=1e-12)
