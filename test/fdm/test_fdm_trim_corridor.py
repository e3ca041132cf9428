"""The transition corridor (tiltwing_fdm.trim.trim_corridor): level trims from hover to V_max by
continuation in speed, continuous in tilt and in cruise (tilt <= 12 deg) from V_t/c = 37 m/s on."""

import math

import numpy as np
import pytest
from tiltwing_model.limits import within_limits

from tiltwing_common.frames import rotation_nb_matrix
from tiltwing_common.phases import PhaseBoundaries
from tiltwing_fdm.model import forces_moments
from tiltwing_fdm.trim import TILT_SLOPE_MAX_RADPMPS, _solve, trim_corridor
from tiltwing_fdm.vehicle import load_vehicle

D2R = math.pi / 180.0
DV = 0.5  # m/s, the continuation step


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


@pytest.fixture(scope="module")
def branch(veh):
    return trim_corridor(veh, 70.0, DV)


def test_corridor_reaches_v_max_in_trims_within_limits(veh, branch):
    """Every point is an equilibrium (body loads with gravity below 1 N and 1 N m: the trim's
    tolerance is 1e-3 m g = 7.4 N, reached far below it) within the actuator limits."""
    v = np.array([r.v_mps for r in branch])
    assert v[0] == 0.0 and v[-1] == pytest.approx(70.0)
    assert np.allclose(np.diff(v), DV)
    for r in branch:
        assert r.ok and np.all(within_limits(r.u, veh))
        x = r.state()
        f, m = forces_moments(x, r.u, veh)
        f = f + rotation_nb_matrix(x[3:6]).T @ [0.0, 0.0, veh.mass_kg * veh.g_mps2]
        assert np.all(np.abs(f) < 1.0) and np.all(np.abs(m) < 1.0)


def test_corridor_tilt_is_continuous_with_a_bounded_step(branch):
    """Neighbouring trims differ in tilt by at most 10 deg per m/s: with the tilt's 30 deg/s
    (tab:Vars) the corridor is followed while the speed changes at up to 3 m/s^2, above the mean
    deceleration through 30-40 m/s of the paper mission and of full aft stick (2.4 and 2.3 m/s^2);
    faster changes leave a lag that the pitch support covers (next test)."""
    tilt = np.array([r.u[8] for r in branch])
    assert TILT_SLOPE_MAX_RADPMPS == pytest.approx(10 * D2R)
    assert np.max(np.abs(np.diff(tilt))) <= 10 * D2R * DV + 1e-9


def test_tilt_at_full_stick_acceleration_lags_the_corridor_by_less_than_the_pitch_support(branch):
    """At the full-stick 5 m/s^2 the tilt, at its 30 deg/s limit, covers 6 deg per m/s; over any
    speed interval [v_i, v_j] it lags the corridor by |delta_j - delta_i| - 6 (v_j - v_i), which
    stays within the 10 deg the pitch support takes over (fig:pitch, tilt.pitch_support_max_rad)."""
    v = np.array([r.v_mps for r in branch])
    tilt = np.degrees([r.u[8] for r in branch])
    lag = np.abs(tilt[None, :] - tilt[:, None]) - 6.0 * np.abs(v[None, :] - v[:, None])
    assert np.max(lag) <= 10.0


def test_corridor_is_in_cruise_from_v_tc_on(branch):
    """sec:config: cruise is v^C_x >= V_t/c = 37 m/s with the tilt within 12 deg."""
    b = PhaseBoundaries()
    for r in branch:
        if r.v_mps >= b.v_tc_mps - 1e-9:
            assert r.u[8] <= b.tilt_cruise_max_rad + 1e-12
    at_vtc = [r for r in branch if abs(r.v_mps - b.v_tc_mps) < 1e-9]
    assert len(at_vtc) == 1 and at_vtc[0].u[8] <= 12 * D2R + 1e-12


def _level_trim_at_tilt(veh, v_mps, tilt_deg):
    return _solve(veh, v_mps, 0.0, 100.0, tilt_fixed=tilt_deg * D2R)


def test_level_trim_has_a_gap_of_tilts_at_30_mps_which_the_corridor_avoids(veh, branch):
    """At 30 m/s level trim exists wing-borne (14 deg, sum T/W about 0.12) and thrust-borne
    (34 deg, about 0.6), but not at 24 deg: the stalled wing neither lifts enough nor drags
    enough for the thrust that would carry the rest (the residual is a sink and forward force
    of hundreds of N with the elevons at their limit). The corridor stays thrust-borne there."""
    w = veh.mass_kg * veh.g_mps2
    lo = _level_trim_at_tilt(veh, 30.0, 14.0)
    hi = _level_trim_at_tilt(veh, 30.0, 34.0)
    gap = _level_trim_at_tilt(veh, 30.0, 24.0)
    assert lo.ok and lo.u[:8].sum() < 0.2 * w
    assert hi.ok and hi.u[:8].sum() > 0.5 * w
    assert not gap.ok and gap.residual > 0.01 * w
    at30 = [r for r in branch if abs(r.v_mps - 30.0) < 1e-9][0]
    assert at30.u[8] > 30 * D2R and at30.u[:8].sum() > 0.5 * w


def test_corridor_rejects_bad_arguments(veh):
    with pytest.raises(ValueError):
        trim_corridor(veh, 70.0, 0.0)
    with pytest.raises(ValueError):
        trim_corridor(veh, float("nan"))


def test_corridor_ends_where_no_continuous_trim_is_left(veh):
    """At 6 deg per m/s (what the tilt's 30 deg/s covers at the full-stick 5 m/s^2) the cruise
    line 12 + 6 (37 - V) deg is 21 deg at 35.5 m/s, inside the gap between the bands (21-22 deg
    there), and the thrust-borne band ends above it: the continuation stops at 35 m/s instead of
    jumping. That is why the corridor's slope bound is 10 deg per m/s with pitch support."""
    b = trim_corridor(veh, 40.0, DV, tilt_slope_max_radpmps=6 * D2R)
    assert b[-1].v_mps == pytest.approx(35.0)
    tilt = np.array([r.u[8] for r in b])
    assert np.max(np.abs(np.diff(tilt))) <= 6 * D2R * DV + 1e-9
