"""Propulsion and strip aerodynamics (sec:config): momentum theory, lift slope, continuity."""

import math

import numpy as np
import pytest
from reference_models import coefficients, density, induced_velocity, isa, strip_force_w
from tiltwing_model.aero import AeroCoeffs

from tiltwing_fdm.model import force_model, forces_moments
from tiltwing_fdm.vehicle import load_vehicle


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def test_isa_sea_level_and_11km():
    rho, p, t, a = isa(0.0)
    assert (rho, p, t) == pytest.approx((1.225, 101325.0, 288.15), rel=1e-4)
    assert a == pytest.approx(340.29, abs=0.01)
    rho11, p11, t11, _ = isa(11000.0)
    assert (rho11, p11, t11) == pytest.approx((0.3639, 22632.0, 216.65), rel=1e-3)
    assert density(2000.0) == pytest.approx(isa(2000.0)[0], rel=1e-12)


@pytest.mark.parametrize("thrust", [50.0, 919.0, 1250.0])
def test_static_induced_velocity_is_sqrt_t_over_2_rho_a(thrust):
    rho, area = 1.225, math.pi * 0.7**2
    assert induced_velocity(thrust, 0.0, rho, area) == pytest.approx(math.sqrt(thrust / (2 * rho * area)), rel=1e-12)


@pytest.mark.parametrize("v0", [0.0, 5.0, 20.0, 60.0])
def test_induced_velocity_satisfies_momentum_balance(v0):
    """T = 2 rho A w (V0 + w): the mass flow through the disc times the far-wake velocity gain."""
    rho, area, thrust = 1.1, 1.5, 800.0
    w = induced_velocity(thrust, v0, rho, area)
    assert 2 * rho * area * w * (v0 + w) == pytest.approx(thrust, rel=1e-10)
    assert w > 0


def test_induced_velocity_in_descent_holds_hover_value_and_vanishes_without_thrust():
    rho, area = 1.2, 1.5
    assert induced_velocity(800.0, -4.0, rho, area) == pytest.approx(induced_velocity(800.0, 0.0, rho, area))
    assert induced_velocity(0.0, -6.0, rho, area) == 0.0
    assert induced_velocity(0.0, 30.0, rho, area) == 0.0


def test_station_uses_momentum_slipstream_over_its_strip(veh):
    """The fused station code equals thrust line + reaction torque + strip_force_w with the
    slipstream k w_i of induced_velocity, composed here by hand for a hover-like station."""
    fm = force_model(veh)
    p = veh.values
    thrust, tilt, de = 900.0, math.radians(80.0), 0.05
    u, w = 3.0, -1.0  # body velocity, no rotation
    rho = density(100.0)
    x, y, z = p["wing.front_x_m"], p["prop.y_m"][0], p["wing.front_z_m"]
    cd, sd = math.cos(tilt), math.sin(tilt)
    v0 = u * cd - w * sd
    wi = induced_velocity(thrust, v0, rho, veh.disc_area_m2)
    X, Z, M, _ = strip_force_w(
        u * cd - w * sd,
        u * sd + w * cd,
        p["prop.slipstream_factor"] * wi,
        p["prop.immersed_fraction"],
        de,
        rho,
        veh.strip_area_m2,
        p["wing.chord_m"],
        AeroCoeffs.from_vehicle(veh),
    )
    f = np.array([thrust * cd + X * cd + Z * sd, 0.0, -thrust * sd + Z * cd - X * sd])
    hub = np.array([x + p["prop.hub_offset_m"] * cd, y, z - p["prop.hub_offset_m"] * sd])
    axis = np.array([cd, 0.0, -sd])
    m = (
        np.cross(hub, thrust * axis)
        + np.cross([x, y, z], f - thrust * axis)
        + np.array([0.0, M, 0.0])
        - p["prop.spin"][0] * p["prop.torque_per_thrust_m"] * thrust * axis
    )
    got = fm.station(0, u, 0.0, w, 0.0, 0.0, 0.0, rho, thrust, tilt, de)
    assert np.allclose(got, [f[0], f[2], m[0], m[1], m[2]], rtol=1e-12, atol=1e-9)


def _lift_coefficient(veh, alpha, v=50.0, **kw):
    """C_L of the whole airframe from forces_moments (zero thrust, tilt 0), q S of both wings."""
    x = np.zeros(12)
    x[2] = -500.0
    x[6], x[8] = v * math.cos(alpha), v * math.sin(alpha)
    u = np.zeros(15)
    f, _ = forces_moments(x, u, veh)
    lift = f[0] * math.sin(alpha) - f[2] * math.cos(alpha)
    return lift / (0.5 * density(500.0) * v * v * 2 * veh.values["wing.span_m"] * veh.values["wing.chord_m"])


def test_clean_lift_slope_near_thin_airfoil_value_for_aspect_ratio(veh):
    """dC_L/d alpha of the wings in clean flow vs 2 pi AR / (AR + 2) (thin airfoil + lifting line)."""
    ar = veh.values["wing.span_m"] / veh.values["wing.chord_m"]
    h = math.radians(0.5)
    a = math.radians(3.0)
    slope = (_lift_coefficient(veh, a + h) - _lift_coefficient(veh, a - h)) / (2 * h)
    assert slope == pytest.approx(2 * math.pi * ar / (ar + 2), rel=0.05)
    # and zero lift near the section's zero-lift angle
    assert abs(_lift_coefficient(veh, veh.values["aero.alpha0_rad"])) < 0.01


def test_coefficients_stall_then_flat_plate(veh):
    c = AeroCoeffs.from_vehicle(veh)
    cl_max = max(coefficients(math.radians(a), 0.0, c)[0] for a in np.arange(0, 30, 0.25))
    assert 1.2 < cl_max < 1.8
    cl90, cd90, _ = coefficients(math.pi / 2, 0.0, c)
    assert abs(cl90) < 1e-9 and cd90 == pytest.approx(veh.values["aero.cd0"] + veh.values["aero.cd90"])
    cl45 = coefficients(math.pi / 4, 0.0, c)[0]
    assert cl45 == pytest.approx(veh.values["aero.cd90"] / 2, rel=1e-6)


def _sweep(veh, step_deg):
    """(f_x, f_z, m_y) of one strip of the model (tilt 0, no thrust, elevon 0.1 rad, strip at the
    CG) over alpha, and the same from the reference aero.strip_force_w."""
    fm = force_model(veh)
    sp = (0.0, 1.0, 0.0, 1.0, 0.0, 0.5, 0.0, 0.0, 0.1)
    out, ref = [], []
    for a in np.arange(-180.0, 180.0 + 1e-9, step_deg):
        ar = math.radians(a)
        u, w = 30.0 * math.cos(ar), 30.0 * math.sin(ar)
        f = fm.strip_loads(sp, u, 0.0, w, 0.0, 0.0, 0.0, 1.2)
        out.append((f[0], f[1], f[3]))
        ref.append(
            strip_force_w(
                u,
                w,
                0.0,
                veh.values["prop.immersed_fraction"],
                0.1,
                1.2,
                veh.strip_area_m2,
                veh.values["wing.chord_m"],
                fm.coeffs,
            )[:3]
        )
    return np.array(out), np.array(ref)


def test_strip_force_continuous_over_full_alpha_sweep(veh):
    """No jumps from -180 to 180 deg: the largest change between neighbours scales with the step
    (a jump would not shrink) and the ends meet. The fused model code equals the reference."""
    (f1, r1), (f2, _) = _sweep(veh, 0.1), _sweep(veh, 0.05)
    scale = np.abs(f1).max(axis=0)
    assert np.allclose(f1, r1, rtol=1e-12, atol=1e-9 * scale.max())
    d1 = np.abs(np.diff(f1, axis=0)).max(axis=0) / scale
    d2 = np.abs(np.diff(f2, axis=0)).max(axis=0) / scale
    assert np.all(d1 < 0.06)
    assert np.all(d2 / d1 < 0.6)
    assert np.allclose(f1[0], f1[-1], atol=1e-9 * scale.max())


def test_airbrake_is_pure_drag_q_s_cw_sin(veh):
    x = np.zeros(12)
    x[2], x[6] = -300.0, 40.0
    u0 = np.zeros(15)
    u1 = u0.copy()
    u1[14] = math.radians(40.0)
    f0, m0 = forces_moments(x, u0, veh)
    f1, m1 = forces_moments(x, u1, veh)
    q = 0.5 * density(300.0) * 40.0**2
    expected = q * veh.values["airbrake.area_m2"] * veh.values["airbrake.cw"] * math.sin(u1[14])
    assert f1[0] - f0[0] == pytest.approx(-expected, rel=1e-9)
    assert abs(f1[2] - f0[2]) < 1e-9 and np.allclose(m1, m0)


def test_reaction_torques_cancel_and_differential_thrust_yaws_in_hover(veh):
    x = np.zeros(12)
    x[2] = -100.0
    u = np.zeros(15)
    u[8:10] = math.pi / 2
    u[:8] = 900.0
    _, m = forces_moments(x, u, veh)
    assert abs(m[2]) < 1e-6 and abs(m[0]) < 1e-6
    spin = np.array(veh.values["prop.spin"], dtype=float)
    u2 = u.copy()
    u2[:8] += 50.0 * spin  # more thrust on the + spinning props, same total
    f2, m2 = forces_moments(x, u2, veh)
    # reaction torque -spin k T along the thrust axis (up = -z): yaw moment + k * 50 * 8
    assert m2[2] == pytest.approx(veh.values["prop.torque_per_thrust_m"] * 50.0 * 8, rel=1e-6)
    # roll cancels exactly; pitch changes only by the strips' nonlinearity in T (second order)
    assert abs(m2[0] - m[0]) < 1e-6 and abs(m2[1] - m[1]) < 1.0


def test_loads_finite_and_bounded_over_random_states_and_inputs(veh):
    """Anywhere in and beyond the envelope (any attitude, -30..100 m/s, rates, on or below the
    ground, actuators anywhere in their limits) the loads stay finite and of physical size."""
    from tiltwing_model.limits import actuator_limits

    rng = np.random.default_rng(3)
    lo, hi, _ = actuator_limits(veh)
    for _ in range(400):
        x = np.concatenate(
            [
                rng.uniform(-50, 50, 2),
                [rng.uniform(-300.0, 0.5)],
                rng.uniform(-math.pi, math.pi, 3) * [1, 0.45, 1],
                rng.uniform(-30, 100, 3) * [1, 0.3, 0.3],
                rng.uniform(-2, 2, 3),
            ]
        )
        u = rng.uniform(lo, hi)
        if rng.random() < 0.2:
            u[:8] = 0.0
        f, m = forces_moments(x, u, veh)
        assert np.all(np.isfinite(f)) and np.all(np.isfinite(m))
        q_max = 0.5 * 1.3 * (np.linalg.norm(x[6:9]) + 3 * np.linalg.norm(x[9:12]) + 60.0) ** 2
        assert np.linalg.norm(f) < 8 * 1250 + 5 * q_max * 20.0 + 1e6 * max(0.0, x[2] + 1.0)
