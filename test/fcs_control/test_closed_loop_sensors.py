"""Closed loop in process with the sensor stage (tiltwing_fdm.sensors) between plant and controller.

* The controller acts on the sensed state and the plant stays true: with a velocity bias b on
  v^N_x and a hover command v^C = 0, the logged sensed v^C_x is the true one plus b at every step
  (heading 0: v^C = v^N, to round-off 1e-9), and the aircraft settles at true v^C_x = -b (the
  controller holds the sensed value at 0) within 0.1 m/s (20 % of b, the order of the closed
  loop's tracking error after a 0.5 m/s step, test_closed_loop).
* Sensors off is the loop without them: the same trajectory bit for bit (same process, same CPU).
* Hover with the shipped noise levels (params/sensors.yaml enabled, seed 0) for 20 s: the true
  state stays within a band of the reference (hover at the start): altitude +-0.3 m, v^C within
  0.15 m/s, roll and pitch within 0.5 deg of trim. Measured on seeds 0-2: altitude 0.01-0.03 m,
  v^C 0.01 m/s, roll/pitch 0.1 deg (docs/sensors.md): the bands are ten times that, and far below
  the metres and degrees of a loop whose hedge rings (next test).
* The same hover at 2-3x the shipped noise: the shipped law stays within altitude 0.5 m, v^C
  0.5 m/s, roll/pitch/heading 1 deg (measured 0.03 m, 0.08 m/s, 0.2 deg on seeds 0 and 1); the
  counterfactual law (the whole deficit as the hedge, hedge.relaxation 1, and the unfiltered
  force residual) leaves that band (measured 4.3 m, 2.9 m/s, 9.8 deg of heading): the test can
  fail, and it is the hedge's ring (CONTROLLER.md step 6) that it catches.
"""

import numpy as np
import pytest
from fcs_scenarios import run_closed_loop, step_commander, trim_state

from tiltwing_common.params import find_params_dir, load_params_file
from tiltwing_fdm.sensors import PREFIX, SENSORS_SCHEMA, Sensors
from tiltwing_fdm.vehicle import load_vehicle

DT = 0.01


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def hover(vehicle, t_s, sensors):
    cmd = step_commander([0, 0, 0], [0, 0, 0], [0, 0, 0])
    return run_closed_loop(
        lambda t, y, truth=None: cmd(t, y), t_s, vehicle=vehicle, reset=trim_state(vehicle, 0.0), sensors=sensors
    )


def quiet(**overrides):
    p = SENSORS_SCHEMA.defaults()
    for k, v in p.items():
        if "sigma" in k or "bias" in k:
            p[k] = [0.0] * 3 if isinstance(v, list) else 0.0
    return p | {PREFIX + "enabled": True} | {PREFIX + k: v for k, v in overrides.items()}


def test_controller_flies_the_sensed_state_and_the_plant_stays_true(vehicle):
    b = 0.5
    log = hover(vehicle, 12.0, Sensors(quiet(**{"velocity.bias_mps": [b, 0.0, 0.0]}), DT))
    assert np.abs(log["sensed.v_c_mps"][:, 0] - log["y.v_c_mps"][:, 0] - b).max() < 1e-9
    # the controller's status is of the sensed state: its v^C error is against the sensed v^C
    late = log["t"] > 9.0
    assert np.abs(log["y.v_c_mps"][late, 0] + b).max() < 0.1
    assert np.abs(log["sensed.v_c_mps"][late, 0]).max() < 0.1


def test_sensors_off_is_the_loop_without_sensors(vehicle):
    a = hover(vehicle, 2.0, None)
    b = hover(vehicle, 2.0, Sensors(SENSORS_SCHEMA.defaults(), DT))
    assert set(a) == set(b)  # no sensed.* columns when off
    wall = ("status.solve_time_s", "status.saturated", "status.solver_status_text")  # wall time; lists
    for k in a:
        if k.startswith(("y.", "u_", "status.", "cmd.")) and k not in wall:
            assert np.array_equal(a[k], b[k]), k


def shipped_noise():
    return load_params_file(f"{find_params_dir()}/sensors.yaml", SENSORS_SCHEMA) | {PREFIX + "enabled": True}


def excursions(log):
    """(altitude m, |v^C| m/s, roll/pitch/heading deg) largest departures from the start."""
    e0 = log["y.euler_rad"][0]
    return (
        np.abs(log["y.altitude_m"] - log["y.altitude_m"][0]).max(),
        np.abs(log["y.v_c_mps"]).max(),
        np.degrees(np.abs(log["y.euler_rad"] - e0)).max(),
    )


def test_hover_with_shipped_noise_stays_in_band(vehicle):
    log = hover(vehicle, 20.0, Sensors(shipped_noise(), DT))
    alt, v, _ = excursions(log)
    assert alt < 0.3
    assert v < 0.15
    e0 = log["y.euler_rad"][0]
    assert np.degrees(np.abs(log["y.euler_rad"][:, :2] - e0[:2])).max() < 0.5
    # the noise really reached the controller: the velocity sensor's 0.01 m/s (within 10 %, 2000
    # samples: the sample std's own spread is 1.6 %)
    assert np.std(log["sensed.v_c_mps"][:, 0] - log["y.v_c_mps"][:, 0]) == pytest.approx(0.01, rel=0.1)


def test_hover_at_three_times_the_noise_holds_where_a_ringing_hedge_does_not(vehicle):
    p = shipped_noise() | {
        PREFIX + "rates.sigma_degps": [0.05] * 3,
        PREFIX + "attitude.sigma_deg": [0.05] * 3,
        PREFIX + "specific_force.sigma_g": [0.002] * 3,
        PREFIX + "velocity.sigma_mps": [0.03] * 3,
        PREFIX + "altitude.sigma_m": 0.3,
    }
    cmd = step_commander([0, 0, 0], [0, 0, 0], [0, 0, 0])

    def fly(controller_params):
        return run_closed_loop(
            lambda t, y, truth=None: cmd(t, y),
            20.0,
            vehicle=vehicle,
            reset=trim_state(vehicle, 0.0),
            sensors=Sensors(p, DT),
            controller_params=controller_params,
        )

    alt, v, ang = excursions(fly(None))
    assert alt < 0.5 and v < 0.5 and ang < 1.0, (alt, v, ang)
    alt, v, ang = excursions(fly({"ndi.force_residual_tau_s": 0.0, "hedge.relaxation": 1.0}))
    assert alt > 0.5 or v > 0.5 or ang > 1.0, (alt, v, ang)
