"""Cue -> evdev FF_SPRING / FF_DAMPER parameters (pure functions), the upload limiter, and the
clear failure when no force-feedback joystick exists (no such device on the test machines)."""

import os

import pytest
from evdev import ecodes

from force_feedback.evdev_bridge import (
    EVDEV_PARAMS,
    NoDeviceError,
    UploadLimiter,
    condition_params,
    damper_conditions,
    find_joystick,
    make_effect,
    normalise_axis,
    spring_conditions,
)

P = {p.name: p.default for p in EVDEV_PARAMS}


def test_condition_from_zero_point_and_resistance():
    # base 0.25, R = 0.5 -> stiffness fraction 0.625 of the device maximum
    c = condition_params(0.5, 0.5, 0.25, 1.0, 1.0, 1.0)
    assert c["center"] == round(0.5 * 32767)
    assert c["left_coeff"] == c["right_coeff"] == round(0.625 * 32767)
    assert c["left_saturation"] == c["right_saturation"] == 65535 and c["deadband"] == 0
    c = condition_params(-1.0, 0.0, 0.25, -1.0, 0.5, 0.5)
    assert c["center"] == 32767  # sign flips the device direction
    assert c["left_coeff"] == round(0.25 * 0.5 * 32767) and c["left_saturation"] == round(0.5 * 65535)
    c = condition_params(float("nan"), 7.0, 0.25, 1.0, 1.0, 1.0)
    assert c["center"] == 0 and c["left_coeff"] == 32767  # NaN zero point centred, R clipped to 1


def test_spring_axes_follow_the_device_mapping():
    # defaults: stick x on ABS_Y (sign -1: pulled back is +), stick y on ABS_X
    conds = spring_conditions([0.4, -0.2, 0.9], [1.0, 0.0, 1.0], 0.25, P)
    assert conds[0]["center"] == round(-0.2 * 32767) and conds[0]["left_coeff"] == round(0.25 * 32767)
    assert conds[1]["center"] == round(-0.4 * 32767) and conds[1]["left_coeff"] == 32767
    swapped = spring_conditions(
        [0.4, -0.2, 0.0], [0.0] * 3, 0.25, {**P, "evdev.axis_x": "ABS_X", "evdev.sign_x": 1.0, "evdev.axis_y": "none"}
    )
    assert swapped[0]["center"] == round(0.4 * 32767) and swapped[1]["center"] == 0


def test_effect_struct_carries_the_conditions():
    conds = spring_conditions([0.4, -0.2, 0.0], [1.0, 0.5, 0.0], 0.25, P)
    eff = make_effect(ecodes.FF_SPRING, conds)
    assert eff.type == ecodes.FF_SPRING and eff.id == -1
    for k in range(2):
        got = eff.u.ff_condition_effect[k]
        assert (got.center, got.left_coeff, got.right_saturation) == (
            conds[k]["center"],
            conds[k]["left_coeff"],
            conds[k]["right_saturation"],
        )
    damper = make_effect(ecodes.FF_DAMPER, damper_conditions(P), effect_id=3)
    assert damper.id == 3 and damper.u.ff_condition_effect[1].right_coeff == round(0.2 * 32767)


def test_upload_limiter_bounds_the_rate_and_skips_small_changes():
    lim = UploadLimiter(min_interval_s=0.1, tolerance=0.01)
    c = lambda d0: spring_conditions([d0, 0.0, 0.0], [1.0] * 3, 0.25, P)
    assert lim.due(0.0, c(0.0))  # first upload always
    assert not lim.due(0.5, c(0.005))  # change below tolerance: never uploaded
    lim = UploadLimiter(min_interval_s=0.1, tolerance=0.01)
    assert lim.due(0.0, c(0.0))
    assert not lim.due(0.05, c(0.5))  # within the interval: held back
    assert lim.due(0.1, c(0.5))  # pending change goes out once the interval passed
    assert not lim.due(0.3, c(0.5))  # nothing new
    uploads = sum(lim.due(0.3 + 0.001 * i, c(0.5 + 0.01 * (i % 2 * 2 - 1) * 3)) for i in range(1000))
    assert uploads <= 1000 * 0.001 / 0.1 + 1  # a changing cue is uploaded at most every 0.1 s


def test_normalise_axis():
    assert normalise_axis(0, 0, 1023) == -1.0 and normalise_axis(1023, 0, 1023) == 1.0
    assert normalise_axis(-32768, -32768, 32767, sign=-1.0) == 1.0
    assert normalise_axis(5, 5, 5) == 0.0


def test_no_device_fails_with_a_clear_message(tmp_path):
    with pytest.raises(NoDeviceError, match="no force-feedback joystick"):
        find_joystick("" if not os.path.isdir("/dev/input") else str(tmp_path / "event99"))
    with pytest.raises(NoDeviceError, match="event99"):
        find_joystick(str(tmp_path / "event99"), require_ff=False)
