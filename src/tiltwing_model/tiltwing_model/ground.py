"""Landing gear: spring-damper contact points with regularised Coulomb friction, flat terrain z^N = 0.

For each contact point r_i (body): depth d = z^N of the point (+ below ground), normal force
N = max(0, k d + c d_dot) in -z^N, friction F = -mu N v_h / sqrt(|v_h|^2 + v_eps^2) against the
point's horizontal velocity v_h in N (smooth: no stick-slip chatter at rest). Loads are returned
in body axes about the CG. The loads are compiled in tiltwing_model.kernels.gear_loads.
"""

from __future__ import annotations

import numpy as np

from . import kernels as K


class Gear:
    """Contact points and their spring, damper and friction constants from the vehicle."""

    def __init__(self, vehicle) -> None:
        val = vehicle.values
        z = val["gear.z_m"]
        self.points = [(x, y, z) for x, y in zip(val["gear.x_m"], val["gear.y_m"])]
        self.k, self.c = val["gear.stiffness_npm"], val["gear.damping_nspm"]
        self.mu, self.eps2 = val["gear.friction_mu"], val["gear.friction_v_eps_mps"] ** 2
        self.reach = max((x * x + y * y + z * z) ** 0.5 for x, y, z in self.points)
        # packed for the kernels: contact points (4 x 3) and the GEAR_* entries of a prm vector
        self.gp = np.array(self.points, dtype=float)
        self.prm = np.zeros(K.N_PRM)
        self.prm[[K.GEAR_K, K.GEAR_C, K.GEAR_MU, K.GEAR_EPS2, K.GEAR_REACH]] = (
            self.k,
            self.c,
            self.mu,
            self.eps2,
            self.reach,
        )

    def static_height(self, mass_kg: float, g: float) -> float:
        """Height of the CG above ground at rest, level: gear length minus static deflection, m."""
        return self.points[0][2] - mass_kg * g / (len(self.points) * self.k)

    def point_depths(self, r_z: float, R: tuple) -> list[float]:
        """z^N of every contact point (m, + below the ground) for CG depth r_z and R_NB."""
        return [r_z + R[6] * x + R[7] * y + R[8] * z for x, y, z in self.points]

    def loads(
        self, r_z: float, R: tuple, vx: float, vy: float, vz: float, p: float, q: float, r: float
    ) -> tuple[float, float, float, float, float, float, bool]:
        """(f_x, f_y, f_z, m_x, m_y, m_z) in body axes (N, N m) and the on-ground flag, for CG
        depth r_z (m), R = R_NB (9-tuple), body velocity vx, vy, vz (m/s) and rate p, q, r (rad/s)."""
        return K.gear_loads(
            self.gp,
            self.prm,
            float(r_z),
            tuple(float(a) for a in R),
            float(vx),
            float(vy),
            float(vz),
            float(p),
            float(q),
            float(r),
        )
