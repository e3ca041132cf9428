"""Tilt from the desired force direction (tilt_control.TiltControl, sec:config, fig:pitch): the
global thrust-direction step and the preferred-tilt schedule, against hand-derived values."""

import math

import numpy as np
import pytest

from tiltwing_fcs.tilt_control import TiltControl

D2R = math.pi / 180.0
F_REF = 7355.0  # m g of the 750 kg vehicle, N
SCHED_V = [0.0, 10.0, 30.0, 70.0]
SCHED_D = [90 * D2R, 70 * D2R, 13 * D2R, 1 * D2R]


def law() -> TiltControl:
    return TiltControl(0.0, 90 * D2R, 30 * D2R, 0.01, 1.0, 10 * D2R, 30 * D2R, F_REF, SCHED_V, SCHED_D, 2.0, 30.0, 45.0)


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


def test_downward_force_gives_a_continuous_step_across_the_former_cut():
    """f_p of 1 m g just either side of straight down, thrust line at 11 deg: the angle from the
    thrust line is a = -100 and -102 deg, past the normal, so the line turns towards -f_p (up and
    forward, at 80 and 78 deg): asin(sin a) = -(180 - 100) = -80 and -(180 - 102) = -78 deg. The
    steps differ by the 2 deg the force turned (the angle cut at -90 deg gave -100 and +258 deg)."""
    tc = law()
    d = [f_p_step(tc, F_REF * math.cos(a * D2R), -F_REF * math.sin(a * D2R), 11 * D2R) for a in (-89.0, -91.0)]
    assert d[0] == pytest.approx(-80 * D2R, rel=1e-12)
    assert d[1] == pytest.approx(-78 * D2R, rel=1e-12)


def test_downward_force_gives_a_continuous_tilt_demand_across_the_former_cut():
    """The whole law below v_direction_full (20 m/s: beta = 1, direction step only): |f_p| =
    0.03 m g fades the step to 0.3 of it, -24 and -23.4 deg, within the 30 deg step bound, so the
    demand iota_d = 11 deg + d_delta (pitch on its reference) is -13 and -12.4 deg, and the
    pitch support is the same 10 deg bound nose down on both sides (the cut gave iota_d = -19 and
    +41 deg: 0.3 (-100) and 0.3 (258) -> +30 deg, support -10 and +10 deg)."""
    out = []
    for a in (-89.0, -91.0):
        tc = law()
        tc.reset(11 * D2R)
        f = 0.03 * F_REF
        out.append(
            tc.step(
                f * math.cos(a * D2R), -f * math.sin(a * D2R), 0.0, 0.0, 0.0, 0.0, 0.0, F_REF, 11 * D2R, 0.0, 0.0, 20.0
            )
        )
    assert out[0].iota_desired_rad == pytest.approx(-13.0 * D2R, rel=1e-9)
    assert out[1].iota_desired_rad == pytest.approx(-12.4 * D2R, rel=1e-9)
    assert [o.theta_support_rad for o in out] == pytest.approx([-10 * D2R, -10 * D2R], rel=1e-12)


@pytest.mark.parametrize("a_deg,want_deg", [(180.0, 0.0), (179.0, 1.0), (-179.0, -1.0), (120.0, 60.0)])
def test_force_opposite_the_thrust_line_gives_no_step(a_deg, want_deg):
    """f_p at a from the thrust line (30 deg): asin(sin a), i.e. the line of action: opposite the
    thrust (idle-thrust deceleration) no step, and either side of it a small one, of opposite sign."""
    tc = law()
    a = (30.0 + a_deg) * D2R
    assert f_p_step(tc, F_REF * math.cos(a), -F_REF * math.sin(a), 30 * D2R) == pytest.approx(want_deg * D2R, abs=1e-12)


@pytest.mark.parametrize("delta_deg", [0.0, 11.0, 45.0, 90.0])
def test_step_is_continuous_in_the_force_direction_all_round(delta_deg):
    """|f_p| = 1 m g turned all round in 0.5 deg steps: asin(sin a) is 1-Lipschitz in a, so no two
    neighbouring steps differ by more than the 0.5 deg the force turned (round-off 1e-9 rad)."""
    tc = law()
    a = np.radians(np.arange(-360.0, 360.01, 0.5))
    d = np.array([f_p_step(tc, F_REF * math.cos(x), -F_REF * math.sin(x), delta_deg * D2R) for x in a])
    assert np.max(np.abs(np.diff(d))) <= 0.5 * D2R + 1e-9


@pytest.mark.parametrize(
    "v,want_deg",
    [
        (-3.0, 90.0),
        (0.0, 90.0),
        (5.0, 80.0),
        (10.0, 70.0),
        (20.0, 41.5),
        (30.0, 13.0),
        (50.0, 7.0),
        (70.0, 1.0),
        (80.0, 1.0),
    ],
)
def test_schedule_is_linear_between_its_points_and_held_at_its_ends(v, want_deg):
    assert law().scheduled(v) == pytest.approx(want_deg * D2R, rel=1e-12)
