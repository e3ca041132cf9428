"""Rigid-body equations of motion eq:sys6dof and a fixed-step RK4, in plain floats.

State x = [r^N (3), theta = (phi, theta, psi) (3), v^B (3), omega^B (3)], N = North-East-Down,
B = body (x fwd, y right, z down), Euler angles 3-2-1 from N to B. Forces f^B and moments m^B are
the non-gravitational body-axis loads; gravity enters as R_BN g (eq:sys6dof_v).
Plain Python floats: numpy costs ~1 us per call on 3-vectors (notes/measured-baselines.md).
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np


def rotation_nb(phi: float, theta: float, psi: float) -> tuple:
    """R_NB (body to N) as a row-major 9-tuple for the 3-2-1 Euler angles, rad."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
            ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
            -st, sf * ct, cf * ct)


def rotation_nb_matrix(euler_rad: Sequence[float]) -> np.ndarray:
    """R_NB as a 3x3 numpy array (for outputs and tests)."""
    return np.array(rotation_nb(*euler_rad)).reshape(3, 3)


class RigidBody:
    """eq:sys6dof for mass m (kg), inertia J (3x3, kg m^2) and gravity g (m/s^2, +z in N)."""

    def __init__(self, mass_kg: float, inertia_kgm2: np.ndarray, g_mps2: float) -> None:
        self.m = float(mass_kg)
        self.g = float(g_mps2)
        self.j = tuple(float(v) for v in np.asarray(inertia_kgm2).ravel())
        self.ji = tuple(float(v) for v in np.linalg.inv(inertia_kgm2).ravel())

    def derivative(self, x: Sequence[float], f_b: Sequence[float], m_b: Sequence[float],
                   R: tuple | None = None) -> list:
        """dx/dt of eq:sys6dof at state x (12) under body force f_b (N) and moment m_b (N m);
        R is R_NB of x if the caller has it already."""
        _, _, _, phi, th, _, u, v, w, p, q, r = x
        if R is None:
            R = rotation_nb(phi, th, x[5])
        # position: R_NB v^B
        xd = R[0] * u + R[1] * v + R[2] * w
        yd = R[3] * u + R[4] * v + R[5] * w
        zd = R[6] * u + R[7] * v + R[8] * w
        # Euler kinematics R_PhiB omega^B
        cf, sf = math.cos(phi), math.sin(phi)
        ct, tt = math.cos(th), math.tan(th)
        phid = p + (q * sf + r * cf) * tt
        thd = q * cf - r * sf
        psid = (q * sf + r * cf) / ct
        # translational: -omega x v + R_BN g + f/m ; R_BN g = g * (third row of R_NB)
        g, im = self.g, 1.0 / self.m
        ud = r * v - q * w + g * R[6] + f_b[0] * im
        vd = p * w - r * u + g * R[7] + f_b[1] * im
        wd = q * u - p * v + g * R[8] + f_b[2] * im
        # rotational: J^-1 (m - omega x J omega)
        J, Ji = self.j, self.ji
        hx = J[0] * p + J[1] * q + J[2] * r
        hy = J[3] * p + J[4] * q + J[5] * r
        hz = J[6] * p + J[7] * q + J[8] * r
        ex = m_b[0] - (q * hz - r * hy)
        ey = m_b[1] - (r * hx - p * hz)
        ez = m_b[2] - (p * hy - q * hx)
        pd = Ji[0] * ex + Ji[1] * ey + Ji[2] * ez
        qd = Ji[3] * ex + Ji[4] * ey + Ji[5] * ez
        rd = Ji[6] * ex + Ji[7] * ey + Ji[8] * ez
        return [xd, yd, zd, phid, thd, psid, ud, vd, wd, pd, qd, rd]


def rk4_step(f: Callable[[list], list], x: list, dt: float) -> list:
    """One classical fixed-step RK4 step of dx/dt = f(x) over dt (s), plain float lists."""
    k1 = f(x)
    h = 0.5 * dt
    k2 = f([a + h * b for a, b in zip(x, k1)])
    k3 = f([a + h * b for a, b in zip(x, k2)])
    k4 = f([a + dt * b for a, b in zip(x, k3)])
    s = dt / 6.0
    return [a + s * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]


def wrap_pi(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
