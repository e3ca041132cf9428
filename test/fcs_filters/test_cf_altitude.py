"""Altitude command filter (sec:pilotcontrol): discrete climb/sink rates, K_h = 0.5,
K_hdot = 0.2, sink reduced near the ground and when decelerating."""

import pytest

from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA
from tiltwing_fcs.command_filter.altitude import AltitudeFilter, climb_rate_command


@pytest.mark.parametrize(
    "dh, eta_hat, eta_dec, expected",
    [
        (1.0, 0.0, 0.0, 3.0),
        (0.5, 1.0, 1.0, 1.5),
        (0.0, 1.0, 1.0, 0.0),  # climb: no funnel
        (-1.0, 1.0, 1.0, -4.0),
        (-0.5, 1.0, 1.0, -2.0),
        (-1.0, 0.25, 1.0, -1.0),
        (-1.0, 1.0, 0.25, -1.0),
        (-1.0, 0.25, 0.25, -0.3),  # funnels, floor
        (-0.5, 0.0, 1.0, -0.15),
    ],
)  # on the ground
def test_climb_rate_cases(dh, eta_hat, eta_dec, expected):
    assert climb_rate_command(dh, eta_hat, eta_dec, 3.0, -4.0, 0.3) == pytest.approx(expected)


def make(h=100.0):
    a = AltitudeFilter(COMMAND_FILTER_SCHEMA.defaults())
    a.reset(h)
    return a


def test_gains_of_the_paper_on_one_step():
    a = make(100.0)
    v_z_d, vdot_z_d = a.step(1.0, 1.0, 0.0, 100.0, 100.0, 0.0, 0.1)
    assert a.h_com == pytest.approx(100.3)
    assert v_z_d == pytest.approx(-0.5 * 0.3)  # -K_h (h_com - h), climb is negative
    assert vdot_z_d == pytest.approx(-0.2 * (3.0 + 0.0))  # -K_hdot (hdot_com + v_z)
    v_z_d, vdot_z_d = a.step(0.0, 1.0, 0.0, 100.0, 100.0, -3.0, 0.1)
    assert v_z_d == pytest.approx(-0.15) and vdot_z_d == pytest.approx(-0.2 * (0.0 - 3.0))


def test_deceleration_reduces_the_sink_rate():
    a = make()
    a.step(-1.0, 1.0, -1.25, 100.0, 100.0, 0.0, 0.1)  # eta_dec = ((−1.25 + 2.5)/2.5)^2
    assert a.hdot_com == pytest.approx(-4.0 * 0.25)
    a.step(-1.0, 1.0, -2.5, 100.0, 100.0, 0.0, 0.1)  # full deceleration: touchdown floor
    assert a.hdot_com == pytest.approx(-0.3)


def test_near_ground_sink_reduced_and_h_com_not_below_terrain():
    a = make(10.0)
    a.step(-1.0, (10.0 / 30.0) ** 2, 0.0, 10.0, 10.0, 0.0, 0.1)
    assert a.hdot_com == pytest.approx(-4.0 / 9.0)
    a = make(0.0)  # on the ground, sink held
    for _ in range(100):
        v_z_d, _ = a.step(-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1)
    assert a.h_com == pytest.approx(-0.5)  # ground margin
    assert v_z_d == pytest.approx(0.25)


def test_released_holds_altitude_and_h_com_cannot_wind_up():
    a = make(50.0)
    for _ in range(100):
        v_z_d, _ = a.step(0.0, 1.0, 0.0, 50.0, 50.0, 0.0, 0.1)
    assert a.h_com == 50.0 and v_z_d == 0.0
    for _ in range(100):  # aircraft does not climb
        v_z_d, _ = a.step(1.0, 1.0, 0.0, 50.0, 50.0, 0.0, 0.1)
    assert a.h_com == pytest.approx(60.0) and v_z_d == pytest.approx(-5.0)
