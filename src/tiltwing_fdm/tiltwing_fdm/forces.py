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
        self._dtk_step = 0.5 / (2.0 * self.disc)              # 0.5 N as T/(2A)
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

    def station_jacobian(self, i: int, u: float, v: float, w: float, p: float, q: float, r: float,
                         rho: float, thrust: float, tilt: float, de: float) -> tuple:
        """Loads L = (f_x, f_z, m_x, m_y, m_z) in B of station i (thrust line, reaction torque and
        strip, exactly as station()) and their derivatives dL/dT (per N), dL/dtilt and dL/dde (per
        rad), analytic (forward mode through strip_loads' algebra). Only station i depends on T_i.

        The strip loads depend on the actuators only through the dynamic pressure qs, the angle of
        attack alpha and de: X = qs (c_L sin a - c_D cos a), Z = -qs (c_L cos a + c_D sin a),
        M = qs c cm. d/dT acts through the slipstream u_slip; its slope is taken over the next 0.5 N
        (k / (rho (S + S')), S = sqrt(h^2 + T/(2 A rho))), which is finite at T = 0 in hover where
        momentum theory's slope is not, and within 1e-3 of it elsewhere."""
        sp, tl = self.station_setup(i, thrust, tilt, de)
        x, y, z, cd, sd, hx, hz, tk, de = sp
        k_ss, eta, area, chord, cla, a0, als, blend, cd0, ki, cd90, cm0, tau, cme, tau_s = self._k
        spin, l_hub = self.stations[i][3], self.l_hub
        # thrust line and reaction torque: linear in T; tilt turns x_W and moves the hub
        tq = -spin * self.k_q * thrust
        t1 = -spin * self.k_q
        fxd, fzd = -thrust * sd, -thrust * cd
        # strip, value exactly as strip_loads
        a_ax = u + q * hz - r * y
        b_ax = w + p * y - q * hx
        h = 0.5 * (a_ax * cd - b_ax * sd)
        h_d = 0.5 * (-q * l_hub - a_ax * sd - b_ax * cd)
        if h < 0.0:
            h, h_d = 0.0, 0.0
        root = math.sqrt(h * h + tk / rho)
        u_slip = k_ss * (root - h)
        g_t = k_ss / (rho * (root + math.sqrt(root * root + self._dtk_step / rho)) * 2.0 * self.disc)
        if thrust < 0.0:
            g_t = 0.0
        us_d = k_ss * (h / root - 1.0) * h_d if root > 0.0 else 0.0   # d u_slip / d tilt
        sx, sz = u + q * z - r * y, w + p * y - q * x
        u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd
        u_e = u_f + eta * u_slip
        ve2 = u_e * u_e + w_f * w_f
        if ve2 < 1e-12:                                         # no strip load: thrust line only
            return (tl, (cd, -sd, -y * sd + t1 * cd, hz * cd + hx * sd, -y * cd - t1 * sd),
                    (fxd, fzd, y * fzd - tq * sd, thrust * (hx * cd - hz * sd - l_hub), -y * fxd - tq * cd),
                    (0.0, 0.0, 0.0, 0.0, 0.0))
        us = u_f + u_slip
        w2 = w_f * w_f
        c0 = 0.5 * rho * area
        qs = c0 * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
        alpha = math.atan2(w_f, u_e)
        xb = (alpha * alpha - als * als) / (2.0 * als * blend)
        if xb < 40.0:
            th = math.tanh(xb)
            s = 0.5 * (1.0 + th)
            s_a = 0.5 * (1.0 - th * th) * alpha / (als * blend)
        else:
            s, s_a = 1.0, 0.0
        t = 1.0 - s
        af = alpha + tau_s * de
        sa, ca = math.sin(af), math.cos(af)
        cl_a = cla * (alpha - a0 + tau * de)
        cl = t * cl_a + s * cd90 * sa * ca
        cdr = cd0 + t * ki * cl_a * cl_a + s * cd90 * sa * sa
        cm = cm0 + t * cme * de - s * 0.25 * cd90 * sa
        ve = math.sqrt(ve2)
        k = qs / ve
        X, Z = k * (cl * w_f - cdr * u_e), -k * (cl * u_e + cdr * w_f)
        bx, bz = X * cd + Z * sd, Z * cd - X * sd
        mqs = qs * chord
        # partials of (X, Z, M) in (qs, alpha) and in de at fixed (qs, alpha)
        sn, cs = w_f / ve, u_e / ve
        c2 = ca * ca - sa * sa
        cl_al = s_a * (cd90 * sa * ca - cl_a) + t * cla + s * cd90 * c2
        cd_al = s_a * (cd90 * sa * sa - ki * cl_a * cl_a) + 2.0 * t * ki * cl_a * cla + s * cd90 * 2.0 * sa * ca
        cm_al = -s_a * (cme * de + 0.25 * cd90 * sa) - s * 0.25 * cd90 * ca
        cl_de = t * cla * tau + s * cd90 * c2 * tau_s
        cd_de = 2.0 * t * ki * cl_a * cla * tau + s * cd90 * 2.0 * sa * ca * tau_s
        cm_de = t * cme - s * 0.25 * cd90 * ca * tau_s
        x_q, z_q = cl * sn - cdr * cs, -(cl * cs + cdr * sn)
        x_a = qs * (cl_al * sn + cl * cs - cd_al * cs + cdr * sn)
        z_a = -qs * (cl_al * cs - cl * sn + cd_al * sn + cdr * cs)
        m_q, m_a = chord * cm, mqs * cm_al
        # tangents of (qs, alpha): thrust (through u_slip only), tilt (u_f' = -w_f, w_f' = u_f)
        ue_t = eta * g_t
        qs_t, al_t = 2.0 * c0 * eta * us * g_t, -w_f * ue_t / ve2
        us_dd = -w_f + us_d
        ue_dd = -w_f + eta * us_d
        qs_dd = 2.0 * c0 * (eta * us * us_dd - (1.0 - eta) * u_f * w_f + w_f * u_f)
        al_dd = (u_e * u_f - w_f * ue_dd) / ve2

        # thrust column: thrust line + strip through u_slip
        dx, dz = x_q * qs_t + x_a * al_t, z_q * qs_t + z_a * al_t
        dm = m_q * qs_t + m_a * al_t
        bxd, bzd = dx * cd + dz * sd, dz * cd - dx * sd
        col_t = (cd + bxd, bzd - sd, (bzd - sd) * y + t1 * cd, hz * cd + hx * sd + z * bxd - x * bzd + dm,
                 -y * (cd + bxd) - t1 * sd)
        # tilt column: thrust line + strip, including the turn of the W -> B rotation itself
        dx, dz = x_q * qs_dd + x_a * al_dd, z_q * qs_dd + z_a * al_dd
        dm = m_q * qs_dd + m_a * al_dd
        bxd, bzd = dx * cd + dz * sd + bz, dz * cd - dx * sd - bx
        fxd, fzd = fxd + bxd, fzd + bzd
        col_d = (fxd, fzd, y * fzd - tq * sd, thrust * (hx * cd - hz * sd - l_hub) + z * bxd - x * bzd + dm,
                 -y * fxd - tq * cd)
        # elevon column: strip coefficients only
        dx, dz = qs * (cl_de * sn - cd_de * cs), -qs * (cl_de * cs + cd_de * sn)
        bxd, bzd = dx * cd + dz * sd, dz * cd - dx * sd
        col_e = (bxd, bzd, y * bzd, z * bxd - x * bzd + mqs * cm_de, -y * bxd)
        return ((tl[0] + bx, tl[1] + bz, tl[2] + y * bz, tl[3] + z * bx - x * bz + mqs * cm, tl[4] - y * bx),
                col_t, col_d, col_e)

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

    def airbrake_column(self, u: float, v: float, w: float, rho: float, delta_ab: float) -> tuple:
        """d (f_x, f_z, m_x, m_y, m_z) / d delta_ab in B (per rad) of the air-brake drag of airframe()."""
        vel = math.sqrt(u * u + v * v + w * w)
        kd = -0.5 * rho * vel * self.ab[0] * math.cos(delta_ab)
        ax, az = self.ab[1], self.ab[2]
        return kd * u, kd * w, -az * kd * v, kd * (az * u - ax * w), ax * kd * v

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
