"""Closed loop, in process (tiltwing_tools.sim_chain): stick -> CommandFilter -> Controller -> model.
Requirement 2 of sec:req: releasing the stick in hover converges to stationary hover, in
transition and cruise keeps speed, altitude and wings-level heading; a full-forward stick from
hover passes through transition into cruise with no jump in any command."""

import math

import numpy as np
import pytest

from tiltwing_common.phases import CRUISE, HOVER, TRANSITION
from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA, CommandFilter
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.sim_chain import run_closed_loop

DT = 0.01
P = COMMAND_FILTER_SCHEMA.defaults()


def fly(v0_mps, stick, t_release_s, t_end_s):
    """Trim at v0 (0: hover) at 100 m, hold ``stick`` until t_release, then release; the log."""
    vehicle = load_vehicle()
    trim = trim_hover(vehicle, 100.0) if v0_mps == 0.0 else trim_cruise(vehicle, v0_mps, 0.0, 100.0)
    assert trim.ok
    x = trim.state()
    cf = CommandFilter(dt_s=DT)

    def commander(t_s, outputs):
        released = t_s >= t_release_s - 1e-9
        return cf.step([0.0] * 4 if released else stick, outputs, released=released)

    r = run_closed_loop(
        commander,
        t_end_s,
        vehicle=vehicle,
        dt_s=DT,
        reset=dict(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=trim.u),
    )
    r["k_release"] = int(round(t_release_s / DT))
    return r


def last(r, key, seconds):
    return r[key][-int(round(seconds / DT)) :]


def spread(a):
    return float(np.max(a) - np.min(a))


def test_release_in_hover_converges_to_stationary_hover():
    r = fly(0.0, [0.5, 0.5, 0.3, 0.5], 5.0, 25.0)
    k = r["k_release"]
    assert r["y.v_c_mps"][k - 1][0] > 3.0 and r["y.v_c_mps"][k - 1][1] > 1.0  # it was moving
    assert np.all(r["cmd.stick_released"][k:])
    assert np.all(np.abs(r["y.v_c_mps"][-1]) < 0.1)  # stationary, m/s
    assert np.all(np.abs(np.degrees(r["y.euler_rad"][-1][:2])) < 0.5)  # level, deg
    assert np.all(np.abs(r["cmd.v_c_d_mps"][-1]) < 0.05)
    assert spread(last(r, "y.altitude_m", 5.0)) < 0.1  # altitude held, m
    assert spread(np.degrees(last(r, "y.euler_rad", 5.0)[:, 2])) < 0.1  # heading held, deg
    assert np.all(r["cmd.phase"][-100:] == HOVER)


def test_release_in_transition_keeps_speed_altitude_and_wings_level_heading():
    r = fly(25.0, [0.3, 0.3, 0.0, 0.5], 3.0, 20.0)
    k = r["k_release"]
    v_rel, h_rel = r["cmd.v_c_d_mps"][k][0], r["cmd.h_com_m"][k]
    assert v_rel > 26.0 and h_rel > 101.0  # stick changed both
    assert np.all(r["cmd.v_c_d_mps"][k:, 0] == v_rel)  # speed command kept
    assert abs(r["y.v_c_mps"][-1][0] - v_rel) < 0.5
    assert spread(last(r, "y.v_c_mps", 10.0)[:, 0]) < 0.5
    assert abs(r["y.altitude_m"][-1] - h_rel) < 1.0 and spread(last(r, "y.altitude_m", 10.0)) < 0.3
    assert np.max(np.abs(np.degrees(last(r, "y.euler_rad", 10.0)[:, 0]))) < 0.5
    assert spread(np.degrees(last(r, "y.euler_rad", 10.0)[:, 2])) < 0.5
    assert np.all(r["cmd.phase"][k:] == TRANSITION)


def test_release_in_cruise_after_a_turn_keeps_speed_altitude_and_wings_level_heading():
    r = fly(50.0, [0.0, 0.6, 0.0, -0.5], 5.0, 25.0)
    k = r["k_release"]
    h_rel = r["cmd.h_com_m"][k]
    psi = np.degrees(r["y.euler_rad"][:, 2])
    assert psi[-1] - psi[0] > 5.0 and h_rel < 97.0  # it turned and sank
    assert np.max(np.abs(r["y.v_c_mps"][:, 0] - 50.0)) < 0.5
    assert abs(r["y.altitude_m"][-1] - h_rel) < 1.0 and spread(last(r, "y.altitude_m", 10.0)) < 0.3
    assert np.max(np.abs(np.degrees(last(r, "y.euler_rad", 10.0)[:, 0]))) < 0.5
    assert spread(psi[-1000:]) < 0.5
    assert np.all(r["cmd.phase"] == CRUISE)


def test_full_forward_stick_from_hover_reaches_cruise_without_command_jumps():
    r = fly(0.0, [1.0, 0.0, 0.0, 0.0], 1e9, 30.0)
    phase = r["cmd.phase"]
    assert phase[0] == HOVER and phase[-1] == CRUISE and np.all(np.diff(phase) >= 0)
    assert TRANSITION in phase
    assert r["y.v_c_mps"][-1][0] > 37.0 and math.degrees(r["y.actuators"][-1][8]) <= 12.0
    s = slice(int(0.5 / DT), None)  # after the stick step itself has passed
    dv = np.abs(np.diff(r["cmd.v_c_d_mps"][s], axis=0))
    assert np.max(dv[:, 0]) <= P["forward.vdot_max_mps2"] * DT + 1e-9
    assert np.max(dv[:, 1:]) < 0.01
    de = np.abs(np.diff(r["cmd.euler_d_rad"][s], axis=0))
    assert np.max(de) < 1e-3
    assert np.max(np.abs(np.diff(r["cmd.euler_dot_d_radps"][s], axis=0))) < 1e-3
    assert np.ptp(r["cmd.h_com_m"]) == 0.0 and np.all(r["cmd.psi_dot_c_radps"] == 0.0)
    # the acceleration command is continuous except for the hover-damping kink at V_h/t:
    # vdot_max - K_omega (vdot_max - K_zeta V_h/t) = 5 - 3 (5 - 3.5) = 0.5 m/s^2 (eq:hover_damping)
    dvdot = np.abs(np.diff(r["cmd.v_c_dot_d_mps2"][s, 0]))
    kink = int(np.argmax(dvdot))
    assert dvdot[kink] == pytest.approx(0.5, abs=0.05)
    v_d = r["cmd.v_c_d_mps"][s][:, 0]  # rate k + 1 is the first one taken above V_h/t
    assert v_d[kink - 1] <= P["phase.v_ht_mps"] < v_d[kink]
    # elsewhere its jerk stays below max(K_omega K_zeta, k_envelope) vdot_max ~ 5.25 m/s^3
    assert np.max(np.delete(dvdot, kink)) < 6.0 * DT


@pytest.fixture(scope="module")
def full_aft_from_cruise():
    return fly(50.0, [-1.0, 0.0, 0.0, 0.0], 25.0, 40.0)


def test_full_aft_stick_from_cruise_passes_the_phases_once(full_aft_from_cruise):
    """Decelerating from cruise, the phase goes cruise -> transition -> hover once."""
    r = full_aft_from_cruise
    k = r["k_release"]
    assert np.all(np.diff(r["cmd.phase"][:k].astype(int)) <= 0)


def test_full_aft_stick_from_cruise_decelerates_into_backward_hover_then_release_stops(full_aft_from_cruise):
    r = full_aft_from_cruise
    k = r["k_release"]
    v_x = r["y.v_c_mps"][:, 0]
    assert np.min(v_x[:k]) < -3.0  # backward flight reached
    assert np.all(r["cmd.v_c_d_mps"][:k, 0] >= P["phase.v_min_mps"])
    assert r["cmd.phase"][k] == HOVER
    s = slice(int(0.5 / DT), k)  # entering hover damping from above: no jump at all
    assert np.max(np.abs(np.diff(r["cmd.v_c_dot_d_mps2"][s, 0]))) < 6.0 * DT
    assert np.all(np.abs(r["y.v_c_mps"][-1]) < 0.1)
    assert spread(last(r, "y.altitude_m", 40.0)) < 1.0
