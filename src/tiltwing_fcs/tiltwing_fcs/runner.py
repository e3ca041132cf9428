"""In-process closed loop without DDS: commander -> Controller -> TiltwingModel, one loop.

Per step k (the same order as the lockstep ROS graph): the model's outputs y_k, the commander's
FilterOutput c_k = commander(t_k, y_k), the controller's u_k = controller.step(c_k, y_k), then
model.step(u_k). The commander is any callable (t_s, AircraftOutputs) -> FilterOutput (a time
series of reference commands, or pilot -> stick -> command filter chained into one).

The result is a dict of numpy arrays, one row per step: 't', every numeric AircraftOutputs field
as 'y.<name>', 'u_cmd', 'u_actual', every numeric ControllerStatusData field as 'status.<name>',
every numeric FilterOutput field as 'cmd.<name>'; 'status.saturated' stays a list of lists.
Used by the closed-loop tests and batch studies; cheap enough for Monte-Carlo runs.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.vehicle import load_vehicle

from .controller import Controller
from .interfaces import FilterOutput  # noqa: F401  (the commander's return type)


def _numeric_fields(cls) -> list[str]:
    skip = {"saturated", "solver_status_text"}
    return [f.name for f in dataclasses.fields(cls) if f.name not in skip]


def run_closed_loop(commander: Callable[[float, object], FilterOutput], t_end_s: float,
                    controller: Controller | None = None, model: TiltwingModel | None = None,
                    vehicle=None, dt_s: float = 0.01, reset: dict | None = None,
                    controller_params: dict | None = None, log: bool = True,
                    stop: Callable[[float, object], bool] | None = None,
                    reset_controller: bool = True) -> dict:
    """Run the loop for t_end_s seconds and return the logged trajectory (module docstring).

    controller/model may be passed already built (their dt must equal dt_s); otherwise they are
    built from ``vehicle`` (default: load_vehicle()). ``reset`` (keyword arguments of
    TiltwingModel.reset) re-initialises the model first; the controller is reset to the model's
    outputs at the start unless ``reset_controller`` is False (a run continued from a saved chain:
    references, integrators and hedge go on). ``stop(t_s, outputs) -> bool``, checked after every
    step, ends the run early (the step that made it true is logged).
    """
    if vehicle is None:
        vehicle = controller.vehicle if controller is not None else (
            model.vehicle if model is not None else load_vehicle())
    model = model or TiltwingModel(vehicle, dt_s)
    controller = controller or Controller(vehicle, controller_params, dt_s)
    if abs(model.dt - dt_s) > 1e-12 or abs(controller.dt - dt_s) > 1e-12:
        raise ValueError(f"model dt {model.dt} s and controller dt {controller.dt} s must equal dt_s {dt_s} s")
    if reset is not None:
        model.reset(**reset)
    y = model.outputs()
    if reset_controller:
        controller.reset(y)
    n = int(round(t_end_s / dt_s))
    rows: dict[str, list] = {}
    out_names = None
    for _ in range(n):
        c = commander(model.t_s, y)
        u, st = controller.step(c, y)
        if log:
            if out_names is None:
                out_names = (_numeric_fields(type(y)), _numeric_fields(type(st)), _numeric_fields(type(c)))
                for key in (["t", "u_cmd", "u_actual", "status.saturated", "status.solver_status_text"]
                            + ["y." + k for k in out_names[0]] + ["status." + k for k in out_names[1]]
                            + ["cmd." + k for k in out_names[2]]):
                    rows[key] = []
            rows["t"].append(model.t_s)
            rows["u_cmd"].append(u.copy())
            rows["u_actual"].append(model.u_actual)
            rows["status.saturated"].append(st.saturated)
            rows["status.solver_status_text"].append(st.solver_status_text)
            for prefix, obj, names in (("y.", y, out_names[0]), ("status.", st, out_names[1]),
                                       ("cmd.", c, out_names[2])):
                for k in names:
                    v = getattr(obj, k)
                    rows[prefix + k].append(v.copy() if isinstance(v, np.ndarray) else v)
        model.step(u)
        y = model.outputs()
        if stop is not None and stop(model.t_s, y):
            break
    keep_lists = {"status.saturated", "status.solver_status_text"}
    return {k: (v if k in keep_lists else np.array(v)) for k, v in rows.items()}

