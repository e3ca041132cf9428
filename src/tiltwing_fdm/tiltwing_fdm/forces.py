"""Aero-propulsive, air-brake and ground loads of the tandem tilt-wing in body axes (sec:config).

Eight stations (propeller i with the strip of its wing in its slipstream, tiltwing_fdm.vehicle.Station),
fuselage drag, rear fins, air brake (pure drag q S C_W sin(delta_ab), sec:config) and the gear.
Gravity is not included (it enters eq:sys6dof_v directly). Plain floats for speed.
"""
from __future__ import annotations

import math

from .aero import AeroCoeffs, strip_force_w
from .atmosphere import density
from .ground import Gear
from .propulsion import induced_velocity


class ForceModel:
    """Constants of the load model, built once per vehicle."""

    def __init__(self, vehicle) -> None:
        p = vehicle.p
        self.vehicle = vehicle
        self.coeffs = AeroCoeffs.from_vehicle(vehicle)
        self.stations = [(s.x_m, s.y_m, s.z_m, s.spin, s.wing, s.elevon) for s in vehicle.stations]
        self.l_hub = p["prop.hub_offset_m"]
        self.disc = vehicle.disc_area_m2
        self.k_q = p["prop.torque_per_thrust_m"]
        self.k_ss = p["prop.slipstream_factor"]
        self.eta = p["prop.immersed_fraction"]
        self.s_strip = vehicle.strip_area_m2
        self.chord = p["wing.chord_m"]
        self.cda = p["fuselage.cda_m2"]
        self.fin = (p["fin.area_m2"] * p["fin.cl_alpha_per_rad"], p["fin.x_m"], p["fin.z_m"])
        self.ab = (p["airbrake.area_m2"] * p["airbrake.cw"], p["airbrake.x_m"], p["airbrake.z_m"])
        self.gear = Gear(vehicle)

    def station(self, i: int, u: float, v: float, w: float, p: float, q: float, r: float, rho: float,
                thrust: float, cd: float, sd: float, de: float) -> tuple:
        """Loads (f_x, f_z, m_x, m_y, m_z) in B of station i: thrust on the tilted axis, reaction torque,
        and the strip with the slipstream w_i (momentum theory) of its propeller.

        Body velocity (u, v, w) m/s and rate (p, q, r) rad/s; tilt as cos/sin; elevon de rad.
        """
        x, y, z, spin, _, _ = self.stations[i]
        # propeller hub ahead of the pivot along x_W = (cd, 0, -sd)
        hx, hz = x + self.l_hub * cd, z - self.l_hub * sd
        v0 = (u + q * hz - r * y) * cd - (w + p * y - q * hx) * sd
        wi = induced_velocity(thrust, v0, rho, self.disc)
        fx, fz = thrust * cd, -thrust * sd
        tq = -spin * self.k_q * thrust                     # reaction torque along x_W
        mx = y * fz + tq * cd
        my = hz * fx - hx * fz
        mz = -y * fx - tq * sd
        # strip at the pivot, velocity in W
        sx, sz = u + q * z - r * y, w + p * y - q * x
        u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd
        X, Z, M, _ = strip_force_w(u_f, w_f, self.k_ss * wi, self.eta, de, rho, self.s_strip,
                                   self.chord, self.coeffs)
        bx, bz = X * cd + Z * sd, Z * cd - X * sd
        return (fx + bx, fz + bz, mx + y * bz, my + z * bx - x * bz + M, mz - y * bx)

    def airframe(self, u: float, v: float, w: float, p: float, q: float, r: float, rho: float,
                 delta_ab: float) -> tuple:
        """Fuselage drag, fin side force and air-brake drag: (f_x, f_y, f_z, m_x, m_y, m_z) in B."""
        vel = math.sqrt(u * u + v * v + w * w)
        k = -0.5 * rho * vel * (self.cda + self.ab[0] * math.sin(delta_ab))
        fx, fy, fz = k * u, k * v, k * w
        kab = -0.5 * rho * vel * self.ab[0] * math.sin(delta_ab)
        ax, az = self.ab[1], self.ab[2]
        mx = -az * kab * v
        my = az * kab * u - ax * kab * w
        mz = ax * kab * v
        # fin: side force from the sideslip at the fin, linear in small angles (q S a beta ~ rho/2 S a |u| v)
        sa, fxm, fzm = self.fin
        vf, uf = v + r * fxm - p * fzm, u + q * fzm
        yf = -0.5 * rho * sa * abs(uf) * vf
        fy += yf
        mx += -fzm * yf
        mz += fxm * yf
        return fx, fy, fz, mx, my, mz

    def loads(self, x: list, u: tuple, R: tuple | None = None) -> tuple:
        """(f_b (3), m_b (3), on_ground) for state x (12) and actual actuators u (15)."""
        ub, vb, wb, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
        rho = density(-x[2])
        c1, s1 = math.cos(u[8]), math.sin(u[8])
        fx, fy, fz, mx, my, mz = self.airframe(ub, vb, wb, p, q, r, rho, u[14])
        cs = ((c1, s1), (math.cos(u[9]), math.sin(u[9])))
        for i, st in enumerate(self.stations):
            a, b = cs[st[4]]
            sfx, sfz, smx, smy, smz = self.station(i, ub, vb, wb, p, q, r, rho, u[i], a, b, u[10 + st[5]])
            fx += sfx
            fz += sfz
            mx += smx
            my += smy
            mz += smz
        if R is None:
            from .rigid_body import rotation_nb
            R = rotation_nb(x[3], x[4], x[5])
        gfx, gfy, gfz, gmx, gmy, gmz, on_ground = self.gear.loads(x[2], R, ub, vb, wb, p, q, r)
        return (fx + gfx, fy + gfy, fz + gfz), (mx + gmx, my + gmy, mz + gmz), on_ground
