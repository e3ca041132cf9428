"""Aero-propulsive, air-brake and ground loads of the tandem tilt-wing in body axes (sec:config).

Eight stations (propeller i with the strip of its wing in its slipstream, vehicle.Station),
fuselage drag, rear fins, air brake (pure drag q S C_W sin(delta_ab), sec:config) and the gear.
Gravity is not included (it enters eq:sys6dof_v directly). The algebra is compiled in
tiltwing_model.kernels (numba); ForceModel packs the vehicle's constants once into the kernels'
arrays and its methods are thin wrappers with plain-float arguments and results. Body velocity
(vx, vy, vz) in m/s, body rate (p, q, r) in rad/s.
"""

from __future__ import annotations

import math

import numpy as np

from . import atmosphere as A
from . import kernels as K
from . import propulsion
from .aero import AeroCoeffs
from .ground import Gear


class ForceModel:
    """Constants of the load model, built once per vehicle, and packed for tiltwing_model.kernels:
    st (8 x K.N_ST stations, columns K.ST_*), prm (K.N_PRM named constants), gp (4 x 3 gear points)."""

    def __init__(self, vehicle) -> None:
        val = vehicle.values
        self.vehicle = vehicle
        self.coeffs = AeroCoeffs.from_vehicle(vehicle)
        self.stations = [(s.x_m, s.y_m, s.z_m, s.spin, s.wing, s.elevon) for s in vehicle.stations]
        self.l_hub = val["prop.hub_offset_m"]
        self.disc = vehicle.disc_area_m2
        self.k_q = val["prop.torque_per_thrust_m"]
        self.k_ss = val["prop.slipstream_factor"]
        self.eta = val["prop.immersed_fraction"]
        self.s_strip = vehicle.strip_area_m2
        self.chord = val["wing.chord_m"]
        self.cda = val["fuselage.cda_m2"]
        self.fin = (val["fin.area_m2"] * val["fin.cl_alpha_per_rad"], val["fin.x_m"], val["fin.z_m"])
        self.ab = (val["airbrake.area_m2"] * val["airbrake.cw"], val["airbrake.x_m"], val["airbrake.z_m"])
        self.gear = Gear(vehicle)
        self._dtk_step = 0.5 / (2.0 * self.disc)  # 0.5 N as T/(2A)
        # packed for the kernels
        self.st = np.zeros((len(self.stations), K.N_ST))
        for row, (x, y, z, spin, wing, elevon) in zip(self.st, self.stations):
            row[[K.ST_X, K.ST_Y, K.ST_Z, K.ST_SPIN, K.ST_WING, K.ST_ELEVON]] = x, y, z, spin, wing, elevon
        prm = self.gear.prm.copy()
        prm[[K.K_SS, K.ETA, K.S_STRIP, K.CHORD]] = self.k_ss, self.eta, self.s_strip, self.chord
        c = self.coeffs
        prm[[K.CL_A, K.ALPHA0, K.ALPHA_S, K.BLEND, K.CD0, K.K_I, K.CD90, K.CM0, K.TAU_E, K.CM_E, K.TAU_ES]] = (
            c.cl_alpha,
            c.alpha0,
            c.alpha_stall,
            c.blend,
            c.cd0,
            c.k_induced,
            c.cd90,
            c.cm0,
            c.tau_e,
            c.cm_e,
            c.tau_e_stalled,
        )
        prm[[K.L_HUB, K.DISC, K.K_Q, K.DTK_STEP]] = self.l_hub, self.disc, self.k_q, self._dtk_step
        prm[[K.CDA, K.FIN_SA, K.FIN_X, K.FIN_Z]] = (self.cda, *self.fin)
        prm[[K.AB_SCW, K.AB_X, K.AB_Z]] = self.ab
        prm[[K.ISA_T0, K.ISA_P0, K.ISA_LAPSE, K.ISA_R, K.ISA_GAMMA, K.ISA_RHO0, K.ISA_A0, K.ISA_EXP]] = (
            A.T0_K,
            A.P0_PA,
            A.LAPSE_KPM,
            A.R_JPKGK,
            A.GAMMA,
            A.RHO0_KGPM3,
            A.A0_MPS,
            A.BARO_EXP,
        )
        self.prm = prm
        self.gp = self.gear.gp
        self.pp = propulsion.pack(vehicle)  # propeller map and motor limits (tiltwing_model.propulsion)
        K.warm_up()

    def station_setup(self, i: int, thrust: float, tilt: float, de: float) -> tuple:
        """What station i needs that is fixed while the actuators are (one RK4 step): geometry of
        its tilted wing, thrust T/(2A) for momentum theory, elevon, and the loads of its thrust line
        and reaction torque (f_x, f_z, m_x, m_y, m_z) in B. Thrust acts along x_W = (cd, 0, -sd)."""
        return K.station_setup(self.st, self.prm, int(i), float(thrust), math.cos(tilt), math.sin(tilt), float(de))

    def strip_loads(
        self, sp: tuple, vx: float, vy: float, vz: float, p: float, q: float, r: float, rho: float
    ) -> tuple:
        """Loads (f_x, f_z, m_x, m_y, m_z) in B of the strip of station setup sp: local velocity from
        body motion (vx, vy, vz m/s; p, q, r rad/s) in the wing frame W plus the slipstream k w_i of its
        propeller, w_i by momentum theory at the hub's axial inflow, then the blended section
        coefficients (equations: kernels.strip_loads)."""
        return K.strip_loads(
            tuple(float(a) for a in sp),
            self.prm,
            float(vx),
            float(vy),
            float(vz),
            float(p),
            float(q),
            float(r),
            float(rho),
        )

    def station_jacobian(
        self,
        i: int,
        vx: float,
        vy: float,
        vz: float,
        p: float,
        q: float,
        r: float,
        rho: float,
        thrust: float,
        tilt: float,
        de: float,
    ) -> tuple:
        """Loads L = (f_x, f_z, m_x, m_y, m_z) in B of station i (thrust line, reaction torque and
        strip, exactly as station()) and their derivatives dL/dT (per N), dL/dtilt and dL/dde (per
        rad), analytic (forward mode through strip_loads' algebra; kernels.station_jacobian says
        how the thrust slope is taken at T = 0)."""
        return K.station_jacobian(
            self.st,
            self.prm,
            int(i),
            float(vx),
            float(vy),
            float(vz),
            float(p),
            float(q),
            float(r),
            float(rho),
            float(thrust),
            float(tilt),
            float(de),
        )

    def station(
        self,
        i: int,
        vx: float,
        vy: float,
        vz: float,
        p: float,
        q: float,
        r: float,
        rho: float,
        thrust: float,
        tilt: float,
        de: float,
    ) -> tuple:
        """Loads (f_x, f_z, m_x, m_y, m_z) in B of station i: thrust line, reaction torque and strip."""
        return K.station(
            self.st,
            self.prm,
            int(i),
            float(vx),
            float(vy),
            float(vz),
            float(p),
            float(q),
            float(r),
            float(rho),
            float(thrust),
            float(tilt),
            float(de),
        )

    def setup(self, u_act) -> tuple:
        """Per-step constants for actual actuators u_act (15): station setups (see station_setup) and
        their summed thrust-line and reaction-torque loads (f_x, f_z, m_x, m_y, m_z), and delta_ab."""
        sps, tl, dab = K.setup(self.st, self.prm, np.ascontiguousarray(u_act, dtype=float))
        return [tuple(row) for row in sps.tolist()], tl, dab

    def airframe(
        self, vx: float, vy: float, vz: float, p: float, q: float, r: float, rho: float, delta_ab: float
    ) -> tuple:
        """Fuselage drag, fin side force and air-brake drag: (f_x, f_y, f_z, m_x, m_y, m_z) in B."""
        return K.airframe(
            self.prm, float(vx), float(vy), float(vz), float(p), float(q), float(r), float(rho), float(delta_ab)
        )

    def airbrake_column(self, vx: float, vy: float, vz: float, rho: float, delta_ab: float) -> tuple:
        """d (f_x, f_z, m_x, m_y, m_z) / d delta_ab in B (per rad) of the air-brake drag of airframe()."""
        return K.airbrake_column(self.prm, float(vx), float(vy), float(vz), float(rho), float(delta_ab))

    def loads(self, x, u_act, R: tuple | None = None, wind_n_mps=None) -> tuple:
        """(f_b (3), m_b (3), on_ground) for state x (12) and actual actuators u_act (15); R = R_NB
        of x if the caller has it; wind_n_mps: the velocity of the air in N (3, m/s; None: still
        air), which the aerodynamic loads see (kernels.loads_set)."""
        x = np.ascontiguousarray(x, dtype=float)
        R = K.rotation_nb(x[3], x[4], x[5]) if R is None else tuple(float(a) for a in R)
        w = np.zeros(3) if wind_n_mps is None else np.ascontiguousarray(wind_n_mps, dtype=float)
        fx, fy, fz, mx, my, mz, on_ground = K.loads(
            x, np.ascontiguousarray(u_act, dtype=float), R, self.st, self.prm, self.gp, w
        )
        return (fx, fy, fz), (mx, my, mz), on_ground

    def rotor_table(self, x, u_act, wind_n_mps=None) -> np.ndarray:
        """Per propeller (8 rows, station order) at state x (12) and actual actuators u_act (15), in
        the air moving at wind_n_mps (3, m/s, N; None: still air): axial inflow (m/s), rotor speed
        (rev/s), shaft power (W), thrust available (N); columns K.RT_* (tiltwing_model.propulsion)."""
        w = np.zeros(3) if wind_n_mps is None else np.ascontiguousarray(wind_n_mps, dtype=float)
        return K.rotor_table(
            np.ascontiguousarray(x, dtype=float),
            np.ascontiguousarray(u_act, dtype=float),
            self.st,
            self.prm,
            self.pp,
            w,
        )

    def electric_power(self, x, u_act, wind_n_mps=None) -> float:
        """Electrical power (W) of the eight motors at state x (12) and actual actuators u_act (15),
        in the air moving at wind_n_mps (3, m/s, N; None: still air)."""
        w = np.zeros(3) if wind_n_mps is None else np.ascontiguousarray(wind_n_mps, dtype=float)
        return float(
            K.electric_power(
                np.ascontiguousarray(x, dtype=float),
                np.ascontiguousarray(u_act, dtype=float),
                self.st,
                self.prm,
                self.pp,
                w,
            )
        )

    def effectiveness(self, x, u_act) -> tuple[np.ndarray, np.ndarray]:
        """(nu (5), B (5 x 15)) at state x (12) and actual actuators u_act (15): the pseudo-control
        effectiveness (effectiveness.py module doc), with this model's constants."""
        return K.effectiveness(
            np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(u_act, dtype=float), self.st, self.prm
        )


def force_model(vehicle) -> ForceModel:
    """The ForceModel of a vehicle, built once and cached on that vehicle object (the plant and an
    onboard model built from their own Vehicle objects never share one)."""
    fm = vehicle.__dict__.get("_force_model")
    if fm is None:
        fm = ForceModel(vehicle)
        vehicle.__dict__["_force_model"] = fm
    return fm
