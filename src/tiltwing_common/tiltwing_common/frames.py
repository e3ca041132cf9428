"""Frames, rotations and constants shared by every package: the one place for each of them.

Frames (the paper's, sec:fdm): N = North-East-Down (the earth frame, flat earth), B = body
Forward-Right-Down (x forward, y right, z down), C = control frame of eq:vc (heading-aligned:
x forward-horizontal, y right-horizontal, z down). Euler angles (phi, theta, psi) are 3-2-1 from
N to B. ROS (REP 103) uses East-North-Up for the world and Forward-Left-Up for the body; the
conversions at that edge are ENU_FROM_NED and FLU_FROM_FRD (each its own inverse).

* G_MPS2: the g of the paper's nomenclature (tab:nomenclature), 9.81 m/s^2: the gravitational
  acceleration of the flight dynamics and the control laws and the unit of the load factor n^B
  (tiltwing_common.load_factor). The ISA of the flight dynamics keeps its own defining constant
  g_0 = 9.80665 m/s^2 of the barometric formula, which is part of the atmosphere's definition.
* wrap_pi: an angle in [-pi, pi).
* rotation_nb / rotation_nb_matrix: R_NB (B to N) of the Euler angles (kinematics of eq:sys6dof).
* c_from_b / b_from_c: R_CB of eq:vc, the body frame rotated back by roll and pitch (v^C = R_CB
  v^B), and its transpose.
* euler_rates / euler_rates_stack: Theta_dot = R_PhiB omega^B, the attitude kinematics of
  eq:sys6dof (3-2-1 Euler angles).
* quaternion_xyzw: the unit quaternion of a rotation matrix (for the ROS edge).

Pure Python on floats where the controller calls per step (tuples: math on floats costs far
less than numpy on 3-vectors), numpy for stacks and matrices; SI units, radians. No rclpy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = [
    "G_MPS2",
    "ENU_FROM_NED",
    "FLU_FROM_FRD",
    "wrap_pi",
    "rotation_nb",
    "rotation_nb_matrix",
    "c_from_b",
    "b_from_c",
    "euler_rates",
    "euler_rates_stack",
    "quaternion_xyzw",
]

G_MPS2 = 9.81  # g of tab:nomenclature, m/s^2; 1 g of AircraftState.n_b

# NED -> ENU (swap north and east, flip down): r^ENU = ENU_FROM_NED r^N; its own inverse
ENU_FROM_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
# FRD -> FLU (flip right and down): v^FLU = FLU_FROM_FRD v^B; its own inverse
FLU_FROM_FRD = np.diag([1.0, -1.0, -1.0])


def wrap_pi(a: float) -> float:
    """Angle a (rad) wrapped to [-pi, pi) (pi itself maps to -pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def rotation_nb(phi: float, theta: float, psi: float) -> tuple:
    """R_NB (B to N) as a row-major 9-tuple for the 3-2-1 Euler angles (rad)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (
        ct * cp,
        sf * st * cp - cf * sp,
        cf * st * cp + sf * sp,
        ct * sp,
        sf * st * sp + cf * cp,
        cf * st * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    )


def rotation_nb_matrix(euler_rad: Sequence[float]) -> np.ndarray:
    """R_NB as a 3x3 numpy array of the Euler angles (phi, theta, psi; rad)."""
    return np.array(rotation_nb(*euler_rad)).reshape(3, 3)


def c_from_b(phi: float, theta: float, v_b) -> tuple:
    """R_CB v^B of eq:vc: a body-frame vector in the control frame C (rotated back by roll phi,
    then pitch theta; rad), plain floats."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    x, y, z = v_b
    return (ct * x + sf * st * y + cf * st * z, cf * y - sf * z, -st * x + sf * ct * y + cf * ct * z)


def b_from_c(phi: float, theta: float, v_c) -> tuple:
    """R_BC v^C = R_CB^T v^C: a control-frame vector in the body frame, plain floats."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    x, y, z = v_c
    return (ct * x - st * z, sf * st * x + cf * y + sf * ct * z, cf * st * x - sf * y + cf * ct * z)


def _euler_rates(sf, cf, ct, tt, p, q, r):
    """R_PhiB omega^B from sin/cos of phi, cos/tan of theta (floats or arrays alike)."""
    sq_cr = sf * q + cf * r
    return p + sq_cr * tt, cf * q - sf * r, sq_cr / ct


def euler_rates(phi: float, theta: float, omega_b) -> tuple:
    """Theta_dot = R_PhiB omega^B (rad/s) of the 3-2-1 Euler angles phi, theta (rad) and the body
    rate omega^B (rad/s), kinematics of eq:sys6dof; plain floats."""
    p, q, r = omega_b
    return _euler_rates(math.sin(phi), math.cos(phi), math.cos(theta), math.tan(theta), p, q, r)


def euler_rates_stack(euler_rad, omega_b_radps) -> np.ndarray:
    """euler_rates of stacks: Euler angles (N, 3) and omega^B (N, 3) -> Theta_dot (N, 3), rad/s."""
    e, w = np.asarray(euler_rad, float), np.asarray(omega_b_radps, float)
    phi, th = e[:, 0], e[:, 1]
    return np.column_stack(_euler_rates(np.sin(phi), np.cos(phi), np.cos(th), np.tan(th), w[:, 0], w[:, 1], w[:, 2]))


def quaternion_xyzw(R: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) unit quaternion of a rotation matrix R (3x3), Shepperd's method; the rotation
    it represents maps the child frame's vectors into the parent's, as R does."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        return ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s)
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
    q = [0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (R[j, i] + R[i, j]) / s
    q[k] = (R[k, i] + R[i, k]) / s
    return q[0], q[1], q[2], (R[k, j] - R[j, k]) / s
