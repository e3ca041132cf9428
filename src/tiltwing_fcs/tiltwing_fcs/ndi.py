"""Hybrid nonlinear dynamic inversion of the velocity and angular-rate dynamics (sec:fdm, fig:cascade).

Both loops are inverted together into the pseudo-controls nu = [f_x, f_z, m_x, m_y, m_z] (body B,
N and N m); the allocation maps their change onto the actuators.

Velocity loop, INCREMENTAL (measured specific force; robust to the strip-model aerodynamics):
    a_C  = v_dot_ref + K_v (v_ref - v^C) + K_i int(v_ref - v^C)       (control frame C, eq:vc)
    s_C  = a_C + omega_C x v^C - g e_z,   omega_C = (0, 0, psi_dot)      (C turns with the heading)
    s_B  = R_BC s_C                                                      (required specific force)
    delta f = m s_B - f_now,  s_B,meas = v_dot^B + omega^B x v^B - R_BN g         (eq:sys6dof_v)
    f_now = f_model(x, u) + LP_tau(m s_B,meas - f_model(x, u))  (controller_kernels.force_now; tau = 0:
    f_now = m s_B,meas, the purely incremental form)
Only x and z are allocated; body y is reached through roll (the lateral loop adds a roll
correction from the v^C_y error in hover, see Controller).

Angular-rate loop, MODEL-BASED (onboard model moments at the actual actuators; there is no
measured angular acceleration in AircraftOutputs):
    Theta_ddot_d = Theta_ddot_ref + K_d (Theta_dot_ref - Theta_dot) + K_p (Theta_ref - Theta)
    omega_dot_d  = R_PhiB^-1 (Theta_ddot_d - R_PhiB_dot omega^B)          (kinematics of eq:sys6dof)
    m_d = J omega_dot_d + omega^B x J omega^B,   delta m = m_d - m_model(x, u_actual)
SI units, radians; Euler angles 3-2-1 (phi, theta, psi).
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_common.frames import b_from_c, euler_rates


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """R_PhiB (Theta_dot = R_PhiB omega^B) for 3-2-1 Euler angles, 3x3."""
    cf, sf, ct, tt = math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta)
    return np.array([[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct, cf / ct]])


def euler_rate_matrix_inv(phi: float, theta: float) -> np.ndarray:
    """R_PhiB^-1 (omega^B = R_PhiB^-1 Theta_dot), 3x3."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return np.array([[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]])


def euler_rate_matrix_dot(phi: float, theta: float, phi_dot: float, theta_dot: float) -> np.ndarray:
    """d/dt R_PhiB for Euler rates phi_dot, theta_dot (rad/s), 3x3."""
    cf, sf, ct, tt = math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta)
    sec2 = 1.0 / (ct * ct)
    d_phi = np.array([[0.0, cf * tt, -sf * tt], [0.0, -sf, -cf], [0.0, cf / ct, -sf / ct]])
    d_th = np.array([[0.0, sf * sec2, cf * sec2], [0.0, 0.0, 0.0], [0.0, sf * tt / ct, cf * tt / ct]])
    return d_phi * phi_dot + d_th * theta_dot


def cross(a, b) -> tuple:
    """a x b for 3-vectors (plain floats; np.cross on 3-vectors costs far more than the arithmetic)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _mat_vec(M, v) -> tuple:
    """M v for a 3x3 nested sequence M and a 3-vector v, plain floats."""
    return tuple(row[0] * v[0] + row[1] * v[1] + row[2] * v[2] for row in M)


def _rows(M):
    return M.tolist() if isinstance(M, np.ndarray) else M


def specific_force_measured(v_b_dot, omega_b, v_b, g_b) -> tuple:
    """Non-gravitational body acceleration f^B / m from eq:sys6dof_v, m/s^2: g times the load
    factor n^B of eq:loadfactor (tiltwing_common.load_factor.load_factor_b), here in plain floats
    for the controller's step."""
    c = cross(omega_b, v_b)
    return (v_b_dot[0] + c[0] - g_b[0], v_b_dot[1] + c[1] - g_b[1], v_b_dot[2] + c[2] - g_b[2])


def gravity_b(phi: float, theta: float, g: float) -> tuple:
    """g^B = R_BN (0, 0, g) for 3-2-1 Euler angles (heading drops out), m/s^2."""
    ct = math.cos(theta)
    return (-g * math.sin(theta), g * math.sin(phi) * ct, g * math.cos(phi) * ct)


def required_specific_force_b(a_c, v_c, psi_dot: float, phi: float, theta: float, g: float) -> tuple:
    """s_B = R_BC (a_C + omega_C x v^C - g e_z): body specific force (m/s^2) that gives the
    control-frame acceleration a_C (m/s^2) with the frame turning at psi_dot (rad/s)."""
    s_c = (a_c[0] - psi_dot * v_c[1], a_c[1] + psi_dot * v_c[0], a_c[2] - g)
    return b_from_c(phi, theta, s_c)


def desired_moment(theta_ddot_d, euler, omega_b, J) -> tuple:
    """(m_d (N m), omega_dot_d (rad/s^2)) in B for the desired Euler accelerations (rad/s^2);
    J the 3x3 inertia (kg m^2). Plain floats: omega_dot_d = R_PhiB^-1 (Theta_ddot_d - R_PhiB_dot omega^B)."""
    phi, th = float(euler[0]), float(euler[1])
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
    tt, sec2 = st / ct, 1.0 / (ct * ct)
    p, q, r = omega_b
    e_dot0, e_dot1 = p + (sf * q + cf * r) * tt, cf * q - sf * r  # phi_dot, theta_dot
    # R_PhiB_dot omega^B, R_PhiB_dot = d/dphi R_PhiB phi_dot + d/dtheta R_PhiB theta_dot
    w0 = (cf * q - sf * r) * tt * e_dot0 + (sf * q + cf * r) * sec2 * e_dot1
    w1 = (-sf * q - cf * r) * e_dot0
    w2 = (cf * q - sf * r) / ct * e_dot0 + (sf * q + cf * r) * tt / ct * e_dot1
    a0, a1, a2 = theta_ddot_d[0] - w0, theta_ddot_d[1] - w1, theta_ddot_d[2] - w2
    omega_dot_d = (a0 - st * a2, cf * a1 + sf * ct * a2, -sf * a1 + cf * ct * a2)  # R_PhiB^-1 (...)
    J = _rows(J)
    jw, jwd = _mat_vec(J, omega_b), _mat_vec(J, omega_dot_d)
    c = cross(omega_b, jw)
    return (jwd[0] + c[0], jwd[1] + c[1], jwd[2] + c[2]), omega_dot_d


def euler_accel_deficit(dm_b, euler, J_inv) -> tuple:
    """Euler-angle acceleration (rad/s^2) a moment shortfall dm_b (N m) costs: R_PhiB J^-1 dm."""
    return euler_rates(float(euler[0]), float(euler[1]), _mat_vec(_rows(J_inv), dm_b))
