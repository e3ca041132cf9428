"""The allocation's actuator-lag credit (controller parameter alloc.lag_credit, CONTROLLER.md).

The actuators are first order (tiltwing_fdm.actuators): of a commanded change c only
g = 1 - exp(-dt/tau) arrives within one step (thrust tau 0.08 s at dt 0.01 s: g = 0.118). With
the credit at 1 the allocation plans with B diag(g), so the moment the real actuator model
delivers after one step is the one the controller reports as achieved; without it the controller
reports the whole change and the actuators deliver only a fraction. Checked from hover trim with
a pitch rate of 3 deg/s that the rate loop brakes at once: the effectiveness model at the
actuators after one Actuators.step against the controller's nu_achieved (pitch moment row).
"""

import math

import numpy as np
import pytest
from fcs_scenarios import trim_state
from tiltwing_model.effectiveness import pseudo_control_effectiveness

from tiltwing_fcs.controller import Controller
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.actuators import Actuators
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.vehicle import load_vehicle

DT = 0.01
Q0 = math.radians(3.0)  # pitch rate at the start, rad/s


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def _pitch_moment_step(vehicle, lag_credit: float) -> tuple[float, float]:
    """(change of m_y the controller reports as achieved, change the actuators deliver), N m."""
    trim = trim_state(vehicle, 0.0)
    model = TiltwingModel(vehicle, DT)
    model.reset(omega_b_radps=(0.0, Q0, 0.0), **trim)
    y = model.outputs()
    ctl = Controller(OnboardModel(vehicle), {"alloc.lag_credit": lag_credit}, DT)
    ctl.reset(y)
    u_cmd, status = ctl.step(FilterOutput(t_s=0.0, v_c_d_mps=np.zeros(3), euler_d_rad=np.asarray(y.euler_rad)), y)
    x12 = np.concatenate([y.r_n_m, y.euler_rad, y.v_b_mps, y.omega_b_radps])
    act = Actuators(vehicle, DT)
    act.reset(trim["u"])
    u_next = act.step(u_cmd)
    m_now = pseudo_control_effectiveness(x12, trim["u"], vehicle)[0][3]
    m_next = pseudo_control_effectiveness(x12, u_next, vehicle)[0][3]
    return float(status.nu_achieved[3] - m_now), float(m_next - m_now)


def test_with_the_credit_the_reported_moment_is_the_one_delivered(vehicle):
    """The rate loop asks J_yy K_d q = 1100 * 7 * 0.052 = 403 N m; within one step the command
    rate limits let the actuators deliver about a quarter of it, which is what is reported (the
    rest is the deficit the hedge sees)."""
    reported, delivered = _pitch_moment_step(vehicle, 1.0)
    assert reported < -50.0  # nose-down moment that brakes the pitch rate
    assert delivered == pytest.approx(reported, rel=0.02)


def test_without_the_credit_the_actuators_deliver_a_fraction(vehicle):
    reported, delivered = _pitch_moment_step(vehicle, 0.0)
    want = -1100.0 * 7.0 * Q0  # J_yy K_d q (aircraft.yaml, controller schema)
    assert reported == pytest.approx(want, rel=0.02)
    # thrust g 0.118 and elevon g 0.181 (aircraft.yaml): about an eighth of what is reported
    assert 0.05 < delivered / reported < 0.3
    # and less than the credited controller gets delivered in the same step
    assert abs(delivered) < 0.7 * abs(_pitch_moment_step(vehicle, 1.0)[1])
