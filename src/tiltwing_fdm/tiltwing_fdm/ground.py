"""Landing gear: spring-damper contact points with regularised Coulomb friction, flat terrain z^N = 0.

For each contact point r_i (body): depth d = z^N of the point (+ below ground), normal force
N = max(0, k d + c d_dot) in -z^N, friction F = -mu N v_h / sqrt(|v_h|^2 + v_eps^2) against the
point's horizontal velocity v_h in N (smooth: no stick-slip chatter at rest). Loads are returned
in body axes about the CG. Plain floats.
"""
from __future__ import annotations


class Gear:
    """Contact points and their spring, damper and friction constants from the vehicle."""

    def __init__(self, vehicle) -> None:
        p = vehicle.p
        z = p["gear.z_m"]
        self.points = [(x, y, z) for x, y in zip(p["gear.x_m"], p["gear.y_m"])]
        self.k, self.c = p["gear.stiffness_npm"], p["gear.damping_nspm"]
        self.mu, self.eps2 = p["gear.friction_mu"], p["gear.friction_v_eps_mps"] ** 2
        self.reach = max((x * x + y * y + z * z) ** 0.5 for x, y, z in self.points)

    def static_height(self, mass_kg: float, g: float) -> float:
        """Height of the CG above ground at rest, level: gear length minus static deflection, m."""
        return self.points[0][2] - mass_kg * g / (len(self.points) * self.k)

    def point_depths(self, r_z: float, R: tuple) -> list[float]:
        """z^N of every contact point (m, + below the ground) for CG depth r_z and R_NB."""
        return [r_z + R[6] * x + R[7] * y + R[8] * z for x, y, z in self.points]

    def loads(self, r_z: float, R: tuple, u: float, v: float, w: float, p: float, q: float,
              r: float) -> tuple[float, float, float, float, float, float, bool]:
        """(f_x, f_y, f_z, m_x, m_y, m_z) in body axes (N, N m) and the on-ground flag."""
        if r_z < -self.reach:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False
        fx = fy = fz = mx = my = mz = 0.0
        contact = False
        for x, y, z in self.points:
            d = r_z + R[6] * x + R[7] * y + R[8] * z
            if d <= 0.0:
                continue
            # point velocity in B, then in N
            bu, bv, bw = u + q * z - r * y, v + r * x - p * z, w + p * y - q * x
            nx = R[0] * bu + R[1] * bv + R[2] * bw
            ny = R[3] * bu + R[4] * bv + R[5] * bw
            nz = R[6] * bu + R[7] * bv + R[8] * bw
            n = self.k * d + self.c * nz
            if n <= 0.0:
                continue
            contact = True
            s = -self.mu * n / (nx * nx + ny * ny + self.eps2) ** 0.5
            gx, gy, gz = s * nx, s * ny, -n
            # to body: R_BN = R_NB^T
            bx = R[0] * gx + R[3] * gy + R[6] * gz
            by = R[1] * gx + R[4] * gy + R[7] * gz
            bz = R[2] * gx + R[5] * gy + R[8] * gz
            fx += bx
            fy += by
            fz += bz
            mx += y * bz - z * by
            my += z * bx - x * bz
            mz += x * by - y * bx
        return fx, fy, fz, mx, my, mz, contact
