"""Hybrid nonlinear dynamic inversion of the velocity and angular-rate dynamics (sec:fdm, fig:cascade).

Both loops are inverted together into the pseudo-controls nu = [f_x, f_z, m_x, m_y, m_z] (body B,
N and N m); the allocation maps their change onto the actuators.

Velocity loop, INCREMENTAL (measured specific force; robust to the strip-model aerodynamics):
    a_C  = v_dot_ref + K_v (v_ref - v^C) + K_i int(v_ref - v^C)       (control frame C, eq:vc)
    s_C  = a_C + omega_C x v^C - g e_z,   omega_C = (0, 0, psi_dot)      (C turns with the heading)
    s_B  = R_BC s_C                                                      (required specific force)
    delta f = m (s_B - s_B,meas),  s_B,meas = v_dot^B + omega^B x v^B - R_BN g   (eq:sys6dof_v)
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


def r_cb(phi: float, theta: float) -> np.ndarray:
    """R_CB of eq:vc (v^C = R_CB v^B): rotation by roll and pitch, 3x3."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return np.array([[ct, sf * st, cf * st], [0.0, cf, -sf], [-st, sf * ct, cf * ct]])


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
    d_th = np.array([[0.0, sf * sec2, cf * sec2], [0.0, 0.0, 0.0],
                     [0.0, sf * tt / ct, cf * tt / ct]])
    return d_phi * phi_dot + d_th * theta_dot


def cross(a, b) -> np.ndarray:
    """a x b for 3-vectors (plain floats; np.cross costs ~10 us per call on 3-vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def specific_force_measured(v_b_dot, omega_b, v_b, g_b) -> np.ndarray:
    """Non-gravitational body acceleration f^B / m from eq:sys6dof_v, m/s^2."""
    return np.asarray(v_b_dot) + cross(omega_b, v_b) - np.asarray(g_b)


def required_specific_force_b(a_c: np.ndarray, v_c: np.ndarray, psi_dot: float, phi: float,
                              theta: float, g: float) -> np.ndarray:
    """s_B = R_BC (a_C + omega_C x v^C - g e_z): body specific force (m/s^2) that gives the
    control-frame acceleration a_C (m/s^2) with the frame turning at psi_dot (rad/s)."""
    s_c = np.array([a_c[0] - psi_dot * v_c[1], a_c[1] + psi_dot * v_c[0], a_c[2] - g])
    return r_cb(phi, theta).T @ s_c


def desired_moment(theta_ddot_d: np.ndarray, euler: np.ndarray, omega_b: np.ndarray,
                   J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(m_d (N m), omega_dot_d (rad/s^2)) in B for the desired Euler accelerations (rad/s^2)."""
    phi, th = float(euler[0]), float(euler[1])
    W = euler_rate_matrix(phi, th)
    e_dot = W @ omega_b
    w_dot = euler_rate_matrix_dot(phi, th, e_dot[0], e_dot[1])
    omega_dot_d = euler_rate_matrix_inv(phi, th) @ (theta_ddot_d - w_dot @ omega_b)
    return J @ omega_dot_d + cross(omega_b, J @ omega_b), omega_dot_d


def euler_accel_deficit(dm_b: np.ndarray, euler: np.ndarray, J_inv: np.ndarray) -> np.ndarray:
    """Euler-angle acceleration (rad/s^2) a moment shortfall dm_b (N m) costs: R_PhiB J^-1 dm."""
    return euler_rate_matrix(float(euler[0]), float(euler[1])) @ (J_inv @ dm_b)
