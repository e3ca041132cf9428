"""The float kinematics of the hybrid NDI (ndi.py, with the rotations of tiltwing_common.frames)
against independent statements: the Euler-rate matrices (eq:sys6dof kinematics) and numpy's cross
product and matrix products, on random attitudes, rates and inertias (the frames themselves are
checked against scipy in test/common/test_frames.py)."""

from __future__ import annotations

import numpy as np

from tiltwing_common.frames import b_from_c, c_from_b, euler_rates
from tiltwing_fcs import ndi


def _cases(n=200):
    rng = np.random.default_rng(11)
    for _ in range(n):
        phi, th = rng.uniform(-1.2, 1.2, 2)
        J = np.diag([1000.0, 1500.0, 2000.0]) + rng.normal(size=(3, 3)) * 30.0
        yield phi, th, rng.normal(size=3), rng.normal(size=3), rng.normal(size=3), J + J.T


def test_frame_rotations_and_gravity():
    for phi, th, v, w, _, _ in _cases():
        np.testing.assert_allclose(b_from_c(phi, th, c_from_b(phi, th, v)), v, atol=1e-12)
        g_b = b_from_c(phi, th, (0.0, 0.0, 9.81))
        np.testing.assert_allclose(ndi.gravity_b(phi, th, 9.81), g_b, atol=1e-12)
        np.testing.assert_allclose(
            ndi.specific_force_measured(w, v, w, g_b), w + np.cross(v, w) - np.asarray(g_b), atol=1e-12
        )


def test_euler_rates_moment_and_deficit_match_the_matrix_forms():
    for phi, th, om, tdd, dm, J in _cases():
        W = ndi.euler_rate_matrix(phi, th)
        ed = W @ om
        np.testing.assert_allclose(euler_rates(phi, th, om), ed, atol=1e-12)
        wd = ndi.euler_rate_matrix_dot(phi, th, ed[0], ed[1])
        omega_dot = ndi.euler_rate_matrix_inv(phi, th) @ (tdd - wd @ om)
        m_d, o_d = ndi.desired_moment(tdd, [phi, th, 0.0], om, J)
        np.testing.assert_allclose(o_d, omega_dot, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(m_d, J @ omega_dot + np.cross(om, J @ om), rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(
            ndi.euler_accel_deficit(dm, [phi, th], np.linalg.inv(J)), W @ np.linalg.inv(J) @ dm, atol=1e-12
        )
