"""The one module of tiltwing_ocp that imports the simulation (tiltwing_model, tiltwing_fdm,
tiltwing_fcs, the in-process loop of tiltwing_tools).

Everything the optimal-control study takes from the simulation goes through here: the Vehicle
loaded from params/aircraft.yaml as the simulation loads it, the packed constants of its load
model (st, prm, gp of tiltwing_model.kernels, rbp of tiltwing_fdm.kernels), the simulation's derivative of eq:sys6dof, the
actuator layout and limits, the trim corridor (initial guess) and the in-process model (re-fly).
When the model packages move their modules, this file is the one to edit.
"""

from __future__ import annotations

import numpy as np
from tiltwing_model.forces import force_model
from tiltwing_model.limits import actuator_limits as _actuator_limits

from force_feedback.hand import HandInput  # noqa: F401 (the re-flight's hand input)
from tiltwing_common import actuator_layout as _layout
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fdm import kernels as _FK
from tiltwing_fdm.model import NonFiniteStateError, TiltwingModel
from tiltwing_fdm.trim import trim_corridor as _trim_corridor
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_model import kernels as _K

N_U = _layout.N_U
ACTUATOR_NAMES = list(_layout.NAMES)

# indices of the packed load-model constants prm (tiltwing_model.kernels)
PRM = {
    name: getattr(_K, name)
    for name in (
        "K_SS",
        "ETA",
        "S_STRIP",
        "CHORD",
        "CL_A",
        "ALPHA0",
        "ALPHA_S",
        "BLEND",
        "CD0",
        "K_I",
        "CD90",
        "CM0",
        "TAU_E",
        "CM_E",
        "TAU_ES",
        "L_HUB",
        "DISC",
        "K_Q",
        "CDA",
        "FIN_SA",
        "FIN_X",
        "FIN_Z",
        "AB_SCW",
        "AB_X",
        "AB_Z",
        "GEAR_REACH",
        "ISA_T0",
        "ISA_LAPSE",
        "ISA_RHO0",
        "ISA_EXP",
    )
}

__all__ = [
    "load_vehicle",
    "TiltwingModel",
    "NonFiniteStateError",
    "constants",
    "sim_derivative",
    "actuator_limits",
    "trim_corridor",
    "controller_params",
    "make_controller",
    "run_closed_loop",
    "FilterOutput",
    "N_U",
    "ACTUATOR_NAMES",
    "PRM",
]


def constants(vehicle) -> dict:
    """The simulation's packed constants for a vehicle: st (8 x 6 stations), prm (load model and
    ISA), gp (4 x 3 gear points, m, B), rbp (mass, g, J, J^-1), as tiltwing_fdm.kernels takes them."""
    fm = force_model(vehicle)
    model = TiltwingModel(vehicle)
    st, prm, gp, rbp = model._k
    return {"st": np.array(st), "prm": np.array(prm), "gp": np.array(gp), "rbp": np.array(rbp), "fm": fm}


def sim_derivative(vehicle, x12, u15) -> np.ndarray:
    """dx/dt of eq:sys6dof as the simulation computes it (tiltwing_fdm.kernels.derivative) at state
    x12 = [r^N, euler, v^B, omega^B] and actual actuators u15 (tiltwing_common.actuator_layout)."""
    c = vehicle.__dict__.get("_ocp_constants")
    if c is None:
        c = vehicle.__dict__["_ocp_constants"] = constants(vehicle)  # built once per vehicle
    return np.asarray(
        _FK.derivative(
            np.ascontiguousarray(x12, dtype=float),
            np.ascontiguousarray(u15, dtype=float),
            c["st"],
            c["prm"],
            c["gp"],
            c["rbp"],
        )
    )


def actuator_limits(vehicle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lo, hi, rate) of the 15 actuators, SI (tiltwing_model.limits.actuator_limits)."""
    return _actuator_limits(vehicle)


def trim_corridor(vehicle, v_max_mps: float) -> list:
    """Level trims at fuselage pitch 0 from hover to v_max_mps (tiltwing_fdm.trim.trim_corridor):
    each has .v_mps, .u (15), .theta_rad, .ok."""
    return _trim_corridor(vehicle, v_max_mps=v_max_mps, dv_mps=1.0)


def controller_params() -> dict:
    """The inner controller's parameters (reference models, NDI gains) from params/controller.yaml,
    validated by tiltwing_fcs.controller.CONTROLLER_SCHEMA as the controller node loads them."""
    import os

    from tiltwing_common.params import find_params_dir, load_params_file
    from tiltwing_fcs.controller import CONTROLLER_SCHEMA

    return load_params_file(os.path.join(find_params_dir(), "controller.yaml"), CONTROLLER_SCHEMA)


def make_controller(vehicle, dt_s: float):
    """The simulation's inner controller (tiltwing_fcs.controller.Controller) with the
    parameters of params/controller.yaml and an onboard model of ``vehicle``, step dt_s."""
    from tiltwing_fcs.controller import Controller
    from tiltwing_fcs.onboard_model import OnboardModel

    return Controller(OnboardModel(vehicle), controller_params(), dt_s)


def run_closed_loop(commander, t_end_s: float, **kwargs) -> dict:
    """The in-process closed loop commander -> controller -> model (tiltwing_tools.sim_chain)."""
    from tiltwing_tools.sim_chain import run_closed_loop as _run

    return _run(commander, t_end_s, **kwargs)


def command_filter_params() -> dict:
    """The command filter's parameters from params/command_filter.yaml, validated by
    tiltwing_fcs.command_filter.COMMAND_FILTER_SCHEMA as the command-filter node loads them."""
    import os

    from tiltwing_common.params import find_params_dir, load_params_file
    from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA

    return load_params_file(os.path.join(find_params_dir(), "command_filter.yaml"), COMMAND_FILTER_SCHEMA)


def cue_params():
    """The cue laws' parameters (force_feedback.cue_laws.CueParams) from params/force_feedback.yaml."""
    import os

    from force_feedback.active_stick import ACTIVE_STICK_SCHEMA
    from force_feedback.cue_laws import cue_params as _cue_params
    from tiltwing_common.params import find_params_dir, load_params_file

    return _cue_params(load_params_file(os.path.join(find_params_dir(), "force_feedback.yaml"), ACTIVE_STICK_SCHEMA))


def filter_functions() -> dict:
    """The simulation's command-filter and cue-law functions that tiltwing_ocp.piloted restates
    symbolically, by name (for the check of the statements against them)."""
    from force_feedback.cue_laws import lateral_cue, longitudinal_cue
    from tiltwing_fcs.command_filter.altitude import climb_rate_command
    from tiltwing_fcs.command_filter.conditioning import dead_zone
    from tiltwing_fcs.command_filter.forward import forward_acceleration_command
    from tiltwing_fcs.command_filter.funnel import funnel_eta
    from tiltwing_fcs.command_filter.hover_damping import hover_damping_rate
    from tiltwing_fcs.command_filter.lateral import lateral_effectiveness, roll_command, turn_rate_command
    from tiltwing_fcs.command_filter.yaw import yaw_fade

    return {
        "dead_zone": dead_zone,
        "funnel_eta": funnel_eta,
        "forward_acceleration_command": forward_acceleration_command,
        "hover_damping_rate": hover_damping_rate,
        "climb_rate_command": climb_rate_command,
        "lateral_effectiveness": lateral_effectiveness,
        "turn_rate_command": turn_rate_command,
        "roll_command": roll_command,
        "yaw_fade": yaw_fade,
        "longitudinal_cue": longitudinal_cue,
        "lateral_cue": lateral_cue,
    }


def fly(pilot, t_end_s: float, **kwargs) -> dict:
    """The piloted in-process chain pilot -> active stick -> command filter -> controller -> model
    (tiltwing_tools.sim_chain.fly, every stage from its params/ file)."""
    from tiltwing_tools.sim_chain import fly as _fly

    return _fly(pilot, t_end_s, **kwargs)
