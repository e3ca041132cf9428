"""Translational rate command eq:trc_filter and its inversion to phi_c, theta_c."""

import math

import pytest

from tiltwing_fcs.command_filter.trc import G, TrcFilter, trc_inversion


def test_one_step_by_hand():
    f = TrcFilter(k_p=1.0, k_i=0.1, k_ff=1.0, tau_s=0.5, a_max=5.0)
    f.reset([0.0])
    a = f.step([1.0], [0.0], 0.1)
    ff = 1.0 * (1.0 - 0.0) / 0.5  # K_FF s/(K_TRC s + 1) v_d at the start
    v_f = 1.0 - math.exp(-0.1 / 0.5)  # first-order reference model after 0.1 s
    assert f.v_f[0] == pytest.approx(v_f)
    assert a[0] == pytest.approx(1.0 * v_f + 0.1 * v_f * 0.1 + ff)


def test_feedback_weight_zero_leaves_the_feed_forward_only_and_freezes_the_integral():
    f = TrcFilter(1.0, 0.1, 1.0, 0.5, 5.0)
    f.reset([0.0])
    a = f.step([1.0], [3.0], 0.1, w_fb=0.0)
    assert a[0] == pytest.approx(2.0) and f.integ[0] == 0.0


def test_tracks_a_constant_velocity_without_residual_command():
    f = TrcFilter(1.0, 0.1, 1.0, 0.5, 5.0)
    f.reset([2.0])
    for _ in range(100):
        a = f.step([2.0], [2.0], 0.01)
    assert a[0] == pytest.approx(0.0, abs=1e-12)


def test_integral_is_limited():
    f = TrcFilter(0.0, 0.1, 0.0, 0.5, 5.0)
    f.reset([0.0])
    for _ in range(10000):
        a = f.step([0.0], [-10.0], 0.1)
    assert a[0] == pytest.approx(5.0)


def test_inversion_roll():
    phi_c, _ = trc_inversion([0.0, G / 2, 0.0], 0.0, math.pi / 2 - 1e-3)
    assert phi_c == pytest.approx(math.radians(30.0))
    phi_c, _ = trc_inversion([0.0, 1.0, G - 2.0], 0.0, 1.0)  # g - vdot_z = 2
    assert phi_c == pytest.approx(math.asin(0.5))


@pytest.mark.parametrize(
    "a_x, a_z, tilt_deg, theta_expected",
    [
        (1.0, 0.0, 45.0, math.atan((1.0 - G) / (1.0 - G))),  # cos(0) tan(45) = 1: 45 deg
        (1.0, 0.0, 0.0, math.atan(-G / 1.0)),  # wings flat: (a_z - g)/a_x
        (2.0, 1.0, 60.0, math.atan((2.0 * math.sqrt(3) + 1.0 - G) / (2.0 + (1.0 - G) * math.sqrt(3)))),
    ],
)
def test_inversion_pitch(a_x, a_z, tilt_deg, theta_expected):
    _, theta_c = trc_inversion([a_x, 0.0, a_z], 0.0, math.radians(tilt_deg))
    assert theta_c == pytest.approx(theta_expected)


def test_inversion_pitch_in_hover_is_nose_down_for_forward_acceleration():
    # tilt -> 90 deg: theta_c -> arctan(a_x / (a_z - g)) = -arctan(a_x / g)
    _, theta_c = trc_inversion([G * math.tan(0.1), 0.0, 0.0], 0.0, math.pi / 2 - 1e-9)
    assert theta_c == pytest.approx(-0.1, abs=1e-6)
