"""tiltwing_common.frames against independent statements: scipy's rotations for R_NB, eq:vc and
the quaternion, hand-derived Euler rates, and the ROS axis conventions (REP 103)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tiltwing_common.frames import (
    ENU_FROM_NED,
    FLU_FROM_FRD,
    G_MPS2,
    b_from_c,
    c_from_b,
    euler_rates,
    euler_rates_stack,
    quaternion_xyzw,
    rotation_nb,
    rotation_nb_matrix,
    wrap_pi,
)

EULERS = [(0.0, 0.0, 0.0), (0.4, 0.2, 2.0), (-0.7, -0.5, -1.0), (0.1, 1.2, 0.3), (2.5, -0.3, -2.9)]


def _r_nb_scipy(euler):
    """R_NB of 3-2-1 Euler angles: yaw psi about z, then pitch theta about y, then roll phi about x."""
    return Rotation.from_euler("ZYX", [euler[2], euler[1], euler[0]])


def test_g_is_the_papers():
    assert G_MPS2 == 9.81  # tab:nomenclature; the ISA's g_0 = 9.80665 is the atmosphere's own


def test_wrap_pi_is_half_open_and_keeps_the_angle():
    rng = np.random.default_rng(3)
    for a in rng.uniform(-50.0, 50.0, 200):
        w = wrap_pi(a)
        assert -math.pi <= w < math.pi
        # the same angle: a multiple of 2 pi apart (1e-9 rad: round-off of the modulo at |a| ~ 50)
        k = (a - w) / (2.0 * math.pi)
        assert abs(k - round(k)) < 1e-9
    assert wrap_pi(math.pi) == pytest.approx(-math.pi) and wrap_pi(-math.pi) == pytest.approx(-math.pi)
    assert wrap_pi(0.3) == pytest.approx(0.3, abs=1e-15)


@pytest.mark.parametrize("euler", EULERS)
def test_rotation_nb_is_scipys_321_rotation(euler):
    np.testing.assert_allclose(rotation_nb_matrix(euler), _r_nb_scipy(euler).as_matrix(), atol=1e-12)
    assert rotation_nb(*euler) == tuple(rotation_nb_matrix(euler).ravel())


@pytest.mark.parametrize("euler", EULERS)
def test_control_frame_is_the_body_rotated_back_by_roll_and_pitch(euler):
    """eq:vc: v^C is v^N rotated back by the heading only (independent rotation via scipy); b_from_c
    undoes it."""
    v_b = np.array([30.0, -4.0, 2.5])
    v_c_ref = Rotation.from_euler("Z", euler[2]).inv().apply(_r_nb_scipy(euler).apply(v_b))
    v_c = c_from_b(euler[0], euler[1], v_b)
    np.testing.assert_allclose(v_c, v_c_ref, atol=1e-12)
    np.testing.assert_allclose(b_from_c(euler[0], euler[1], v_c), v_b, atol=1e-12)


def test_euler_rates_of_a_level_turn_and_a_pure_roll():
    """A level turn at bank phi and heading rate r_dot has omega^B = (0, r_dot sin phi, r_dot cos phi)
    and only psi_dot = r_dot; a pure roll rate is phi_dot alone. The stack form gives the same."""
    phi = math.radians(30.0)
    r_dot = 0.1  # heading rate of a level turn, rad/s
    omega = np.array([[0.0, r_dot * math.sin(phi), r_dot * math.cos(phi)], [0.2, 0.0, 0.0]])
    euler = np.array([[phi, 0.0, 0.0], [0.0, 0.0, 0.0]])
    rates = euler_rates_stack(euler, omega)
    np.testing.assert_allclose(rates[0], [0.0, 0.0, r_dot], atol=1e-12)
    np.testing.assert_allclose(rates[1], [0.2, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(euler_rates(phi, 0.0, omega[0]), rates[0], atol=1e-15)


def test_euler_rates_are_the_derivative_of_the_attitude():
    """Theta_dot from omega^B reproduces R_NB(t + h) = R_NB(t) exp(omega^B x h) to first order
    (central difference over h = 1e-6 s: error of order h^2, far below 1e-6)."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        e = rng.uniform([-1.0, -1.2, -3.0], [1.0, 1.2, 3.0])
        w = rng.normal(size=3)
        h = 1e-6
        R = _r_nb_scipy(e)
        e_plus = R * Rotation.from_rotvec(w * h)
        e_minus = R * Rotation.from_rotvec(-w * h)
        zyx_p, zyx_m = e_plus.as_euler("ZYX"), e_minus.as_euler("ZYX")
        num = np.array([wrap_pi(zyx_p[2 - i] - zyx_m[2 - i]) for i in range(3)]) / (2 * h)
        np.testing.assert_allclose(euler_rates(e[0], e[1], w), num, atol=1e-6)
        np.testing.assert_allclose(euler_rates_stack(e[None], w[None])[0], euler_rates(e[0], e[1], w), atol=1e-15)


def test_ros_axes():
    """REP 103: ENU world (x east, y north, z up), FLU body (x forward, y left, z up)."""
    north, east, down = np.eye(3)
    np.testing.assert_array_equal(ENU_FROM_NED @ north, [0, 1, 0])
    np.testing.assert_array_equal(ENU_FROM_NED @ east, [1, 0, 0])
    np.testing.assert_array_equal(ENU_FROM_NED @ down, [0, 0, -1])
    np.testing.assert_array_equal(FLU_FROM_FRD @ [1.0, 2.0, 3.0], [1.0, -2.0, -3.0])
    np.testing.assert_array_equal(ENU_FROM_NED @ ENU_FROM_NED, np.eye(3))  # each its own inverse
    np.testing.assert_array_equal(FLU_FROM_FRD @ FLU_FROM_FRD, np.eye(3))


@pytest.mark.parametrize("euler", EULERS + [(math.pi, 0.0, 0.0), (0.0, 0.0, math.pi), (math.pi / 2, 0.0, math.pi)])
def test_quaternion_of_a_rotation_matrix_is_scipys(euler):
    """quaternion_xyzw on every branch of Shepperd's method (trace > 0 and each largest diagonal),
    equal to scipy's up to the sign of q (the same rotation)."""
    R = rotation_nb_matrix(euler)
    q = np.array(quaternion_xyzw(R))
    ref = Rotation.from_matrix(R).as_quat()  # (x, y, z, w)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-12)
    assert min(np.linalg.norm(q - ref), np.linalg.norm(q + ref)) < 1e-12
