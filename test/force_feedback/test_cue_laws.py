"""Cue laws of the Force-Feedback subsection (sec:pilotcontrol) against hand-worked values.

Parameters used for the hand calculations: V_h/t = 10, V_t/c = 37, Delta V_ffb = 5 m/s,
phi_lim = 15 deg, phi_max = 45 deg (the CUE_SCHEMA defaults, restated here on purpose), and the
capture margin Delta V_cap = 0 (the paper's printed law) unless a test says otherwise.
"""

import math

import pytest

from force_feedback.cue_laws import CUE_SCHEMA, CueParams, cue, cue_params
from tiltwing_common.params import ParamError

P = {
    "cue.v_ht_mps": 10.0,
    "cue.v_tc_mps": 37.0,
    "cue.dv_ffb_mps": 5.0,
    "cue.phi_lim_deg": 15.0,
    "cue.phi_max_deg": 45.0,
    "cue.accel_sign_deadband_mps2": 0.05,
    "cue.capture_margin_mps": 0.0,
}
D = math.radians
EPS = 1e-7


def lat(v, phi_deg):
    d0, r = cue(v, D(phi_deg), 0.0, P)
    return d0[1], r[1]


def lon(v, a):
    d0, r = cue(v, 0.0, a, P)
    return d0[0], r[0]


@pytest.mark.parametrize(
    "v, phi_deg, d0, r",
    [
        (20.0, 30.0, 0.5, 1.0),  # (30 - 15) / (45 - 15)
        (20.0, -30.0, -0.5, 1.0),  # mirror image of a left bank
        (20.0, 10.0, 0.0, 10.0 / 15.0),  # inside phi_lim: centred, resistance grows with |phi|
        (20.0, -10.0, 0.0, 10.0 / 15.0),
        (20.0, 15.0, 0.0, 1.0),  # at phi_lim: second case not yet active, R reaches 1
        (20.0, 16.5, 0.05, 1.0),  # just beyond phi_lim
        (20.0, 14.0, 0.0, 14.0 / 15.0),  # just inside phi_lim
        (20.0, 45.0, 1.0, 1.0),  # at phi_max: full deflection
        (20.0, 60.0, 1.0, 1.0),  # beyond phi_max: clipped to the stick range
        (10.0, 30.0, 0.0, 1.0),  # v = V_h/t is not above V_h/t: no zero-point shift in hover
        (10.5, 30.0, 0.5, 1.0),  # just above V_h/t
        (0.0, 0.0, 0.0, 0.0),
    ],
)
def test_lateral_hand_worked(v, phi_deg, d0, r):
    got = lat(v, phi_deg)
    assert got == pytest.approx((d0, r), abs=1e-12)


@pytest.mark.parametrize(
    "v, a, d0, r",
    [
        (4.0, 1.0, 0.0, 0.0),  # below V_h/t - dV: nothing
        (5.0, 1.0, 0.0, 0.0),  # at V_h/t - dV: R ramp starts at 0
        (7.0, 1.0, 0.0, 0.4),  # R = 1 + (7 - 10)/5
        (9.9, 1.0, 0.0, 0.98),
        (10.0, 1.0, 0.0, 1.0),  # at V_h/t: zero-point ramp starts at 0, R = 1
        (12.0, 1.0, 0.4, 1.0),  # (12 - 10)/5
        (12.0, -1.0, -0.4, 1.0),  # decelerating: pulled back
        (14.9, 2.0, 0.98, 1.0),
        (15.0, 1.0, 1.0, 1.0),  # V_h/t + dV
        (20.0, 1.0, 1.0, 1.0),
        (32.0, 1.0, 1.0, 1.0),  # V_t/c - dV
        (34.0, 1.0, 0.6, 0.6),  # (37 - 34)/5 for both
        (34.0, -3.0, -0.6, 0.6),
        (37.0, 1.0, 0.0, 0.0),  # V_t/c
        (45.0, 1.0, 0.0, 0.0),  # cruise: free stick
        (20.0, 0.0, 0.0, 1.0),  # sign(0) = 0
        (20.0, 0.04, 0.0, 1.0),  # inside the sign dead band
        (20.0, -0.06, -1.0, 1.0),  # just outside it
    ],
)
def test_longitudinal_hand_worked(v, a, d0, r):
    assert lon(v, a) == pytest.approx((d0, r), abs=1e-12)


@pytest.mark.parametrize(
    "v, a, d0, r",
    [
        (8.0, -1.0, 0.0, 0.6),  # below V_h/t - Delta V_cap = 8.5: no zero point; R = 1 + (8 - 10)/5 as the paper
        (9.0, 1.0, 0.1, 0.8),  # (9 - 8.5)/5
        (10.0, -1.0, -0.3, 1.0),  # at V_h/t the released stick still sits beyond the 0.1 dead zone
        (13.5, 1.0, 1.0, 1.0),  # plateau from 8.5 + 5
        (33.5, -1.0, -1.0, 0.7),  # plateau up to 38.5 - 5; R ramps on the paper's interval
        (37.0, 1.0, 0.3, 0.0),  # (38.5 - 37)/5: pushed on into cruise
        (38.5, -1.0, 0.0, 0.0),  # V_t/c + Delta V_cap
    ],
)
def test_capture_margin_widens_the_zero_point_band(v, a, d0, r):
    d, res = cue(v, 0.0, a, {**P, "cue.capture_margin_mps": 1.5})
    assert (d[0], res[0]) == pytest.approx((d0, r), abs=1e-12)


def test_default_capture_margin_keeps_the_zero_point_beyond_the_dead_zone_at_the_band_ends():
    """With the schema default, the decelerating zero point at V_h/t and the accelerating one at
    V_t/c lie beyond the command filter's stick dead zone (0.1, params/command_filter.yaml) with
    margin: the conditioned stick still commands the transition to go on there."""
    p = cue_params({})
    dead_zone = 0.1
    assert -cue(p.v_ht_mps, 0.0, -1.0, p)[0][0] > 2 * dead_zone
    assert cue(p.v_tc_mps, 0.0, 1.0, p)[0][0] > 2 * dead_zone


@pytest.mark.parametrize("boundary", [10.0, 15.0, 32.0, 37.0, 5.0])
@pytest.mark.parametrize("a", [1.0, -1.0])
def test_longitudinal_continuous_across_boundaries(boundary, a):
    below, above = lon(boundary - EPS, a), lon(boundary + EPS, a)
    at = lon(boundary, a)
    for i in range(2):
        assert abs(below[i] - above[i]) < 10 * EPS / 5.0 + 1e-12
        assert abs(at[i] - below[i]) < 10 * EPS / 5.0 + 1e-12


@pytest.mark.parametrize("phi_deg", [15.0, -15.0, 45.0, -45.0])
def test_lateral_continuous_across_phi_lim_and_phi_max(phi_deg):
    e = 1e-7
    below, above = lat(20.0, phi_deg - e), lat(20.0, phi_deg + e)
    assert below == pytest.approx(above, abs=1e-6)


def test_lateral_zero_point_switches_on_above_v_ht_only():
    # below and at V_h/t the zero point stays centred whatever the roll, above it follows phi
    assert lat(9.0, 40.0)[0] == 0.0
    assert lat(10.0 + 1e-9, 40.0)[0] == pytest.approx(25.0 / 30.0)
    # resistance is not gated by speed
    assert lat(0.0, 7.5)[1] == pytest.approx(0.5)


def test_lateral_is_odd_in_phi_and_ranges_hold():
    for v in (0.0, 12.0, 50.0):
        for phi in range(-80, 81, 7):
            d0, r = lat(v, phi)
            d0m, rm = lat(v, -phi)
            assert d0 == pytest.approx(-d0m) and r == pytest.approx(rm)
            assert -1.0 <= d0 <= 1.0 and 0.0 <= r <= 1.0


def test_against_roll_option_flips_the_lateral_zero_point():
    d0, _ = cue(20.0, D(30.0), 0.0, {**P, "cue.lat_zero_point_direction": "against_roll"})
    assert d0[1] == pytest.approx(-0.5)


def test_yaw_axis_has_no_cue_and_nan_inputs_are_neutral():
    d0, r = cue(20.0, D(30.0), 1.0, P)
    assert d0[2] == 0.0 and r[2] == 0.0
    d0, r = cue(float("nan"), D(30.0), 1.0, P)
    assert d0 == [0.0, 0.0, 0.0]
    d0, r = cue(20.0, float("nan"), float("nan"), P)
    assert d0 == [0.0, 0.0, 0.0] and r[1] == 1.0


def test_invalid_parameters_are_rejected_with_names():
    with pytest.raises(ParamError, match="phi_lim"):
        cue_params({"cue.phi_lim_deg": 50.0, "cue.phi_max_deg": 45.0})
    with pytest.raises(ParamError, match="Delta V_ffb"):
        cue_params({"cue.dv_ffb_mps": 20.0})
    with pytest.raises(ParamError, match="cue.base_resistance"):
        cue_params({"cue.base_resistance": 1.5})
    assert isinstance(cue_params(CUE_SCHEMA.defaults()), CueParams)
