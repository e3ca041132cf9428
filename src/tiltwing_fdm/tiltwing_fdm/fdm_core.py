"""Run logic of the fdm node without ROS: initial condition, command checking, lockstep pairing.

FdmCore owns a TiltwingModel and the last valid actuator command. The node feeds it commands
(on_command) and asks it to step; the core decides what is accepted:
* a command with NaN/inf, the wrong size or a value outside the actuator limits (by more than
  1e-4 of the range; smaller excursions are clipped) is rejected and the last valid command is held (the reason is returned for a throttled warning);
* in lockstep the step follows tiltwing_common.lockstep (rules 4-6): ``gate`` (a StepGate with
  ``lockstep_timeout_s`` and ``lockstep_wait_for``) tells the node when a valid command answering
  the current state seq has arrived, or when to step after the timeout with the last valid one;
* a state that becomes non-finite stops the core (stopped holds the error); nothing is stepped
  or reported afterwards.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from tiltwing_model.limits import actuator_limits, idle_actuators

from tiltwing_common.actuator_layout import N_U
from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.lockstep import StepGate

from .environment import environment_from_params
from .model import NonFiniteStateError, TiltwingModel, ground_rest_height
from .trim import trim_hover


class FdmCore:
    """The fdm node's logic. params: the run parameters of tiltwing_fdm.vehicle.RUN_SCHEMA and,
    where given, the environment's of tiltwing_fdm.environment.ENVIRONMENT_SCHEMA (absent: still air)."""

    def __init__(self, vehicle, params: Mapping[str, Any]) -> None:
        self.vehicle = vehicle
        self.params = dict(params)
        self.dt_s = 1.0 / float(params["rate_hz"])
        self.model = TiltwingModel(vehicle, self.dt_s, environment_from_params(params))
        self.lo, self.hi, _ = actuator_limits(vehicle)
        # solver round-off (OSQP eps ~1e-5 of a scaled range) must not reject a command: accept
        # 1e-4 of each range beyond a limit and clip it
        self.tol = 1e-4 * (self.hi - self.lo)
        u0 = trim_hover(vehicle).u if params["init.u"] == "hover_trim" else idle_actuators(vehicle)
        r = list(params["init.r_n_m"])
        if params["init.on_ground"]:
            r[2] = -ground_rest_height(vehicle)
        self.model.reset(
            r_n_m=r,
            euler_rad=params["init.euler_rad"],
            v_b_mps=params["init.v_b_mps"],
            omega_b_radps=params["init.omega_b_radps"],
            u=u0,
        )
        self.last_cmd = u0.copy()
        self.gate = StepGate(params["lockstep_timeout_s"], params["lockstep_wait_for"].split(","))
        self.stopped: str | None = None
        self.rejected = 0

    @property
    def seq(self) -> int:
        return self.model.seq

    @property
    def have_command(self) -> bool:
        """Any valid command received yet."""
        return self.gate.have_command

    @property
    def matched(self) -> bool:
        """A valid command for the current state seq arrived."""
        return self.gate.matched

    def check_command(self, u) -> str | None:
        """None if u is 15 finite values inside the actuator limits, else the reason."""
        u = np.asarray(u, dtype=float)
        if u.shape != (N_U,):
            return f"command has {u.size} values, expected {N_U}"
        if not np.all(np.isfinite(u)):
            return "command holds NaN or inf at index " + ", ".join(str(i) for i in np.flatnonzero(~np.isfinite(u)))
        bad = np.flatnonzero((u < self.lo - self.tol) | (u > self.hi + self.tol))
        if bad.size:
            i = int(bad[0])
            return f"command value u[{i}] = {u[i]:g} outside [{self.lo[i]:g}, {self.hi[i]:g}]"
        return None

    def on_command(self, u, state_seq: int) -> str | None:
        """Take a command; returns None if accepted, else the reason it was rejected."""
        why = self.check_command(u)
        if why is not None:
            self.rejected += 1
            return why
        self.last_cmd = np.clip(np.asarray(u, dtype=float), self.lo, self.hi)
        self.gate.on_command(state_seq, self.model.seq)
        return None

    def step(self) -> AircraftOutputs | None:
        """One step with the last valid command; None (and stopped set) if the state went non-finite."""
        if self.stopped:
            return None
        try:
            self.model.step(self.last_cmd)
        except NonFiniteStateError as exc:
            self.stopped = str(exc)
            return None
        self.gate.on_step()
        return self.outputs()

    def outputs(self) -> AircraftOutputs | None:
        """Outputs of the current state, or None if stopped or any value is not finite."""
        if self.stopped:
            return None
        o = self.model.outputs()
        vals = [o.t_s, o.v_cas_mps, o.v_tas_mps, o.gamma_rad, o.chi_rad, o.alpha_rad, o.beta_rad, o.h_hat_m]
        vals += [o.power_kw, o.energy_kwh]
        arrays = [o.r_n_m, o.euler_rad, o.v_b_mps, o.omega_b_radps, o.v_c_mps, o.v_n_mps, o.n_b, o.actuators]
        if not (all(math.isfinite(v) for v in vals) and all(np.all(np.isfinite(a)) for a in arrays)):
            self.stopped = f"non-finite output at t = {o.t_s:.3f} s"
            return None
        return o
