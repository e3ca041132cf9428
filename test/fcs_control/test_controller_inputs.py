"""The controller's input check (controller._three): 3 finite numbers from a float64 array (the
fast path), another dtype or a sequence; anything else is a ValueError naming the field."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tiltwing_fcs.controller import _three


@pytest.mark.parametrize(
    "value",
    [np.array([1.0, -2.0, 3.5]), np.array([1, -2, 3], dtype=np.int32), np.float32([1.0, -2.0, 3.5]), [1, -2.0, 3.5]],
)
def test_three_finite_numbers_become_float_tuples(value):
    t = _three(SimpleNamespace(v=value), "v", "X")
    assert t == tuple(float(x) for x in np.asarray(value, float))
    assert all(type(x) is float for x in t)


@pytest.mark.parametrize(
    "value",
    [
        np.array([1.0, np.nan, 0.0]),
        np.array([np.inf, 0.0, 0.0]),
        np.zeros(4),
        np.zeros((3, 1)),
        np.zeros((1, 3)),
        np.float64(1.0),
        [1.0, 2.0],
        None,
        ["a", 1.0, 2.0],
    ],
)
def test_three_rejects_what_is_not_three_finite_numbers(value):
    with pytest.raises(ValueError, match=r"(?s)X\.v = .* is not 3 finite numbers"):
        _three(SimpleNamespace(v=value), "v", "X")
