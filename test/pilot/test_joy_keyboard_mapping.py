"""Joy (sensor_msgs/Joy convention) and keyboard mappings to the hand on the stick."""

import pytest

from force_feedback.hand import MODE_POSITION
from pilot_interface.joy_mapping import JOY_PARAMS, JoyMappingError, joy_to_hand
from pilot_interface.keyboard import KeyboardPilot, split_keys

DEFAULTS = {p.name: p.default for p in JOY_PARAMS}


def test_default_mapping_follows_joy_convention():
    # joy: axis 0 + = left, axis 1 + = forward, axis 2 + = twist left
    hand = joy_to_hand([0.5, 0.8, -0.3], [0, 0, 0, 0, 0], DEFAULTS)
    assert hand.hand_on and hand.mode == [MODE_POSITION] * 3
    assert hand.position == pytest.approx([0.8, -0.5, 0.3])
    assert hand.dh == 0.0


def test_heave_buttons_axis_and_release():
    p = {**DEFAULTS, "joy.button_climb": 1, "joy.button_sink": 3, "joy.axis_heave": 3, "joy.button_release": 0}
    assert joy_to_hand([0, 0, 0, 0], [0, 1, 0, 0], p).dh == 1.0
    assert joy_to_hand([0, 0, 0, 0], [0, 0, 0, 1], p).dh == -1.0
    assert joy_to_hand([0, 0, 0, 0], [0, 1, 0, 1], p).dh == 0.0  # both held: hold altitude
    assert joy_to_hand([0, 0, 0, -1.0], [0, 0, 0, 0], p).dh == -1.0  # hat down
    assert joy_to_hand([0, 0, 0, 0.3], [0, 0, 0, 0], p).dh == 0.0
    assert joy_to_hand([0, 0, 0, 0], [1, 0, 0, 0], p).hand_on is False


def test_scales_clip_and_unused_axes():
    p = {**DEFAULTS, "joy.scale_x": 2.0, "joy.axis_z": -1}
    hand = joy_to_hand([0.0, 0.7, 0.9], [0] * 5, p)
    assert hand.position == pytest.approx([1.0, 0.0, 0.0])
    assert joy_to_hand([0.0, float("nan"), 0.0], [0] * 5, DEFAULTS).position[0] == 0.0


def test_missing_axis_or_button_names_the_parameter():
    with pytest.raises(JoyMappingError, match="joy.axis_z = 2, but the Joy message has only 2 axes"):
        joy_to_hand([0.0, 0.0], [0] * 5, DEFAULTS)
    with pytest.raises(JoyMappingError, match="joy.button_climb = 4"):
        joy_to_hand([0.0, 0.0, 0.0], [0, 0, 0], DEFAULTS)


def test_keyboard_steps_heave_and_hand_toggle():
    k = KeyboardPilot(step=0.25)
    assert k.press_all("ww\x1b[A" + "d" + "q")  # every key of a chunk counts
    assert k.position == [0.75, 0.25, -0.25]
    for key in "wwww":
        k.press(key)
    assert k.position[0] == 1.0  # clipped at the stop
    k.press("r")
    assert k.hand().dh == 1.0
    k.press(" ")
    k.press("h")
    hand = k.hand()
    assert hand.position == [0.0, 0.0, 0.0] and hand.hand_on is False and hand.dh == 1.0
    assert not k.press("x")
    assert split_keys("a\x1b[Db") == ["a", "\x1b[D", "b"]
