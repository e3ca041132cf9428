"""Trim (hover, cruise) and landing gear of the tandem tilt-wing."""

import math

import numpy as np
import pytest
from tiltwing_model.limits import actuator_limits, idle_actuators, within_limits

from tiltwing_common.frames import rotation_nb_matrix
from tiltwing_fdm.model import TiltwingModel, forces_moments, ground_rest_height
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import load_vehicle


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def _total_loads(veh, x, u):
    f, m = forces_moments(x, u, veh)
    g_b = rotation_nb_matrix(x[3:6]).T @ [0.0, 0.0, veh.mass_kg * veh.g_mps2]
    return f + g_b, m


def test_hover_trim_thrust_equals_weight_tilt_90_moments_zero(veh):
    tr = trim_hover(veh)
    assert tr.ok
    weight = veh.mass_kg * veh.g_mps2
    assert tr.u[:8].sum() == pytest.approx(weight, rel=0.005)
    assert np.allclose(tr.u[8:10], math.pi / 2, atol=1e-9)
    f, m = _total_loads(veh, tr.state(), tr.u)
    assert np.all(np.abs(m) < 1e-3) and np.all(np.abs(f) < 1e-3)


@pytest.mark.parametrize("v", [40.0, 50.0, 60.0, 70.0])
def test_cruise_trims_with_small_tilt_inside_limits(veh, v):
    tr = trim_cruise(veh, v)
    assert tr.ok
    assert 0.0 <= tr.u[8] <= math.radians(12.0) and tr.u[9] == pytest.approx(tr.u[8])
    assert np.all(within_limits(tr.u, veh))
    f, m = _total_loads(veh, tr.state(), tr.u)
    assert np.all(np.abs(f) < 1.0) and np.all(np.abs(m) < 1.0)
    # the trim is an equilibrium of the time-stepping model too: 2 s later speed and height hold
    mdl = TiltwingModel(veh, 0.01)
    x0 = tr.state()
    mdl.reset(r_n_m=x0[:3], euler_rad=x0[3:6], v_b_mps=x0[6:9], u=tr.u)
    for _ in range(200):
        mdl.step(tr.u)
    o = mdl.outputs()
    assert o.v_tas_mps == pytest.approx(v, abs=0.05)
    assert o.altitude_m == pytest.approx(tr.altitude_m, abs=0.05)


def test_cruise_trim_needs_more_tilt_and_thrust_share_at_lower_speed(veh):
    hi = trim_cruise(veh, 70.0)
    lo = trim_cruise(veh, 40.0)
    tr20 = trim_cruise(veh, 20.0)
    assert lo.u[8] > hi.u[8]
    assert tr20.ok and tr20.u[8] > math.radians(30.0)  # deep in the transition: wing tilted up
    assert tr20.u[:8].sum() > 3 * lo.u[:8].sum()  # thrust carries much of the weight


def test_at_rest_on_ground_60_s_within_1_cm_no_oscillation_growth(veh):
    m = TiltwingModel(veh, 0.01)
    m.reset()
    z0 = m.x[2]
    assert -z0 == pytest.approx(ground_rest_height(veh), abs=1e-12)
    zs, xs = [], []
    for _ in range(6000):
        m.step(idle_actuators(veh))
        zs.append(m.x[2])
        xs.append(m.x[:2].copy())
    dz = np.abs(np.array(zs) - z0)
    assert dz.max() < 0.01
    assert np.abs(np.array(xs)).max() < 0.01
    assert np.ptp(zs[-1000:]) <= np.ptp(zs[:1000]) + 1e-12
    assert m.outputs().on_ground


def test_drop_settles_lift_off_and_land(veh):
    m = TiltwingModel(veh, 0.01)
    h_rest = ground_rest_height(veh)
    idle = idle_actuators(veh)
    m.reset(r_n_m=(0.0, 0.0, -(h_rest + 0.1)))  # dropped from 10 cm
    for _ in range(300):
        m.step(idle)
    assert m.outputs().on_ground and m.outputs().altitude_m == pytest.approx(h_rest, abs=0.005)
    assert np.linalg.norm(m.x[6:12]) < 0.01
    # thrust 10 % above weight: lifts off
    tr = trim_hover(veh)
    up = tr.u.copy()
    up[:8] *= 1.10
    for _ in range(300):
        m.step(up)
    o = m.outputs()
    assert not o.on_ground and o.altitude_m > h_rest + 0.5 and o.h_hat_m > 0.5
    # thrust 5 % below weight: descends, touches down, comes to rest on the gear (3 s after the
    # touchdown: the heave mode on the gear, 1.5 Hz at damping ratio 0.3, has decayed to < 1e-3)
    down = tr.u.copy()
    down[:8] *= 0.95
    for _ in range(3000):
        if m.outputs().h_hat_m <= 0.0:
            break
        m.step(down)
    assert m.outputs().on_ground
    for _ in range(300):
        m.step(idle)
    o = m.outputs()
    assert o.on_ground and o.altitude_m == pytest.approx(h_rest, abs=0.01)
    assert abs(o.v_n_mps[2]) < 0.01


def test_actuator_limits_layout(veh):
    lo, hi, rate = actuator_limits(veh)
    assert lo.shape == hi.shape == rate.shape == (15,)
    assert np.all(hi[:8] * 8 == pytest.approx(10000.0))  # 10 kN total
    assert hi[8] == pytest.approx(math.pi / 2) and lo[8] == 0.0
    assert rate[8] == pytest.approx(math.radians(30.0), rel=1e-6)


def test_actuator_dynamics_rate_limit_and_bandwidth(veh):
    m = TiltwingModel(veh, 0.01)
    tr = trim_hover(veh)
    m.reset(r_n_m=(0, 0, -100.0), u=tr.u)
    cmd = tr.u.copy()
    cmd[8:10] = 0.0  # command cruise tilt: 90 deg at 30 deg/s takes 3 s
    for _ in range(100):
        m.step(cmd)
    lo, hi, rate = actuator_limits(veh)
    assert m.u_actual[8] == pytest.approx(hi[8] - rate[8] * 1.0, abs=1e-9)
    cmd = m.u_actual.copy()
    e0 = m.u_actual[10]
    cmd[10] = e0 + math.radians(1.0)  # small elevon step: first order, tau 50 ms, below the rate limit
    for _ in range(5):
        m.step(cmd)
    frac = (m.u_actual[10] - e0) / (cmd[10] - e0)
    assert frac == pytest.approx(1 - math.exp(-0.05 / veh.values["act.elevon_tau_s"]), rel=1e-9)


def test_aligned_tilt_option_moves_both_wings_to_the_mean(veh):
    aligned = veh.replace(**{"wing.tilt_aligned": True})
    tr = trim_hover(aligned)
    for v, expect_equal in ((aligned, True), (veh, False)):
        m = TiltwingModel(v, 0.01)
        m.reset(r_n_m=(0, 0, -100.0), u=tr.u)
        cmd = tr.u.copy()
        cmd[8], cmd[9] = math.radians(80.0), math.radians(60.0)
        for _ in range(200):
            m.step(cmd)
        if expect_equal:
            assert m.u_actual[8] == pytest.approx(math.radians(70.0), abs=1e-6)
            assert m.u_actual[9] == pytest.approx(m.u_actual[8], abs=1e-12)
        else:
            assert m.u_actual[8] == pytest.approx(math.radians(80.0), abs=1e-3)
            assert m.u_actual[9] == pytest.approx(math.radians(60.0), abs=1e-3)


def test_trim_table_prints_corridor_from_hover_to_70(capsys):
    from tiltwing_fdm.trim_table import main

    assert main(["--step", "35", "--theta-max-deg", "5"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[2:]]
    speeds = [float(r[0]) for r in rows]
    assert speeds == [0.0, 35.0, 70.0]
    tilts = [float(r[1]) for r in rows]
    assert tilts[0] == pytest.approx(90.0) and tilts[2] <= 12.0 and tilts[0] > tilts[1] > tilts[2]
    assert all(r[7] == "yes" for r in rows)
    lo, hi = float(rows[2][8]), float(rows[2][10])  # corridor at 70 m/s: "lo .. hi"
    assert lo <= tilts[2] <= hi


def test_trim_table_reports_bad_parameter_file(tmp_path, capsys):
    from tiltwing_fdm.trim_table import main

    bad = tmp_path / "a.yaml"
    bad.write_text("fdm:\n  ros__parameters:\n    mass_kg: -3.0\n")
    assert main(["--params", str(bad), "--no-corridor"]) == 2
    err = capsys.readouterr().err
    assert "mass_kg" in err and str(bad) in err
