"""InceptorGuard: the node's bad-input rules (NaN/inf released and counted, out of range
clipped with a reason, stale released)."""

import math

import numpy as np
import pytest

from tiltwing_fcs.command_filter import InceptorGuard
from tiltwing_fcs.command_filter.guard import CLIPPED, NONFINITE, STALE


def test_valid_sample_passes():
    g = InceptorGuard(0.5)
    assert g.accept([0.1, -0.2, 0.3, 1.0], True, 10.0) == ("", "")
    r = g.evaluate(10.2)
    assert not r.released and r.stick == pytest.approx([0.1, -0.2, 0.3, 1.0])


def test_no_sample_yet_is_released():
    r = InceptorGuard(0.5).evaluate(0.0)
    assert r.released and "no inceptor" in r.reason and np.all(r.stick == 0.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_counts_as_released_and_is_counted(bad):
    g = InceptorGuard(0.5)
    g.accept([0.5, 0.5, 0.0, 0.0], True, 1.0)
    kind, warning = g.accept([0.5, bad, 0.0, 0.0], True, 1.1)
    assert kind == NONFINITE and "dy=" in warning and "released" in warning
    r = g.evaluate(1.2)
    assert r.released and np.all(r.stick == 0.0) and g.n_nonfinite == 1
    g.accept([bad] * 4, True, 1.3)
    assert g.n_nonfinite == 2
    assert g.accept([0.2, 0.0, 0.0, 0.0], True, 1.4) == ("", "")  # recovers with the next valid one
    assert not g.evaluate(1.4).released


def test_out_of_range_is_clipped_with_a_reason():
    g = InceptorGuard(0.5)
    kind, warning = g.accept([1.5, -3.0, 0.2, 1.0], True, 0.0)
    assert (
        kind == CLIPPED and "dx=1.5" in warning and "dy=-3" in warning and "dz" not in warning and "clipped" in warning
    )
    r = g.evaluate(0.0)
    assert not r.released and r.stick == pytest.approx([1.0, -1.0, 0.2, 1.0]) and g.n_clipped == 1


def test_stale_boundary_and_count():
    g = InceptorGuard(0.5)
    g.accept([0.3, 0.0, 0.0, 0.0], True, 2.0)
    assert not g.evaluate(2.5).released  # exactly the timeout: still valid
    r = g.evaluate(2.5001)
    assert r.released and r.kind == STALE and "stale" in r.reason and np.all(r.stick == 0.0)
    g.evaluate(3.0)
    assert g.n_stale == 1  # one stale episode
    g.accept([0.3, 0.0, 0.0, 0.0], True, 3.1)
    assert not g.evaluate(3.2).released


def test_hand_off_uses_the_stick_at_its_zero_point():
    """An active stick with the hand off rests at delta_0; that deflection is the input (case 2c)."""
    g = InceptorGuard(0.5)
    g.accept([0.4, 0.0, 0.0, -1.0], False, 0.0)
    r = g.evaluate(0.1)
    assert not r.released and r.kind == "" and r.stick == pytest.approx([0.4, 0.0, 0.0, -1.0])
