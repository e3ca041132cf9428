"""The tandem tilt-wing flight dynamics model (sec:fdm, sec:config): actuators, loads, RK4 of eq:sys6dof.

TiltwingModel.step(u_cmd) first advances the actuators (first-order, rate and position limits),
then integrates eq:sys6dof over dt with fixed-step RK4 holding the actual actuators constant.
outputs() gives tiltwing_fdm.outputs.AircraftOutputs with n^B (eq:loadfactor) and v^C (eq:vc).
State x = [r^N, (phi, theta, psi), v^B, omega^B]; N = North-East-Down, B = body; SI units, rad.
"""
from __future__ import annotations

import math

import numpy as np

from tiltwing_common.phases import flight_phase

from .actuators import Actuators
from .atmosphere import calibrated_airspeed
from .forces import ForceModel
from .layout import N_U
from .limits import idle_actuators
from .outputs import AircraftOutputs
from .rigid_body import RigidBody, rk4_step, rotation_nb, wrap_pi


class NonFiniteStateError(FloatingPointError):
    """The integrated state became NaN or infinite; the model kept its last finite state."""


def force_model(vehicle) -> ForceModel:
    """The ForceModel of a vehicle, built once and cached on the vehicle object."""
    fm = vehicle.__dict__.get("_force_model")
    if fm is None:
        fm = ForceModel(vehicle)
        vehicle.__dict__["_force_model"] = fm
    return fm


def forces_moments(x12, u_actual, vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(f_b, m_b): non-gravitational body-axis force (N) and moment about the CG (N m) of the
    aero-propulsive model, air brake and landing gear at state x12 and actual actuators u (15)."""
    f, m, _ = force_model(vehicle).loads([float(v) for v in x12], tuple(float(v) for v in u_actual))
    return np.array(f), np.array(m)


def v_control_frame(euler_rad, v_b) -> np.ndarray:
    """v^C of eq:vc: body velocity rotated by roll and pitch (heading-aligned, z down), m/s."""
    phi, th = euler_rad[0], euler_rad[1]
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
    u, v, w = v_b
    return np.array([ct * u + sf * st * v + cf * st * w,
                     cf * v - sf * w,
                     -st * u + sf * ct * v + cf * ct * w])


def ground_rest_height(vehicle) -> float:
    """CG height above flat ground when resting level on the gear (static deflection), m."""
    return force_model(vehicle).gear.static_height(vehicle.mass_kg, vehicle.g_mps2)


class TiltwingModel:
    """6-DoF tandem tilt-wing with actuators, fixed step dt_s (s)."""

    def __init__(self, vehicle, dt_s: float = 0.01) -> None:
        if not (0.0 < dt_s <= 0.1):
            raise ValueError(f"dt_s = {dt_s} s must be in (0, 0.1]")
        self.vehicle = vehicle
        self.dt = float(dt_s)
        self.fm = force_model(vehicle)
        self.rb = RigidBody(vehicle.mass_kg, vehicle.inertia_kgm2, vehicle.g_mps2)
        self.act = Actuators(vehicle, self.dt)
        self.reset()

    # ---- state -------------------------------------------------------------------------------
    def reset(self, r_n_m=None, euler_rad=(0.0, 0.0, 0.0), v_b_mps=(0.0, 0.0, 0.0),
              omega_b_radps=(0.0, 0.0, 0.0), u=None, t_s: float = 0.0) -> None:
        """Set the state. r_n_m None: resting on the ground at the origin (gear static deflection);
        u None: on-ground idle actuators (zero thrust, wings at hover tilt, surfaces neutral)."""
        if r_n_m is None:
            r_n_m = (0.0, 0.0, -ground_rest_height(self.vehicle))
        x = [float(v) for v in (*r_n_m, *euler_rad, *v_b_mps, *omega_b_radps)]
        if len(x) != 12 or not all(math.isfinite(v) for v in x):
            raise ValueError("reset needs finite 3-vectors r_n_m, euler_rad, v_b_mps, omega_b_radps")
        ua = idle_actuators(self.vehicle) if u is None else np.asarray(u, dtype=float)
        if ua.shape != (N_U,) or not np.all(np.isfinite(ua)):
            raise ValueError(f"u must be {N_U} finite values (tiltwing_fdm.layout)")
        self.act.reset(ua)
        self._x = x
        self._set_u(tuple(float(v) for v in self.act.u))
        self.t_s = float(t_s)
        self.seq = 0
        self._out = None

    def _set_u(self, u: tuple) -> None:
        self._u = u
        self._setup = self.fm.setup(u)     # actuator-dependent constants, fixed over the RK4 step

    @property
    def x(self) -> np.ndarray:
        """12-state [r^N, euler, v^B, omega^B] (copy)."""
        return np.array(self._x)

    @property
    def u_actual(self) -> np.ndarray:
        """Actual actuator positions (15, layout of tiltwing_fdm.layout)."""
        return np.array(self._u)

    # ---- dynamics ----------------------------------------------------------------------------
    def derivative(self, x: list, u: tuple | None = None) -> list:
        """dx/dt of eq:sys6dof at state x (12-list) with actuators u (default: the actual ones)."""
        R = rotation_nb(x[3], x[4], x[5])
        if u is None:
            f, m, _ = self.fm.loads(x, self._u, R, self._setup)
        else:
            f, m, _ = self.fm.loads(x, u, R)
        return self.rb.derivative(x, f, m, R)

    def step(self, u_cmd) -> None:
        """Advance dt: actuators towards u_cmd (15), then one RK4 step of eq:sys6dof.

        Raises NonFiniteStateError (state left unchanged) if the new state is not finite, and
        ValueError for a u_cmd that is not 15 finite numbers."""
        u_cmd = np.asarray(u_cmd, dtype=float)
        if u_cmd.shape != (N_U,) or not np.all(np.isfinite(u_cmd)):
            raise ValueError(f"u_cmd must be {N_U} finite values (tiltwing_fdm.layout)")
        old_u = self.act.u.copy()
        self._set_u(tuple(self.act.step(u_cmd).tolist()))
        x_new = rk4_step(self.derivative, self._x, self.dt)
        if not all(math.isfinite(v) for v in x_new):
            self.act.u = old_u
            self._set_u(tuple(old_u.tolist()))
            raise NonFiniteStateError(f"state became non-finite at t = {self.t_s + self.dt:.3f} s")
        x_new[5] = wrap_pi(x_new[5])
        self._x = x_new
        self.t_s += self.dt
        self.seq += 1
        self._out = None

    # ---- outputs -----------------------------------------------------------------------------
    def outputs(self) -> AircraftOutputs:
        """AircraftOutputs of the current state (eq:loadfactor, eq:vc, air data, phase)."""
        if self._out is not None:
            return self._out
        x = self._x
        R = rotation_nb(x[3], x[4], x[5])
        f, m, on_ground = self.fm.loads(x, self._u, R, self._setup)
        xd = self.rb.derivative(x, f, m, R)
        g = self.vehicle.g_mps2
        u, v, w = x[6], x[7], x[8]
        v_n = [R[0] * u + R[1] * v + R[2] * w, R[3] * u + R[4] * v + R[5] * w,
               R[6] * u + R[7] * v + R[8] * w]
        vt = math.sqrt(u * u + v * v + w * w)
        v_gnd = math.hypot(v_n[0], v_n[1])
        v_b_dot = xd[6:9]
        n_b = [(v_b_dot[i] - g * R[6 + i]) / g for i in range(3)]     # eq:loadfactor, g_B = R_BN g
        ua = np.array(self._u)
        v_c = v_control_frame(x[3:6], x[6:9])
        self._out = AircraftOutputs(
            t_s=self.t_s, seq=self.seq, r_n_m=np.array(x[0:3]), euler_rad=np.array(x[3:6]),
            v_b_mps=np.array(x[6:9]), omega_b_radps=np.array(x[9:12]), v_c_mps=v_c,
            v_n_mps=np.array(v_n), v_b_dot_mps2=np.array(v_b_dot), n_b=np.array(n_b),
            v_cas_mps=calibrated_airspeed(vt, -x[2]), v_tas_mps=vt, v_gnd_mps=v_gnd,
            gamma_rad=math.atan2(-v_n[2], v_gnd) if vt > 1e-6 else 0.0,
            chi_rad=math.atan2(v_n[1], v_n[0]) if v_gnd > 1e-6 else x[5],
            alpha_rad=math.atan2(w, u) if vt > 1e-6 else 0.0,
            beta_rad=math.asin(max(-1.0, min(1.0, v / vt))) if vt > 1e-6 else 0.0,
            altitude_m=-x[2], h_hat_m=max(0.0, -max(self.fm.gear.point_depths(x[2], R))),
            on_ground=on_ground, phase=flight_phase(float(v_c[0]), 0.5 * (self._u[8] + self._u[9])),
            actuators=ua)
        return self._out
