"""The tandem tilt-wing flight dynamics model (sec:fdm, sec:config): actuators, loads, RK4 of eq:sys6dof.

TiltwingModel.step(u_cmd) first advances the actuators (first-order, rate and position limits),
lowers each propeller's thrust to what its rotor can give at the current axial inflow (speed and
shaft power limits of tiltwing_model.propulsion), then integrates eq:sys6dof over dt with
fixed-step RK4 holding the actual actuators constant; the loads are the aircraft model's
(tiltwing_model.forces, from the plant's vehicle, aircraft.yaml). The motors' electrical power and
the energy drawn (trapezoidal rule over each step, the thrust held) are the plant's too.
outputs() gives tiltwing_common.aircraft_state.AircraftOutputs with n^B (eq:loadfactor), v^C
(eq:vc), power (kW) and energy (kWh).
State x = [r^N, (phi, theta, psi), v^B, omega^B]; N = North-East-Down, B = body; SI units, rad.
The step and the outputs are compiled kernels (tiltwing_fdm.kernels.model_step, outputs_vector),
called as one per step (model_step_outputs: the step, the air for the next one and the outputs).

Wind (tiltwing_fdm.environment, off unless an Environment is given): the velocity of the air w^N
is sampled once per step, at the step's start time and state, and held over the four RK4 stages
(rotated into B with each stage's attitude); the strips, propeller inflow, fuselage, fins and air
brake see v^B - R_BN w^N, the gear and v^C (eq:vc) the ground-relative v^B. outputs() at t_k
report the w^N that the step from t_k will hold (``wind_n_mps``), and air data of that air.
"""

from __future__ import annotations

import math

import numpy as np
from tiltwing_model.forces import force_model
from tiltwing_model.kernels import U_TILT_FRONT, U_TILT_REAR
from tiltwing_model.limits import idle_actuators

from tiltwing_common.actuator_layout import N_U
from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.phases import flight_phase

from . import kernels as K
from .actuators import Actuators
from .rigid_body import RigidBody


class NonFiniteStateError(FloatingPointError):
    """The integrated state became NaN or infinite; the model kept its last finite state."""


def forces_moments(x12, u_actual, vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(f_b, m_b): non-gravitational body-axis force (N) and moment about the CG (N m) of the
    aero-propulsive model, air brake and landing gear at state x12 and actual actuators u (15)
    (tiltwing_model.forces)."""
    f, m, _ = force_model(vehicle).loads(x12, u_actual)
    return np.array(f), np.array(m)


def ground_rest_height(vehicle) -> float:
    """CG height above flat ground when resting level on the gear (static deflection), m."""
    return force_model(vehicle).gear.static_height(vehicle.mass_kg, vehicle.g_mps2)


class TiltwingModel:
    """6-DoF tandem tilt-wing with actuators, fixed step dt_s (s)."""

    def __init__(self, vehicle, dt_s: float = 0.01, environment=None) -> None:
        """environment: a tiltwing_fdm.environment.Environment (None, or one with every part off:
        still air, the loads exactly those without it)."""
        if not (0.0 < dt_s <= 0.1):
            raise ValueError(f"dt_s = {dt_s} s must be in (0, 0.1]")
        self.vehicle = vehicle
        self.environment = environment if environment is not None and environment.enabled else None
        self._wind_n = np.zeros(3)
        self.dt = float(dt_s)
        self.fm = force_model(vehicle)
        self.rb = RigidBody(vehicle.mass_kg, vehicle.inertia_kgm2, vehicle.g_mps2)
        self.act = Actuators(vehicle, self.dt)
        self._k = (self.fm.st, self.fm.prm, self.fm.gp, self.rb.rbp)  # kernel constants
        self._ep0, self._z0 = np.zeros(K.N_EP), np.zeros(5)  # the wind kernel's stand-ins in still air
        self.reset()

    # ---- state -------------------------------------------------------------------------------
    def reset(
        self,
        r_n_m=None,
        euler_rad=(0.0, 0.0, 0.0),
        v_b_mps=(0.0, 0.0, 0.0),
        omega_b_radps=(0.0, 0.0, 0.0),
        u=None,
        t_s: float = 0.0,
    ) -> None:
        """Set the state. r_n_m None: resting on the ground at the origin (gear static deflection);
        u None: on-ground idle actuators (zero thrust, wings at hover tilt, surfaces neutral)."""
        if r_n_m is None:
            r_n_m = (0.0, 0.0, -ground_rest_height(self.vehicle))
        x = [float(v) for v in (*r_n_m, *euler_rad, *v_b_mps, *omega_b_radps)]
        if len(x) != 12 or not all(math.isfinite(v) for v in x):
            raise ValueError("reset needs finite 3-vectors r_n_m, euler_rad, v_b_mps, omega_b_radps")
        ua = idle_actuators(self.vehicle) if u is None else np.asarray(u, dtype=float)
        if ua.shape != (N_U,) or not np.all(np.isfinite(ua)):
            raise ValueError(f"u must be {N_U} finite values (tiltwing_common.actuator_layout)")
        self.act.reset(ua)
        self._x = np.array(x)  # float64 (12), replaced (never changed in place) by step()
        self._u = self.act.u  # actual actuators (15), likewise
        self.t_s = float(t_s)
        self.seq = 0
        self._out = None
        self.last_outputs_vector = None
        self._next_vector = None  # the outputs vector of the current state, where step() made it
        self._wind_n = np.zeros(3)
        if self.environment is not None:
            self.environment.reset()
            self._sample_wind(0.0)
        self.power_w = self.fm.electric_power(self._x, self._u, self._wind_n)  # electrical power of the motors, W
        self.energy_j = 0.0  # electrical energy drawn since the reset, J
        self.capped_steps = 0  # steps since the reset in which the rotor limits lowered some thrust

    def _sample_wind(self, dt_s: float) -> None:
        """The velocity of the air for the current time and state, dt_s after the last sample."""
        self._wind_n = self.environment.sample_at_state(self.t_s, dt_s, self._x, self._wind_n)

    @property
    def wind_n_mps(self) -> np.ndarray:
        """Velocity of the air at the CG in N that the next step holds, m/s (copy; zeros in still air)."""
        return self._wind_n.copy()

    @property
    def x(self) -> np.ndarray:
        """12-state [r^N, euler, v^B, omega^B] (copy)."""
        return self._x.copy()

    @property
    def u_actual(self) -> np.ndarray:
        """Actual actuator positions (15, layout of tiltwing_common.actuator_layout), copy."""
        return self._u.copy()

    # ---- dynamics ----------------------------------------------------------------------------
    def derivative(self, x: list, u: tuple | None = None) -> list:
        """dx/dt of eq:sys6dof at state x (12-list) with actuators u (default: the actual ones)."""
        u = self._u if u is None else np.ascontiguousarray(u, dtype=float)
        return K.derivative(np.ascontiguousarray(x, dtype=float), u, *self._k).tolist()

    def step(self, u_cmd) -> None:
        """Advance dt: actuators towards u_cmd (15), then one RK4 step of eq:sys6dof.

        Raises NonFiniteStateError (state left unchanged) if the new state is not finite, and
        ValueError for a u_cmd that is not 15 finite numbers."""
        u_cmd = np.ascontiguousarray(u_cmd, dtype=float)
        if u_cmd.shape != (N_U,):
            raise ValueError(f"u_cmd must be {N_U} finite values (tiltwing_common.actuator_layout)")
        act, env = self.act, self.environment
        t_new = self.t_s + self.dt
        # the step, the air for the next one and the outputs of the new state in one kernel call
        if env is None:
            tb, ep, z, noise, k = None, self._ep0, self._z0, self._z0, 0
        else:
            tb, ep = env.turbulence, env.ep
            if tb is None:
                z, noise, k = env._z0, env._noise0, 0
            else:
                k = tb._next()  # first: it may draw the next block
                z, noise = tb.z, tb._noise
        x_new, u_new, status, power_w, energy_j, capped, wind_n, out = K.model_step_outputs(
            self._x,
            act.u,
            u_cmd,
            act.k,
            act.aligned,
            self.dt,
            *self._k,
            self.fm.pp,
            self._wind_n,
            t_new,
            env is not None,
            ep,
            z,
            noise,
            k,
        )
        if status == 1:
            raise ValueError(f"u_cmd must be {N_U} finite values (tiltwing_common.actuator_layout)")
        if status == 2:
            raise NonFiniteStateError(f"state became non-finite at t = {self.t_s + self.dt:.3f} s")
        if tb is not None:
            tb._k = k + 5
        act.u = self._u = u_new
        self._x = x_new
        self.power_w = power_w
        self.energy_j += energy_j
        self.capped_steps += capped > 0
        self.t_s = t_new
        self.seq += 1
        self._out = None
        self._wind_n = wind_n
        self._next_vector = out

    # ---- outputs -----------------------------------------------------------------------------
    def outputs(self) -> AircraftOutputs:
        """AircraftOutputs of the current state (eq:loadfactor, eq:vc, air data, phase). The vectors
        are views into one new array (kernels.outputs_vector), so they do not change later; that
        array is ``last_outputs_vector`` (fields at kernels.OUT_FIELDS)."""
        if self._out is not None:
            return self._out
        o = self._next_vector  # computed by step(); None after a reset
        if o is None:
            o = K.outputs_vector(self._x, self._u, *self._k, self._wind_n)
        self.last_outputs_vector = o
        self._next_vector = None
        v_cas, v_tas, v_gnd, gamma, chi, alpha, beta, alt, h_hat, on_ground = o[K.OUT_SCALARS].tolist()
        self._out = AircraftOutputs(
            t_s=self.t_s,
            seq=self.seq,
            r_n_m=o[0:3],
            euler_rad=o[3:6],
            v_b_mps=o[6:9],
            omega_b_radps=o[9:12],
            v_c_mps=o[K.OUT_V_C],
            v_n_mps=o[K.OUT_V_N],
            v_b_dot_mps2=o[K.OUT_V_B_DOT],
            n_b=o[K.OUT_N_B],
            v_cas_mps=v_cas,
            v_tas_mps=v_tas,
            v_gnd_mps=v_gnd,
            gamma_rad=gamma,
            chi_rad=chi,
            alpha_rad=alpha,
            beta_rad=beta,
            altitude_m=alt,
            h_hat_m=h_hat,
            on_ground=on_ground != 0.0,
            phase=flight_phase(
                float(o[K.OUT_V_C.start]), 0.5 * (float(self._u[U_TILT_FRONT]) + float(self._u[U_TILT_REAR]))
            ),
            actuators=o[K.OUT_U],
            wind_n_mps=o[K.OUT_WIND_N],
            power_kw=1e-3 * self.power_w,
            energy_kwh=self.energy_j / 3.6e6,
        )
        return self._out

    def rotor_table(self) -> np.ndarray:
        """Per propeller (8 rows) at the current state and actual actuators: axial inflow (m/s),
        rotor speed (rev/s), shaft power (W), thrust available (N) (tiltwing_model.propulsion)."""
        return self.fm.rotor_table(self._x, self._u, self._wind_n)
