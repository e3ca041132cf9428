"""The pitch support fades out near the ground (tilt.pitch_support_h_full_m, _h_zero_m; CONTROLLER.md
step 4): with the wings at their 90 deg stop in hover, a tail wind can only be held by pitching up
(pitch-supported tilting), and an aircraft that does so on its way down touches down nose-up on its
rear skids and rotates onto the front ones (in moderate turbulence at up to 20 deg/s, beyond tab:Vars'
15 deg/s). Near the ground it stays level instead.

* The share of the support allowed, against its hand-derived linear fade: 1 at and above
  h_full, 0 at and below h_zero, (h - h_zero) / (h_full - h_zero) between.
* Closed loop, hover in a steady 8 m/s tail wind (the wings reach 90 deg, the support its bound):
  at 50 m the aircraft pitches up by the support (measured: support 10.0 deg, pitch 11.4 deg;
  band > 5 deg); with the gear 0.3 m above the ground the support is 0 and the aircraft stays
  level after the wind's onset (the start is a trim made without the wind: measured 1.05 deg in
  the first second, band 2 deg; 0.01 deg after 2 s, band 0.5 deg) and drifts downwind instead
  (3.1 m/s after 12 s: the backward force it cannot make).
"""

import numpy as np
import pytest
from fcs_scenarios import step_commander, trim_state

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_fcs.controller import Controller
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.environment import ENVIRONMENT_SCHEMA, Environment
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.sim_chain import run_closed_loop

DT = 0.01


@pytest.mark.parametrize("h, share", [(0.0, 0.0), (0.5, 0.0), (1.625, 0.25), (2.75, 0.5), (5.0, 1.0), (40.0, 1.0)])
def test_support_share_fades_linearly_between_the_two_heights(h, share):
    c = Controller(OnboardModel.from_file(), {"tilt.pitch_support_h_zero_m": 0.5, "tilt.pitch_support_h_full_m": 5.0})
    assert c._support_near_ground(AircraftOutputs(h_hat_m=h)) == pytest.approx(share, abs=1e-12)


def hover_in_tail_wind(gear_height_m):
    vehicle = load_vehicle()
    env = ENVIRONMENT_SCHEMA.defaults() | {"wind.speed_mps": 8.0, "wind.from_deg": 180.0}  # blows north
    model = TiltwingModel(vehicle, DT, Environment(env))
    reset = dict(trim_state(vehicle, 0.0))
    r = np.array(reset["r_n_m"], float)
    r[2] = -(vehicle["gear.z_m"] + gear_height_m)  # the gear gear_height_m above the ground (h = 0)
    reset["r_n_m"] = r
    return run_closed_loop(step_commander([0, 0, 0], [0, 0, 0], [0, 0, 0]), 12.0, model=model, reset=reset)


def test_hover_in_a_tail_wind_pitches_up_aloft_and_stays_level_near_the_ground():
    aloft = hover_in_tail_wind(49.0)
    low = hover_in_tail_wind(0.3)
    late = aloft["t"] > 6.0
    assert np.degrees(aloft["y.euler_rad"][late, 1]).max() > 5.0  # the support, near its 10 deg bound
    assert np.degrees(aloft["status.pitch_support_rad"][late]).max() > 5.0
    airborne = ~np.asarray(low["y.on_ground"], bool)
    assert airborne[low["t"] > 1.0].mean() > 0.5  # it hovers, it does not sit on the gear
    theta = np.degrees(np.abs(low["y.euler_rad"][:, 1]))
    assert theta.max() < 2.0
    assert theta[low["t"] > 2.0].max() < 0.5
    assert np.abs(low["status.pitch_support_rad"]).max() == 0.0
