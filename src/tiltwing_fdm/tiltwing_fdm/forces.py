"""Aero-propulsive, air-brake and ground loads of the tandem tilt-wing in body axes (sec:config).

Eight stations (propeller i with the strip of its wing in its slipstream, tiltwing_fdm.vehicle.Station),
fuselage drag, rear fins, air brake (pure drag q S C_W sin(delta_ab), sec:config) and the gear.
Gravity is not included (it enters eq:sys6dof_v directly). Plain floats for speed.
"""
from __future__ import annotations

import math

from .aero import AeroCoeffs
from .atmosphere import density
from .ground import Gear
from .rigid_body import rotation_nb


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
        self._k = (self.k_ss, self.eta, self.s_strip, self.chord) + tuple(self.coeffs)

    def _setup_one(self, i: int, thrust: float, cd: float, sd: float, de: float) -> tuple:
        x, y, z, spin, _, _ = self.stations[i]
        hx, hz = x + self.l_hub * cd, z - self.l_hub * sd      # hub ahead of the pivot along x_W
        fx, fz = thrust * cd, -thrust * sd
        tq = -spin * self.k_q * thrust                           # reaction torque along x_W
        thrust_loads = (fx, fz, y * fz + tq * cd, hz * fx - hx * fz, -y * fx - tq * sd)
        return (x, y, z, cd, sd, hx, hz, max(thrust, 0.0) / (2.0 * self.disc), de), thrust_loads

    def station_setup(self, i: int, thrust: float, tilt: float, de: float) -> tuple:
        """What station i needs that is fixed while the actuators are (one RK4 step): geometry of
        its tilted wing, thrust T/(2A) for momentum theory, elevon, and the loads of its thrust line
        and reaction torque (f_x, f_z, m_x, m_y, m_z) in B. Thrust acts along x_W = (cd, 0, -sd)."""
        return self._setup_one(i, thrust, math.cos(tilt), math.sin(tilt), de)

    def strip_loads(self, sp: tuple, u: float, v: float, w: float, p: float, q: float, r: float,
                    rho: float) -> tuple:
        """Loads (f_x, f_z, m_x, m_y, m_z) in B of the strip of station setup sp: local velocity from
        body motion (u, v, w m/s; p, q, r rad/s) in the wing frame W plus the slipstream k w_i of its
        propeller, w_i by momentum theory (propulsion.induced_velocity) at the hub's axial inflow,
        then aero.strip_force_w with aero.coefficients, fused here for speed."""
        x, y, z, cd, sd, hx, hz, tk, de = sp
        k_ss, eta, area, chord, cla, a0, als, blend, cd0, ki, cd90, cm0, tau, cme, tau_s = self._k
        h = 0.5 * ((u + q * hz - r * y) * cd - (w + p * y - q * hx) * sd)   # half the axial inflow
        if h < 0.0:
            h = 0.0                                             # descent: hover value (propulsion.py)
        u_slip = k_ss * (math.sqrt(h * h + tk / rho) - h)       # k * induced_velocity(T, 2 h, rho, A)
        sx, sz = u + q * z - r * y, w + p * y - q * x
        u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd         # strip velocity in W
        # strip_force_w: area-weighted alpha and dynamic pressure over the immersed fraction eta
        u_e = u_f + eta * u_slip
        ve2 = u_e * u_e + w_f * w_f
        if ve2 < 1e-12:
            return 0.0, 0.0, 0.0, 0.0, 0.0
        us = u_f + u_slip
        w2 = w_f * w_f
        qs = 0.5 * rho * area * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
        alpha = math.atan2(w_f, u_e)
        # coefficients: attached flow blended into flat plate
        xb = (alpha * alpha - als * als) / (2.0 * als * blend)
        s = 0.5 * (1.0 + math.tanh(xb)) if xb < 40.0 else 1.0
        t = 1.0 - s
        af = alpha + tau_s * de
        sa = math.sin(af)
        cl_a = cla * (alpha - a0 + tau * de)
        cl = t * cl_a + s * cd90 * sa * math.cos(af)
        cdr = cd0 + t * ki * cl_a * cl_a + s * cd90 * sa * sa
        cm = cm0 + t * cme * de - s * 0.25 * cd90 * sa
        k = qs / math.sqrt(ve2)
        X, Z = k * (cl * w_f - cdr * u_e), -k * (cl * u_e + cdr * w_f)
        bx, bz = X * cd + Z * sd, Z * cd - X * sd               # W -> B
        return bx, bz, y * bz, z * bx - x * bz + qs * chord * cm, -y * bx

    def station(self, i: int, u: float, v: float, w: float, p: float, q: float, r: float, rho: float,
                thrust: float, tilt: float, de: float) -> tuple:
        """Loads (f_x, f_z, m_x, m_y, m_z) in B of station i: thrust line, reaction torque and strip."""
        sp, tl = self.station_setup(i, thrust, tilt, de)
        sl = self.strip_loads(sp, u, v, w, p, q, r, rho)
        return tuple(a + b for a, b in zip(tl, sl))

    def setup(self, u: tuple) -> tuple:
        """Per-step constants for actual actuators u (15): station setups (see station_setup) and
        their summed thrust-line and reaction-torque loads (f_x, f_z, m_x, m_y, m_z), and delta_ab."""
        sps = []
        fx = fz = mx = my = mz = 0.0
        trig = ((math.cos(u[8]), math.sin(u[8])), (math.cos(u[9]), math.sin(u[9])))
        for i, st in enumerate(self.stations):
            cd, sd = trig[st[4]]
            sp, (a, b, c, d, e) = self._setup_one(i, u[i], cd, sd, u[10 + st[5]])
            sps.append(sp)
            fx, fz, mx, my, mz = fx + a, fz + b, mx + c, my + d, mz + e
        return sps, (fx, fz, mx, my, mz), u[14]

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

    def loads(self, x: list, u: tuple, R: tuple | None = None, setup: tuple | None = None) -> tuple:
        """(f_b (3), m_b (3), on_ground) for state x (12) and actual actuators u (15); setup is
        self.setup(u) if the caller holds it (the model builds it once per step)."""
        sps, (fx, fz, mx, my, mz), dab = self.setup(u) if setup is None else setup
        ub, vb, wb, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
        rho = density(-x[2])
        ax, ay, az, amx, amy, amz = self.airframe(ub, vb, wb, p, q, r, rho, dab)
        fx, fz, mx, my, mz = fx + ax, fz + az, mx + amx, my + amy, mz + amz
        strip = self.strip_loads
        for sp in sps:
            sfx, sfz, smx, smy, smz = strip(sp, ub, vb, wb, p, q, r, rho)
            fx += sfx
            fz += sfz
            mx += smx
            my += smy
            mz += smz
        if R is None:
            R = rotation_nb(x[3], x[4], x[5])
        gfx, gfy, gfz, gmx, gmy, gmz, on_ground = self.gear.loads(x[2], R, ub, vb, wb, p, q, r)
        return (fx + gfx, ay + gfy, fz + gfz), (mx + gmx, my + gmy, mz + gmz), on_ground
