"""Saved states of the in-process piloted chain, and flights continued from them.

A ChainState is a deep copy of every stage of sim_chain (active stick, command filter, controller
with its reference models, integrators and hedge, flight-dynamics model with its actuators) at one
instant, so another pilot can take over from exactly there: the stick-release checks of
requirement 2 (sec:req) fly each release from a state saved along the one mission run, which costs
only the settling time. The OSQP workspace of the allocation cannot be copied; a copied controller
gets a fresh, identically configured solver (cold start, same tolerances), the rest is bit-exact.

fly_from() logs the trajectory format of sim_chain.run_closed_loop ('t', 'y.*', 'u_cmd', 'u_actual',
'status.*', 'cmd.*') plus 'stick.*' like sim_chain.fly. Pure Python, SI units.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from tiltwing_fcs.allocation import Allocator

from .sim_chain import ChainParams, PilotedCommander, build_chain, run_closed_loop


@dataclass
class ChainState:
    """Every stage of the chain at time t_s (s), plus the last commanded forward acceleration
    (m/s^2) the active stick's cue uses."""

    t_s: float
    stick: object
    command_filter: object
    controller: object
    model: object
    vdot_x_cmd_mps2: float


class FirstTouchdown:
    """save_when for fly_recording: one state at the first step on the ground (outputs.on_ground)
    after a step in the air, i.e. the touchdown after take-off; none before or after it."""

    def __init__(self):
        self.airborne = False
        self.done = False

    def __call__(self, t_s, y) -> int:
        if not y.on_ground:
            self.airborne = True
            return 0
        if self.airborne and not self.done:
            self.done = True
            return 1
        return 0


def copy_controller(ctl):
    """Deep copy of a tiltwing_fcs Controller with a fresh OSQP workspace (module docstring)."""
    solver = ctl.alloc.solver
    new = copy.deepcopy(ctl, memo={id(solver): None})
    fresh = Allocator(new.alloc.cfg, new.alloc.dt)
    new.alloc = fresh
    return new


def snapshot(commander: PilotedCommander, controller, model) -> ChainState:
    """Deep copy of the running chain (its originals keep running unchanged)."""
    return ChainState(
        float(model.t_s),
        copy.deepcopy(commander.stick),
        copy.deepcopy(commander.command_filter),
        copy_controller(controller),
        copy.deepcopy(model),
        float(commander._vdot_x_cmd),
    )


def fly_recording(
    pilot,
    t_end_s: float,
    save_at_s=(),
    params: ChainParams | None = None,
    dt_s: float = 0.01,
    stop=None,
    save_when=None,
    plant_vehicle=None,
    reset: dict | None = None,
) -> tuple[dict, list]:
    """sim_chain.fly, saving a ChainState at the first step at or after each time in save_at_s.

    ``save_when(t_s, outputs) -> int`` (optional) picks instants by flight state instead: after
    every step it says how many states to save there (0 for none). Returns (trajectory, states),
    the states in flight order (a save time after the end of the run gives no state).
    ``plant_vehicle`` and ``reset`` as in sim_chain.build_chain and run_closed_loop.
    """
    commander, controller, model = build_chain(pilot, params, dt_s, plant_vehicle)
    pending = sorted(float(t) for t in save_at_s)
    states: list = []

    def on_step(t_s, y):
        while pending and t_s >= pending[0] - 1e-9:
            pending.pop(0)
            states.append(snapshot(commander, controller, model))
        if save_when is not None:
            n = int(save_when(t_s, y))
            if n > 0:
                state = snapshot(commander, controller, model)
                states.extend([state] * n)
        return bool(stop(t_s, y)) if stop is not None else False

    traj = run_closed_loop(commander, t_end_s, controller=controller, model=model, dt_s=dt_s, stop=on_step, reset=reset)
    for key, rows in commander.log.items():
        traj[f"stick.{key}"] = np.array(rows)
    return traj, states


def fly_from(state: ChainState, pilot, duration_s: float, stop=None) -> dict:
    """Continue the chain saved in ``state`` (left untouched) for duration_s with ``pilot``.

    tiltwing_tools.sim_chain without the controller reset: references, integrators and hedge continue. ``stop(t_s, outputs)`` ends early."""
    stick, cf = copy.deepcopy(state.stick), copy.deepcopy(state.command_filter)
    controller, model = copy_controller(state.controller), copy.deepcopy(state.model)
    commander = PilotedCommander(pilot, stick, cf, _vdot_x_cmd=state.vdot_x_cmd_mps2)
    traj = run_closed_loop(
        commander, duration_s, controller=controller, model=model, dt_s=model.dt, stop=stop, reset_controller=False
    )
    for key, vals in commander.log.items():
        traj[f"stick.{key}"] = np.array(vals)
    return traj
