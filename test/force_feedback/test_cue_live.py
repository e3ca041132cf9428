"""Cue-law parameters set while the stick runs (ActiveStick.set_cue): the next cue follows the new
law, and a set that breaks a relation of the law (phi_lim < phi_max) leaves the old one."""

import math

import pytest

from force_feedback.active_stick import ActiveStick
from tiltwing_common.params import ParamError


def test_roll_limit_set_live_moves_the_lateral_resistance():
    stick = ActiveStick()
    phi = math.radians(6.0)
    _, r = stick.cue(20.0, phi, 0.0)
    assert r[1] == pytest.approx(6.0 / 15.0)  # R_y = |phi| / phi_lim, phi_lim 15 deg
    stick.set_cue({"cue.phi_lim_deg": 12.0})
    _, r = stick.cue(20.0, phi, 0.0)
    assert r[1] == pytest.approx(6.0 / 12.0)
    with pytest.raises(ParamError, match="phi_lim"):
        stick.set_cue({"cue.phi_max_deg": 10.0})  # below phi_lim: refused
    assert stick.cue_params.phi_max_rad == pytest.approx(math.radians(45.0))
    with pytest.raises(ValueError, match="stick"):
        stick.set_cue({"stick.mass": 1.0})
