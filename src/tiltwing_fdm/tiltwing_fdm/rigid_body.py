"""Rigid-body equations of motion eq:sys6dof, in plain floats.

State x = [r^N (3), theta = (phi, theta, psi) (3), v^B (3), omega^B (3)], N = North-East-Down,
B = body (x fwd, y right, z down), Euler angles 3-2-1 from N to B. Forces f^B and moments m^B are
the non-gravitational body-axis loads; gravity enters as R_BN g (eq:sys6dof_v).
RigidBody.derivative runs tiltwing_fdm.kernels.rigid_body_derivative (numba); R_NB is
tiltwing_common.frames.rotation_nb, the reference statement the kernels' compiled copy is tested
against.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tiltwing_common.frames import rotation_nb

from . import kernels as K


class RigidBody:
    """eq:sys6dof for mass m (kg), inertia J (3x3, kg m^2) and gravity g (m/s^2, +z in N)."""

    def __init__(self, mass_kg: float, inertia_kgm2: np.ndarray, g_mps2: float) -> None:
        self.m = float(mass_kg)
        self.g = float(g_mps2)
        self.j = tuple(float(v) for v in np.asarray(inertia_kgm2).ravel())
        self.ji = tuple(float(v) for v in np.linalg.inv(inertia_kgm2).ravel())
        self.rbp = np.array((self.m, self.g) + self.j + self.ji)  # packed for the kernels
        K.warm_up()

    def derivative(
        self, x: Sequence[float], f_b: Sequence[float], m_b: Sequence[float], R: tuple | None = None
    ) -> list:
        """dx/dt of eq:sys6dof at state x (12) under body force f_b (N) and moment m_b (N m);
        R is R_NB of x if the caller has it already."""
        x = np.ascontiguousarray(x, dtype=float)
        R = rotation_nb(x[3], x[4], x[5]) if R is None else tuple(float(a) for a in R)
        return K.rigid_body_derivative(
            self.rbp, x, float(f_b[0]), float(f_b[1]), float(f_b[2]), float(m_b[0]), float(m_b[1]), float(m_b[2]), R
        ).tolist()
