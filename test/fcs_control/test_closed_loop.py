"""Closed loop in process (runner): controller + flight dynamics follow the reference models.

Tolerances (stated here, checked below): after small steps of v^C and of the Euler angles the
aircraft stays within 20 % of the step size (at least 0.1 m/s, 0.5 deg) of the un-hedged
reference-model response eq:pt2_filter (v^C_y is not stepped: body y force is reached through roll,
and the hover sideward TRC of the command filter, eq:trc_filter, commands that roll; the controller
only keeps v^C_y near its reference, checked in its own test); during the full transition hover -> 50 m/s -> hover the
altitude stays within +-1.0 m of the start and v^C_x within 1.5 m/s (3 % of 50 m/s) of its
reference.
"""

import math

import numpy as np
import pytest
from fcs_scenarios import expected_reference, run_closed_loop, step_commander, trim_state, wrap

from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fdm.vehicle import load_vehicle

D2R = math.pi / 180.0


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


STEPS = {  # speed: (v^C step [x, y, z] m/s, Euler step [phi, theta, psi] rad)
    0.0: ([1.0, 0.0, 0.5], [0.0, 2 * D2R, 5 * D2R]),  # hover: velocities, pitch and heading
    20.0: ([1.0, 0.0, 0.5], [5 * D2R, 0.0, 0.0]),  # transition: speed, sink, coordinated roll
    50.0: ([1.0, 0.0, 0.5], [5 * D2R, 0.0, 0.0]),  # cruise
}


@pytest.mark.parametrize("v0", sorted(STEPS))
def test_small_steps_follow_reference_model(vehicle, v0):
    dv, de = STEPS[v0]
    log = run_closed_loop(step_commander([v0, 0, 0], dv, de), 8.0, vehicle=vehicle, reset=trim_state(vehicle, v0))
    v_ref, e_ref = expected_reference(log)
    tol_v = np.maximum(0.2 * np.abs(dv), 0.1)
    err_v = np.abs(log["y.v_c_mps"] - v_ref).max(axis=0)
    assert np.all(err_v <= tol_v), f"v^C error {err_v} above {tol_v}"
    # the step really happened (not a trivially small response)
    assert log["y.v_c_mps"][-1][0] == pytest.approx(v0 + dv[0], abs=0.1)
    tol_e = np.maximum(0.2 * np.abs(de), 0.5 * D2R)
    err_e = np.abs(wrap(log["y.euler_rad"] - e_ref)).max(axis=0)
    if v0 > 0.0:
        # coordinated turn: heading follows psi_ref = psi_model + psi_coord (sec:refmodel)
        err_e[2] = np.abs(wrap(log["y.euler_rad"][:, 2] - log["status.euler_ref_rad"][:, 2])).max()
        rate = 9.80665 * math.tan(de[0]) / log["y.v_c_mps"][-1][0]
        psi_dot = (log["y.euler_rad"][-1][2] - log["y.euler_rad"][-101][2]) / 1.0
        assert psi_dot == pytest.approx(rate, rel=0.05)
    assert np.all(err_e <= tol_e), f"Euler error {np.degrees(err_e)} deg above {np.degrees(tol_e)}"
    assert np.all(log["status.solver_status"] == 0)


def test_hover_sideward_velocity_converges_through_roll(vehicle):
    log = run_closed_loop(
        step_commander([0, 0, 0], [0, 0.5, 0], [0, 0, 0]), 10.0, vehicle=vehicle, reset=trim_state(vehicle, 0.0)
    )
    v_y = log["y.v_c_mps"][:, 1]
    assert v_y[-1] == pytest.approx(0.5, abs=0.05)
    assert v_y.max() < 0.5 * 1.2  # no large overshoot
    assert log["y.euler_rad"][:, 0].max() > 0.5 * D2R  # reached by rolling right


def transition_commander(acc=2.0, v_max=50.0, hold_s=10.0, h0=100.0):
    """Accelerate at acc from hover to v_max, hold, decelerate back to hover; altitude held by a
    simple outer loop on v^C_z (the command filter's job in the full graph)."""
    t_up = v_max / acc

    def commander(t, y):
        if t < 1.0:
            vx, a = 0.0, 0.0
        elif t < 1.0 + t_up:
            vx, a = acc * (t - 1.0), acc
        elif t < 1.0 + t_up + hold_s:
            vx, a = v_max, 0.0
        elif t < 1.0 + 2 * t_up + hold_s:
            vx, a = v_max - acc * (t - 1.0 - t_up - hold_s), -acc
        else:
            vx, a = 0.0, 0.0
        vz = float(np.clip(-0.5 * (h0 - y.altitude_m), -3.0, 3.0))
        return FilterOutput(
            t_s=t, v_c_d_mps=np.array([vx, 0.0, vz]), v_c_dot_d_mps2=np.array([a, 0.0, 0.0]), h_com_m=h0
        )

    return commander


@pytest.mark.slow
def test_transition_to_cruise_and_back_holds_altitude(vehicle):
    log = run_closed_loop(transition_commander(), 66.0, vehicle=vehicle, reset=trim_state(vehicle, 0.0))
    h = log["y.altitude_m"]
    assert np.all(np.abs(h - 100.0) <= 1.0), f"altitude {h.min():.2f}..{h.max():.2f} m"
    vx = log["y.v_c_mps"][:, 0]
    assert vx.max() == pytest.approx(50.0, abs=1.0)  # reached cruise
    assert abs(vx[-1]) < 0.3  # back in hover
    tilt = log["u_actual"][:, 8]
    assert tilt.min() < 6 * D2R and tilt[-1] > 80 * D2R  # wings down in cruise (trim 4.6 deg), up again
    assert np.abs(vx - log["status.v_c_ref_mps"][:, 0]).max() <= 1.5
    assert np.mean(log["status.solver_status"] == 0) > 0.99


def test_pitch_support_reduces_velocity_error_at_tilt_limit(vehicle):
    """Backward acceleration in hover: the tilt sits at its 90 deg end (fig:pitch_hover); with pitch
    support the nose comes up and v^C_x follows its reference model, without it the elevons alone
    push the slipstream back, saturate, and the error is several times larger."""
    cmd = step_commander([0.0, 0.0, 0.0], [-5.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    err, pitch = {}, {}
    for gain in (1.0, 0.0):
        # -5 m/s inside the reference's value bounds (at a bound the reference brakes onto it)
        params = {"tilt.pitch_support_gain": gain, "ref.vel.lo_mps": [-8.0, -5.0, -5.0]}
        log = run_closed_loop(cmd, 8.0, vehicle=vehicle, reset=trim_state(vehicle, 0.0), controller_params=params)
        at_limit = np.mean(log["u_actual"][:, 8] >= 89.5 * D2R)
        assert at_limit > 0.8, f"tilt at its 90 deg end only {at_limit:.0%} of the time"
        v_ref, _ = expected_reference(log, params)
        err[gain] = np.mean(np.abs(log["y.v_c_mps"][:, 0] - v_ref[:, 0]))
        pitch[gain] = log["y.euler_rad"][-1][1]
        if gain == 1.0:
            assert log["status.pitch_support_rad"].max() > 1.0 * D2R
    assert pitch[1.0] > 1.0 * D2R and abs(pitch[0.0]) < 0.2 * D2R
    assert err[1.0] < 0.5 * err[0.0], f"mean |v_x - v_x,ref| {err}"


def test_non_finite_command_is_rejected_without_touching_the_controller(vehicle):
    from tiltwing_fcs.controller import Controller
    from tiltwing_fcs.onboard_model import OnboardModel
    from tiltwing_fdm.model import TiltwingModel

    model = TiltwingModel(vehicle, 0.01)
    model.reset(**trim_state(vehicle, 20.0))
    y = model.outputs()
    a, b = Controller(OnboardModel(vehicle), {}, 0.01), Controller(OnboardModel(vehicle), {}, 0.01)
    a.reset(y)
    b.reset(y)
    good = FilterOutput(v_c_d_mps=np.array([21.0, 0.0, 0.0]))
    bad = FilterOutput(v_c_d_mps=np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="v_c_d_mps"):
        a.step(bad, y)
    for _ in range(3):
        ua, _ = a.step(good, y)
        ub, _ = b.step(good, y)
        np.testing.assert_array_equal(ua, ub)
