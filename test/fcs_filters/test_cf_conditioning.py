"""Stick conditioning (sec:pilotcontrol): dead zone +-0.1, rescale 1/0.9, low-pass 1/(0.1 s + 1)."""

import math

import numpy as np
import pytest

from tiltwing_fcs.command_filter.conditioning import StickConditioner, dead_zone


@pytest.mark.parametrize(
    "raw, expected",
    [
        (0.0, 0.0),
        (0.05, 0.0),
        (0.1, 0.0),
        (-0.1, 0.0),  # inside and on the dead-zone edge
        (0.55, 0.5),
        (-0.325, -0.25),
        (1.0, 1.0),
        (-1.0, -1.0),  # (|d| - 0.1) / 0.9
        (0.19, 0.1),
    ],
)
def test_dead_zone_and_rescale(raw, expected):
    assert float(dead_zone(raw, 0.1)) == pytest.approx(expected, abs=1e-12)


def test_low_pass_step_response_is_first_order_with_0p1_s():
    c = StickConditioner(0.1, 0.1)
    y1 = c.step([1.0, 0.55, 0.0, -1.0], 0.01)
    a = 1.0 - math.exp(-0.1)  # one step of 0.01 s, tau 0.1 s
    assert y1 == pytest.approx([a, 0.5 * a, 0.0, -a])
    for _ in range(9):
        y = c.step([1.0, 0.55, 0.0, -1.0], 0.01)
    assert y[0] == pytest.approx(1.0 - math.exp(-1.0))  # after one time constant: 63.2 %
    for _ in range(200):
        y = c.step([1.0, 0.55, 0.0, -1.0], 0.01)
    assert y == pytest.approx([1.0, 0.5, 0.0, -1.0], abs=1e-6)


def test_out_of_range_raw_input_is_clipped_before_the_dead_zone():
    c = StickConditioner(0.1, 0.0)
    assert c.step([3.0, -7.0, 0.0, 1.5], 0.01) == pytest.approx([1.0, -1.0, 0.0, 1.0])


def test_reset_returns_the_filter_to_the_centred_stick():
    c = StickConditioner(0.1, 0.1)
    c.step(np.ones(4), 0.05)
    c.reset()
    assert np.all(c.y == 0.0)
