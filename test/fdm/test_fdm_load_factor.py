"""n^B of eq:loadfactor (d/dt in the inertial sense: the specific force an accelerometer feels)
against hand-derived values, and the fdm's n_b, the envelope check and the message conversion
against that one definition (tiltwing_common.load_factor)."""

import math

import numpy as np
import pytest

from tiltwing_common.frames import G_MPS2
from tiltwing_common.load_factor import gravity_b, load_factor_b, v_b_dot_from_load_factor
from tiltwing_common.state_convert import state_cdr_to_outputs, state_msg_to_outputs
from tiltwing_eval.envelope import specific_force_g
from tiltwing_fdm.model import TiltwingModel, force_model
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import load_vehicle

# closed forms evaluated in float64: agreement to round-off (a few 1e-16 relative, bound 1e-12)
EXACT = 1e-12


def test_hover_at_rest_feels_one_g_up():
    """At rest (v = omega = dv/dt = 0) the support carries the weight: n^B = (0, 0, -1) in FRD
    (z down), for any heading."""
    for psi in (0.0, 1.3, -2.9):
        n = load_factor_b([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, psi])
        np.testing.assert_allclose(n, [0.0, 0.0, -1.0], atol=EXACT)


@pytest.mark.parametrize("phi_deg, v_mps", [(14.0, 51.0), (30.0, 50.0), (45.0, 20.0)])
def test_steady_coordinated_turn_has_no_lateral_load(phi_deg, v_mps):
    """Level turn at bank phi, speed V, turn rate psi_dot = g tan(phi)/V (coordinated), v^B and
    omega^B constant in B (dv^B/dt = 0): omega^B = psi_dot (0, sin phi, cos phi), so
    omega x v^B = (0, g sin phi, -g sin phi tan phi) and n^B = (0, 0, -1/cos phi) by hand."""
    phi = math.radians(phi_deg)
    psi_dot = G_MPS2 * math.tan(phi) / v_mps
    omega = [0.0, psi_dot * math.sin(phi), psi_dot * math.cos(phi)]
    n = load_factor_b([0.0, 0.0, 0.0], omega, [v_mps, 0.0, 0.0], [phi, 0.0, 0.4])
    np.testing.assert_allclose(n, [0.0, 0.0, -1.0 / math.cos(phi)], atol=EXACT)
    # the body-frame derivative alone (no omega x v) would show -sin(phi) sideways
    n_body_only = (np.zeros(3) - gravity_b([phi, 0.0, 0.4])) / G_MPS2
    assert n_body_only[1] == pytest.approx(-math.sin(phi), abs=EXACT)


def test_steady_pull_up_adds_v_q_over_g():
    """Wings level at the bottom of a loop (theta = 0), speed V, pitch rate q, dv^B/dt = 0:
    omega x v^B = (0, 0, -V q), so n^B = (0, 0, -(1 + V q / g))."""
    v, q = 40.0, 0.1
    n = load_factor_b([0.0, 0.0, 0.0], [0.0, q, 0.0], [v, 0.0, 0.0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(n, [0.0, 0.0, -(1.0 + v * q / G_MPS2)], atol=EXACT)


def test_stacks_and_inverse():
    rng = np.random.default_rng(3)
    vd, w, v, e = (rng.normal(size=(5, 3)) for _ in range(4))
    n = load_factor_b(vd, w, v, e)
    for k in range(5):  # a stack is its rows
        np.testing.assert_allclose(n[k], load_factor_b(vd[k], w[k], v[k], e[k]), atol=EXACT)
    np.testing.assert_allclose(v_b_dot_from_load_factor(n, w, v, e), vd, atol=EXACT)


def _states():
    """(model, u): trimmed hover and cruise, then set off trim (rates, sideslip, bank) so that
    every term of eq:sys6dof_v is non-zero."""
    v = load_vehicle()
    hover, cruise = trim_hover(v), trim_cruise(v, 50.0)
    out = []
    for tr, v_b in ((hover, (2.0, -1.0, 0.5)), (cruise, (50.0, 3.0, 2.0))):
        m = TiltwingModel(v, 0.01)
        m.reset(
            r_n_m=(0.0, 0.0, -150.0),
            euler_rad=(0.35, 0.05, 0.7),
            v_b_mps=v_b,
            omega_b_radps=(0.05, -0.03, 0.12),
            u=tr.u,
        )
        out.append(m)
    return v, out


def test_fdm_n_b_is_the_aerodynamic_and_thrust_force_over_weight():
    """The fdm's n_b (compiled copy in kernels.outputs_vector) equals f^B / (m g), the
    non-gravitational body loads of eq:sys6dof_v per weight, and the one definition
    load_factor_b of the logged dv^B/dt, omega^B, v^B, Euler angles (off-trim states, so
    omega x v is not small). Tolerance: the two paths round differently, 1e-9 g."""
    veh, models = _states()
    for m in models:
        o = m.outputs()
        x12 = np.concatenate((o.r_n_m, o.euler_rad, o.v_b_mps, o.omega_b_radps))
        f_b, _, _ = force_model(veh).loads(x12, o.actuators)
        np.testing.assert_allclose(o.n_b, np.asarray(f_b) / (veh.mass_kg * G_MPS2), atol=1e-9)
        np.testing.assert_allclose(
            o.n_b, load_factor_b(o.v_b_dot_mps2, o.omega_b_radps, o.v_b_mps, o.euler_rad), atol=1e-9
        )
        assert np.linalg.norm(np.cross(o.omega_b_radps, o.v_b_mps)) > 0.1  # the term is 1e8 x the tolerance
        traj = {
            "y.v_b_dot_mps2": o.v_b_dot_mps2[None],
            "y.omega_b_radps": o.omega_b_radps[None],
            "y.v_b_mps": o.v_b_mps[None],
            "y.euler_rad": o.euler_rad[None],
        }
        np.testing.assert_allclose(specific_force_g(traj)[0], o.n_b, atol=1e-9)
    assert veh.g_mps2 == G_MPS2  # one g: the model's gravity is the unit of n^B


def test_message_conversion_recovers_dv_dt_with_the_rotation_term():
    """AircraftState carries n^B, not dv^B/dt: state_msg_to_outputs and state_cdr_to_outputs
    rebuild dv^B/dt by the inverse of the same definition (round-off of the message's float64
    fields: 1e-9 m/s^2)."""
    from tiltwing_common.state_convert import outputs_to_state_cdr, outputs_to_state_msg

    _, models = _states()
    for m in models:
        o = m.outputs()
        back = state_msg_to_outputs(outputs_to_state_msg(o, 1.5))
        np.testing.assert_allclose(back.v_b_dot_mps2, o.v_b_dot_mps2, atol=1e-9)
        _, _, raw = state_cdr_to_outputs(outputs_to_state_cdr(o, 1, 500_000_000))
        np.testing.assert_allclose(raw.v_b_dot_mps2, o.v_b_dot_mps2, atol=1e-9)
