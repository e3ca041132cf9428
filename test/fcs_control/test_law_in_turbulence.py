"""The velocity loop's present force (onboard model plus low-passed measured-minus-model residual,
ndi.force_residual_tau_s, CONTROLLER.md step 2) and the relaxed hedge (hedge.relaxation, step 6).

* The filter itself, against its hand-derived response: a residual that steps from 0 to R at
  step 1 reaches R (1 - (1 - k)^n) after n more steps, k = 1 - exp(-dt / tau); tau = 0 passes the
  measured force unchanged; with weight on the gear the measured force is used and not remembered.
* Closed loop in moderate Dryden turbulence (seeded), a 20 s hover held by the controller alone,
  each against its counterfactual: with the filter the thrust commands move step to step by a
  fraction of what the measured force alone (tau = 0) makes them move; with the hedge relaxed
  (hedge.relaxation 0.5, CONTROLLER.md step 6) no thrust rings at its rate bound, with the whole
  deficit as the hedge (1) one does. The figures beside each band were measured on this
  machine; the bands are ratios or an order of magnitude apart, as the turbulence's sample path
  differs across CPUs by round-off that a closed loop in turbulence amplifies.
"""

import math

import numpy as np
import pytest
from fcs_scenarios import step_commander, trim_state

from tiltwing_fcs.controller import Controller
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.environment import ENVIRONMENT_SCHEMA, Environment
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.sim_chain import run_closed_loop

DT = 0.01


@pytest.fixture(scope="module")
def onboard():
    return OnboardModel.from_file()


def test_residual_low_pass_matches_its_hand_derived_step_response(onboard):
    tau = 0.1
    c = Controller(onboard, {"ndi.force_residual_tau_s": tau}, DT)
    k = 1.0 - math.exp(-DT / tau)
    model = [1000.0, -9000.0, 0.0, 0.0, 0.0]
    f = c._force_now(1000.0, -9000.0, model, False)  # first: taken as it is (residual 0)
    assert f == pytest.approx((1000.0, -9000.0), abs=1e-9)
    R_x, R_z = 300.0, -600.0  # a gust's force appears in the measurement, not in the model
    for n in range(1, 31):
        f = c._force_now(1000.0 + R_x, -9000.0 + R_z, model, False)
        share = 1.0 - (1.0 - k) ** n
        assert f[0] == pytest.approx(1000.0 + R_x * share, abs=1e-9)
        assert f[1] == pytest.approx(-9000.0 + R_z * share, abs=1e-9)
    # the model's own change (an actuator moving) passes within the step, unfiltered
    model2 = [1500.0, -9500.0, 0.0, 0.0, 0.0]
    f2 = c._force_now(1500.0 + R_x, -9500.0 + R_z, model2, False)
    assert f2[0] - f[0] == pytest.approx(500.0 + R_x * (1 - k) ** 30 * k, abs=1e-6)


def test_zero_tau_is_the_measured_force_and_the_gear_is_not_remembered(onboard):
    c = Controller(onboard, {"ndi.force_residual_tau_s": 0.0}, DT)
    model = [100.0, -8000.0, 0.0, 0.0, 0.0]
    c._force_now(100.0, -8000.0, model, False)
    assert c._force_now(700.0, -8400.0, model, False) == pytest.approx((700.0, -8400.0), abs=1e-9)
    g = Controller(onboard, {"ndi.force_residual_tau_s": 0.5}, DT)
    g._force_now(0.0, -8000.0, model, False)
    # on the gear: the measured force (the gear's reaction in it) as it is, nothing kept
    assert g._force_now(50.0, -2000.0, model, True) == pytest.approx((50.0, -2000.0), abs=1e-9)
    assert g.force_residual is None
    # the first airborne step starts the filter from its own residual, not from the gear's
    assert g._force_now(90.0, -7900.0, model, False) == pytest.approx((90.0, -7900.0), abs=1e-9)


def hover_in_turbulence(tau, relaxation=0.5):
    """20 s of hover in moderate Dryden turbulence (seed 5), the controller alone holding v^C = 0."""
    vehicle = load_vehicle()
    env = ENVIRONMENT_SCHEMA.defaults() | {"turbulence.intensity": "moderate", "turbulence.seed": 5}
    model = TiltwingModel(vehicle, DT, Environment(env))
    return run_closed_loop(
        step_commander([0, 0, 0], [0, 0, 0], [0, 0, 0]),
        20.0,
        model=model,
        reset=trim_state(vehicle, 0.0),
        controller_params={"ndi.force_residual_tau_s": tau, "hedge.relaxation": relaxation},
    )


def thrust_step_rms(log):
    """RMS of the eight thrust commands' step-to-step change, N."""
    return float(np.sqrt(np.mean(np.diff(log["u_cmd"][:, :8], axis=0) ** 2)))


def share_at_rate_bound(log):
    """Share of steps where thrust 1's command moves by its full per-step rate bound."""
    d = np.abs(np.diff(log["u_cmd"][:, 0]))
    bound = OnboardModel.from_file().limits()[2][0] * DT  # N per step
    return float(np.mean(d > 0.99 * bound))


@pytest.fixture(scope="module")
def hovers():
    return {(tau, k): hover_in_turbulence(tau, k) for tau, k in ((0.1, 0.5), (0.0, 0.5), (0.1, 1.0))}


def test_filtered_residual_smooths_the_thrust_commands_in_turbulence(hovers):
    # the gust force's step-to-step increments reach the allocation through the low-pass (about
    # dt / tau = 0.1 of each), not whole and multiplied by the actuator-lag credit (1 / 0.118):
    # measured 1.7 N against 9.8 N of RMS thrust step; half is the band (the ratio, 0.18, is a
    # property of the two filters, the turbulence's sample path only scales both)
    filtered, raw = thrust_step_rms(hovers[(0.1, 0.5)]), thrust_step_rms(hovers[(0.0, 0.5)])
    assert filtered < 0.5 * raw


def test_relaxed_hedge_does_not_ring_at_the_rate_bound(hovers):
    # with the whole deficit as the hedge (relaxation 1) a rate-saturated thrust answers the hedge
    # of the step before: the demand alternates at half the step rate (measured: thrust 1 at its
    # rate bound on 10.9 % of the steps, pitch up to 2.6 deg); relaxed to 0.5 the saturated
    # channel settles in one step (measured 0.1 %, the first step only, and 0.9 deg). Bands: 2 %
    # and 5 %, an order of magnitude apart
    assert share_at_rate_bound(hovers[(0.1, 0.5)]) < 0.02
    assert share_at_rate_bound(hovers[(0.1, 1.0)]) > 0.05
    for log in (hovers[(0.1, 0.5)], hovers[(0.0, 0.5)]):
        assert not any(s.startswith("fallback") for s in log["status.solver_status_text"])
        # the hover is held: v^C within 0.5 m/s (measured 0.12), pitch within 2 deg (0.9)
        assert np.abs(log["y.v_c_mps"]).max() < 0.5
        assert np.degrees(np.abs(log["y.euler_rad"][:, 1])).max() < 2.0
