"""Rigid-body part of eq:sys6dof: invariants, closed forms, the model's v^C (eq:vc) and a JSBSim
cross-check."""

import math

import numpy as np
import pytest
from reference_models import rk4_step

from tiltwing_common.frames import c_from_b, rotation_nb_matrix
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.rigid_body import RigidBody
from tiltwing_fdm.vehicle import load_vehicle

J_TEST = np.array([[1400.0, 0.0, -150.0], [0.0, 1100.0, 0.0], [-150.0, 0.0, 2300.0]])


def _tumble(dt, t_end, omega0=(0.3, 0.2, 1.0), euler0=(0.17, 0.09, 0.5), J=J_TEST):
    rb = RigidBody(750.0, J, 0.0)
    x = [0.0, 0.0, 0.0, *euler0, 0.0, 0.0, 0.0, *omega0]
    f = lambda s: rb.derivative(s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))  # noqa: E731
    for _ in range(int(round(t_end / dt))):
        x = rk4_step(f, x, dt)
    return x


def _invariants(x, J=J_TEST):
    w = np.array(x[9:12])
    h_n = rotation_nb_matrix(x[3:6]) @ (J @ w)  # angular momentum in the inertial frame N
    return h_n, 0.5 * w @ J @ w


def test_torque_free_rotation_conserves_momentum_and_energy_to_rk4_order():
    x0 = [0.0, 0.0, 0.0, 0.17, 0.09, 0.5, 0.0, 0.0, 0.0, 0.3, 0.2, 1.0]
    h0, e0 = _invariants(x0)
    errs = []
    for dt in (0.02, 0.01):
        h, e = _invariants(_tumble(dt, 10.0))
        errs.append((np.linalg.norm(h - h0) / np.linalg.norm(h0), abs(e - e0) / e0))
    assert errs[1][0] < 1e-6 and errs[1][1] < 1e-6
    # fourth order: halving the step shrinks the drift by about 16
    assert errs[0][0] / errs[1][0] > 10.0 and errs[0][1] / errs[1][1] > 10.0


def test_free_fall_matches_closed_form():
    g = 9.81
    rb = RigidBody(750.0, J_TEST, g)
    euler = (0.3, -0.2, 1.1)
    v_b0 = np.array([20.0, -3.0, 4.0])
    x = [10.0, -5.0, -1000.0, *euler, *v_b0, 0.0, 0.0, 0.0]
    f = lambda s: rb.derivative(s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))  # noqa: E731
    t = 5.0
    for _ in range(500):
        x = rk4_step(f, x, 0.01)
    R = rotation_nb_matrix(euler)
    v_n0 = R @ v_b0
    r_exp = np.array([10.0, -5.0, -1000.0]) + v_n0 * t + 0.5 * np.array([0, 0, g]) * t * t
    v_b_exp = R.T @ (v_n0 + np.array([0, 0, g]) * t)
    assert np.allclose(x[0:3], r_exp, atol=1e-9)
    assert np.allclose(x[6:9], v_b_exp, atol=1e-9)
    assert np.allclose(x[3:6], euler, atol=1e-12)


def test_model_outputs_v_c_and_load_factor():
    from tiltwing_fdm.trim import trim_hover

    v = load_vehicle()
    tr = trim_hover(v)
    m = TiltwingModel(v, 0.01)
    m.reset(r_n_m=(0, 0, -100.0), euler_rad=(0.0, 0.0, 0.7), u=tr.u)
    o = m.outputs()
    # eq:loadfactor: n = (v_dot + omega x v - g_B) / g with v_dot = 0, v = omega = 0 in trimmed
    # hover: n = (0, 0, -1) (the thrust holding the aircraft up points up, z down); trim residual 1e-6
    assert np.allclose(o.n_b, [0.0, 0.0, -1.0], atol=1e-6)
    assert not o.on_ground and o.h_hat_m == pytest.approx(99.0, abs=1e-9)
    m.reset(
        r_n_m=(0, 0, -100.0),
        euler_rad=(0.2, 0.1, 0.7),
        v_b_mps=(3.0, 1.0, -0.5),
        omega_b_radps=(0.1, -0.05, 0.2),
        u=tr.u,
    )
    o = m.outputs()
    assert np.allclose(o.v_c_mps, c_from_b(0.2, 0.1, (3.0, 1.0, -0.5)), atol=1e-12)
    assert np.allclose(
        o.v_b_dot_mps2,
        o.n_b * v.g_mps2 + rotation_nb_matrix(o.euler_rad).T @ [0, 0, v.g_mps2] - np.cross(o.omega_b_radps, o.v_b_mps),
        atol=1e-9,
    )


JSB_XML = """<?xml version="1.0"?>
<fdm_config name="ball" version="2.0" release="ALPHA">
  <metrics>
    <wingarea unit="M2"> 1.0 </wingarea> <wingspan unit="M"> 1.0 </wingspan> <chord unit="M"> 1.0 </chord>
    <location name="AERORP" unit="M"> <x>0</x><y>0</y><z>0</z> </location>
    <location name="EYEPOINT" unit="M"> <x>0</x><y>0</y><z>0</z> </location>
    <location name="VRP" unit="M"> <x>0</x><y>0</y><z>0</z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="KG*M2"> {jxx} </ixx> <iyy unit="KG*M2"> {jyy} </iyy> <izz unit="KG*M2"> {jzz} </izz>
    <ixz unit="KG*M2"> {ixz} </ixz>
    <emptywt unit="KG"> 750 </emptywt>
    <location name="CG" unit="M"> <x>0</x><y>0</y><z>0</z> </location>
  </mass_balance>
  <ground_reactions/> <propulsion/> <aerodynamics/>
</fdm_config>
"""


def test_torque_free_tumble_agrees_with_jsbsim(tmp_path):
    """A body with no aerodynamics, propulsion or gear in JSBSim (its own integrators, WGS84
    Earth) against RigidBody/RK4. JSBSim's <ixz> enters its inertia matrix with the opposite sign
    of the J_xz used here (J = [[Jxx, 0, -Jxz], ...]), so ixz = -J_xz."""
    jsbsim = pytest.importorskip("jsbsim")
    d = tmp_path / "aircraft" / "ball"
    d.mkdir(parents=True)
    (d / "ball.xml").write_text(JSB_XML.format(jxx=J_TEST[0, 0], jyy=J_TEST[1, 1], jzz=J_TEST[2, 2], ixz=J_TEST[0, 2]))
    f = jsbsim.FGFDMExec(str(tmp_path), None)
    f.set_debug_level(0)
    f.load_model("ball")
    euler0, omega0 = (0.17, 0.09, 0.5), (0.3, 0.2, 1.0)
    f["ic/h-sl-ft"] = 30000.0
    f["ic/phi-deg"], f["ic/theta-deg"], f["ic/psi-true-deg"] = (math.degrees(a) for a in euler0)
    f["ic/p-rad_sec"], f["ic/q-rad_sec"], f["ic/r-rad_sec"] = omega0
    f.set_dt(0.002)
    f.run_ic()
    for _ in range(2500):
        f.run()
    js_w = np.array([f["velocities/pi-rad_sec"], f["velocities/qi-rad_sec"], f["velocities/ri-rad_sec"]])
    js_e = np.array([f["attitude/phi-rad"], f["attitude/theta-rad"], f["attitude/psi-rad"]])
    x = _tumble(0.01, 5.0, omega0, euler0)
    # Earth rotation (7.3e-5 rad/s) and JSBSim's multistep integrators bound the agreement
    assert np.allclose(x[9:12], js_w, atol=2e-3)
    d_e = np.array(x[3:6]) - js_e
    d_e[2] = (d_e[2] + math.pi) % (2 * math.pi) - math.pi
    assert np.all(np.abs(d_e) < 2e-3)
    # and the tumble is far from trivial: the rates changed by much more than the tolerance
    assert np.linalg.norm(js_w - omega0) > 0.1
