"""The compiled virtual-stick step (stick_kernels.stick_axes) against its interpreted code and the
closed form of the released stick.

Random states, cues (NaN zero points and resistances outside [0, 1] included) and hands (off,
force, held) over the three axes. Compiled against interpreted: tolerance 1e-12 relative plus
1e-12 absolute, because both run the same IEEE operations in the same order (numba compiles
without fastmath and both call the platform's libm), so any difference is a wrong translation,
not round-off; a libm that rounds cos/exp differently from the one the interpreter uses moves the
last bits only.
"""

from __future__ import annotations

import math
from dataclasses import astuple

import numpy as np
import pytest

from force_feedback.cue_laws import cue, cue_params
from force_feedback.stick_kernels import cue_xy, propagate, stick_axes, stiffness_law


def _py(f):
    """The interpreted function behind a kernel (the kernel itself under NUMBA_DISABLE_JIT=1)."""
    return getattr(f, "py_func", f)


TOL = dict(rtol=1e-12, atol=1e-12)
STICK = (0.2, 40.0, 0.25, 0.7, 2000.0, 2.0 * 0.7 * math.sqrt(2000.0 * 0.2))  # m, k_max, r_0, zeta, k_g, c_g


def _draw(rng):
    x = rng.uniform(-1.0, 1.0, 3).tolist()
    v = rng.uniform(-5.0, 5.0, 3).tolist()
    d0 = rng.uniform(-1.3, 1.3, 3).tolist()
    r = rng.uniform(-0.2, 1.2, 3).tolist()
    if rng.random() < 0.2:
        d0[int(rng.integers(3))] = math.nan
    if rng.random() < 0.1:
        r[int(rng.integers(3))] = math.nan
    hand_on = bool(rng.random() < 0.7)
    held = [hand_on and bool(rng.random() < 0.5) for _ in range(3)]
    h = [
        float(rng.uniform(-1.2, 1.2)) if held[i] else float(rng.uniform(-30.0, 30.0)) if hand_on else 0.0
        for i in range(3)
    ]
    dt = float(rng.choice([0.0, 0.001, 0.01, 0.05]))
    return (*x, *v, *d0, *r, hand_on, *held, *h, dt, *STICK)


def test_compiled_stick_step_matches_interpreted_code():
    rng = np.random.default_rng(11)
    for _ in range(2000):
        args = _draw(rng)
        np.testing.assert_allclose(stick_axes(*args), _py(stick_axes)(*args), **TOL)


def test_released_stick_follows_the_damped_oscillator():
    """Hand off, zero point 0.5, R = 0 on x: the deflection after t is the closed-form step
    response of m x'' + c x' + k x = k d0 from rest (underdamped, zeta = 0.7); tolerance 1e-12:
    the kernel is that closed form, evaluated once."""
    m, k_max, r0, zeta, k_g, c_g = STICK
    k = k_max * r0
    wn, c = math.sqrt(k / m), 2.0 * zeta * math.sqrt(k * m)
    wd = wn * math.sqrt(1.0 - zeta**2)
    t = 0.05
    out = stick_axes(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, False, False, False, False,
                     0.0, 0.0, 0.0, t, *STICK)  # fmt: skip
    expected = 0.5 * (1.0 - math.exp(-zeta * wn * t) * (math.cos(wd * t) + zeta * wn / wd * math.sin(wd * t)))
    assert out[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert out[1:3] == (0.0, 0.0) and out[6:] == (0.0, 0.0, 0.0)  # still axes, no felt force
    assert c == pytest.approx(2.0 * zeta * wn * m)


def test_propagate_and_stiffness_compiled_match_interpreted():
    rng = np.random.default_rng(12)
    for _ in range(500):
        a = (*rng.uniform(-1, 1, 2), rng.uniform(0.01, 1), rng.uniform(0, 50), rng.uniform(0.1, 3000),
             rng.uniform(-100, 100), rng.uniform(0, 0.1))  # fmt: skip
        a = tuple(float(x) for x in a)
        np.testing.assert_allclose(propagate(*a), _py(propagate)(*a), **TOL)
        r = float(rng.uniform(-0.5, 1.5))
        assert stiffness_law(r, 40.0, 0.25) == pytest.approx(_py(stiffness_law)(r, 40.0, 0.25), rel=1e-15)
    assert stiffness_law(math.nan, 40.0, 0.25) == 40.0  # NaN resistance: full stiffness


def test_critically_damped_axis_takes_the_series_branch_and_matches():
    """zeta = 1: the oscillator's w2 = k/m - sigma^2 is round-off, |w2 t^2| <= 1e-8, and _cs takes
    its series; the compiled step must still match the interpreted one (tolerance as above)."""
    from force_feedback.stick_kernels import _cs

    m, k_max, r0, _, k_g, c_g = STICK
    for r in (0.0, 0.3, 1.0):
        k = k_max * (r0 + (1.0 - r0) * r)
        sigma = 0.5 * (2.0 * math.sqrt(k * m)) / m
        w2 = k / m - sigma * sigma
        assert abs(w2 * 0.01**2) <= 1e-8
        np.testing.assert_allclose(_cs(w2, 0.01), (1.0 - 0.5 * w2 * 1e-4, 0.01 - w2 * 0.01**3 / 6.0), **TOL)
        args = (0.3, -0.2, 0.0, 1.0, 0.0, 0.0, -0.5, 0.0, 0.0, r, r, r, False, False, False, False, 0.0, 0.0, 0.0,
                0.01, m, k_max, r0, 1.0, k_g, c_g)  # fmt: skip
        np.testing.assert_allclose(stick_axes(*args), _py(stick_axes)(*args), **TOL)


def test_compiled_cue_is_the_cue_law():
    """stick_kernels.cue_xy against cue_laws.cue over speeds across every band edge, bank angles
    beyond phi_lim, accelerations around the sign dead band, NaN inputs and both lateral zero-point
    directions, and against its own interpreted code. Tolerance 1e-12 (as above: the same
    operations)."""
    rng = np.random.default_rng(13)
    for direction in ("with_roll", "against_roll"):
        p = cue_params({"cue.lat_zero_point_direction": direction})
        for _ in range(3000):
            v = float(rng.uniform(-5.0, 50.0))
            phi = float(rng.uniform(-1.0, 1.0))
            a = float(rng.choice([0.0, 0.04, -0.06, rng.normal(0.0, 1.0)]))
            if rng.random() < 0.05:
                v = math.nan
            if rng.random() < 0.05:
                phi = math.nan
            d0, r = cue(v, phi, a, p)
            d0x, d0y, rx, ry = cue_xy(v, phi, a, *astuple(p))
            np.testing.assert_allclose([d0x, d0y, 0.0, rx, ry, 0.0], [*d0, *r], **TOL)
            np.testing.assert_allclose(_py(cue_xy)(v, phi, a, *astuple(p)), (d0x, d0y, rx, ry), **TOL)
