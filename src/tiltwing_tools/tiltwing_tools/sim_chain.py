"""The flight loop in one process, no DDS, with the same cores and parameter files as the ROS graph.

run_closed_loop is the loop: commander -> Controller -> TiltwingModel. Per step k (the same order
as the lockstep ROS graph): the model's outputs y_k, the commander's FilterOutput
c_k = commander(t_k, y_k), the controller's u_k = controller.step(c_k, y_k), then model.step(u_k).
The commander is any callable (t_s, AircraftOutputs) -> FilterOutput (a time series of reference
commands, or pilot -> stick -> command filter chained into one: PilotedCommander).

The piloted chain (build_chain, fly, fly_mission): per step the pilot's hand input for the outputs
y_k, the active stick's cue (from y_k and the previous command's forward acceleration) and
deflection, the command filter's FilterOutput, then the controller and the model. The plant is
built from params/aircraft.yaml and its air from params/environment.yaml (wind, gust, turbulence,
as the fdm node; still air when the file is absent), the controller's onboard model from
params/onboard_model.yaml (separate Vehicle objects: the controller meets whatever mismatch the two
files hold; it never sees the wind).

Sensors (tiltwing_fdm.sensors, params/sensors.yaml, off by default) sit between the model's
outputs and the flight control system: with them, per step the sensed outputs s_k =
sensors.sense(y_k) go to the commander (command filter, stick cue laws) and the controller, and
the commander gets the true y_k beside them (``truth=``, for the pilot, who flies by what the
mission script judges); the plant and the logged 'y.<name>' stay true, the sensed outputs are
logged as 'sensed.<name>'. Without sensors the loop is the one above.

The trajectory is a dict of numpy arrays, one row per step: 't', every numeric AircraftOutputs
field as 'y.<name>', 'u_cmd', 'u_actual', every numeric ControllerStatusData field as
'status.<name>', every numeric FilterOutput field as 'cmd.<name>'; 'status.saturated' stays a list
of lists. Used for batch runs, the closed-loop and mission tests and the graph comparison.
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from operator import attrgetter
from pathlib import Path

import numpy as np

from force_feedback.active_stick import ACTIVE_STICK_SCHEMA, ActiveStick
from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.params import find_params_dir, load_params_file
from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA, CommandFilter
from tiltwing_fcs.controller import CONTROLLER_SCHEMA, Controller
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.environment import ENVIRONMENT_SCHEMA, Environment
from tiltwing_fdm.kernels import OUT_FIELDS, SEN_FIELDS
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.sensors import SENSORS_SCHEMA, Sensors, sensors_or_none
from tiltwing_fdm.vehicle import load_vehicle


def _numeric_fields(cls) -> list[str]:
    skip = {"saturated", "solver_status_text"}
    return [f.name for f in dataclasses.fields(cls) if f.name not in skip]


def run_closed_loop(
    commander: Callable[[float, object], FilterOutput],
    t_end_s: float,
    controller: Controller | None = None,
    model: TiltwingModel | None = None,
    vehicle=None,
    dt_s: float = 0.01,
    reset: dict | None = None,
    onboard: OnboardModel | None = None,
    controller_params: dict | None = None,
    log: bool = True,
    stop: Callable[[float, object], bool] | None = None,
    reset_controller: bool = True,
    sensors: Sensors | None = None,
) -> dict:
    """Run the loop for t_end_s seconds and return the logged trajectory (module docstring).

    controller/model may be passed already built (their dt must equal dt_s); otherwise the plant
    is built from ``vehicle`` (default: load_vehicle(), params/aircraft.yaml) and the controller
    from ``onboard`` (default: OnboardModel.from_file(), params/onboard_model.yaml), each from its
    own file: nothing is shared between them. ``reset`` (keyword arguments of
    TiltwingModel.reset) re-initialises the model first; the controller is reset to the model's
    outputs at the start unless ``reset_controller`` is False (a run continued from a saved chain:
    references, integrators and hedge go on). ``stop(t_s, outputs) -> bool``, checked after every
    step, ends the run early (the step that made it true is logged). ``sensors`` (enabled) put
    the sensor stage between the model and the commander and controller (module docstring).
    """
    model = model or TiltwingModel(vehicle if vehicle is not None else load_vehicle(), dt_s)
    controller = controller or Controller(onboard or OnboardModel.from_file(), controller_params, dt_s)
    if abs(model.dt - dt_s) > 1e-12 or abs(controller.dt - dt_s) > 1e-12:
        raise ValueError(f"model dt {model.dt} s and controller dt {controller.dt} s must equal dt_s {dt_s} s")
    if reset is not None:
        model.reset(**reset)
    y = model.outputs()
    ys = _sense(sensors, y)
    if reset_controller:
        controller.reset(ys)
    n = int(round(t_end_s / dt_s))
    # per step one tuple of references per record (operator.attrgetter, one C call); the columns
    # are built once at the end. Every stage returns new objects and arrays each step (the
    # model's outputs are views into one new array per step), so nothing logged changes later.
    # The model's outputs are logged as that array (TiltwingModel.last_outputs_vector; with
    # sensors, the sensed ones as Sensors.last_vector) and the fields it does not hold: one
    # array per step where there are 19 numbers and arrays, the columns its slices at the end.
    recs: list[tuple] = []
    getters = None
    vec = isinstance(model, TiltwingModel) and type(y) is AircraftOutputs
    # the loop and the columns' build allocate many objects per step and make no reference cycle
    # (test_sim_chain_log: a run leaves no cyclic garbage), so the cyclic collector is paused
    # until the trajectory is built: its full passes walked the growing log (about 5 % of the
    # paper mission's CPU time, docs/performance.md); its previous state is restored on any exit
    gc_was_on = gc.isenabled()
    gc.disable()
    try:
        for _ in range(n):
            c = commander(model.t_s, y) if ys is y else commander(model.t_s, ys, truth=y)
            u, st = controller.step(c, ys)
            if log:
                if getters is None:
                    names = (_numeric_fields(type(y)), _numeric_fields(type(st)), _numeric_fields(type(c)))
                    y_names = [k for k in names[0] if k not in OUT_FIELDS] if vec else names[0]
                    getters = tuple(attrgetter(*k) for k in (y_names, names[1], names[2]))
                    get_y, get_st, get_c = getters
                # u_actual: with the vectorised model its outputs' vector (y.actuators: the
                # actuators have not moved since its outputs), else the model's own
                rec = (
                    model.t_s,
                    u.copy(),
                    model.last_outputs_vector if vec else model.u_actual,
                    st.saturated,
                    st.solver_status_text,
                    get_y(y),
                    get_st(st),
                    get_c(c),
                )
                if ys is not y:  # and the sensed state (the sensors' vector where the model is vectorised)
                    rec = (*rec, sensors.last_vector, get_y(ys)) if vec else (*rec, get_y(ys))
                recs.append(rec)
            model.step(u)
            y = model.outputs()
            if stop is not None and stop(model.t_s, y):
                break
            ys = _sense(sensors, y, model.last_outputs_vector if vec else None)
        if not recs:
            return {}
        return _columns_vec(recs, names) if vec else _columns(recs, names)
    finally:
        if gc_was_on:
            gc.enable()


def _columns(recs: list[tuple], names: tuple) -> dict:
    """The trajectory dict of the module docstring from run_closed_loop's per-step records (with
    sensors, a ninth entry per record: the sensed outputs, logged as 'sensed.<name>')."""
    cols = list(zip(*recs))
    t, u_cmd, u_actual, sat, text, vy, vst, vc = cols[:8]
    rows = {"t": np.array(t), "u_cmd": np.array(u_cmd), "u_actual": np.array(u_actual)}
    rows["status.saturated"], rows["status.solver_status_text"] = list(sat), list(text)
    groups = [("y.", vy, names[0]), ("status.", vst, names[1]), ("cmd.", vc, names[2])]
    if len(cols) > 8:
        groups.append(("sensed.", cols[8], names[0]))
    for prefix, values, keys in groups:
        for k, col in zip(keys, zip(*values) if len(keys) > 1 else [values]):
            rows[prefix + k] = np.array(col)
    return rows


def _columns_vec(recs: list[tuple], names: tuple) -> dict:
    """_columns for records whose outputs are the model's outputs vector (and the sensed one)
    with the other fields (run_closed_loop): the same dict, the same values and types."""
    cols = list(zip(*recs))
    t, u_cmd, oy, sat, text, vy, vst, vc = cols[:8]
    n = len(t)
    big = np.concatenate(oy).reshape(n, -1)
    rows = {"t": np.array(t), "u_cmd": np.array(u_cmd), "u_actual": big[:, OUT_FIELDS["actuators"]].copy()}
    rows["status.saturated"], rows["status.solver_status_text"] = list(sat), list(text)

    def outputs(prefix, vecs, others, fields):
        arr = big if vecs is None else np.concatenate(vecs).reshape(n, -1)
        rest = [k for k in names[0] if k not in OUT_FIELDS]
        other = dict(zip(rest, zip(*others) if len(rest) > 1 else [others], strict=True))
        for k in names[0]:
            if k in fields:
                rows[prefix + k] = arr[:, fields[k]].copy()
            elif k in OUT_FIELDS:  # passed on by the sensors: the true outputs' column
                rows[prefix + k] = rows["y." + k].copy()
            else:
                rows[prefix + k] = np.array(other[k])

    outputs("y.", None, vy, OUT_FIELDS)
    for prefix, values, keys in (("status.", vst, names[1]), ("cmd.", vc, names[2])):
        for k, col in zip(keys, zip(*values) if len(keys) > 1 else [values]):
            rows[prefix + k] = np.array(col)
    if len(cols) > 8:
        outputs("sensed.", cols[8], cols[9], SEN_FIELDS)
    return rows


def _sense(sensors: Sensors | None, y, outputs_vector=None):
    """The sensor stage: the sensed outputs of y (y itself without sensors or with them off);
    outputs_vector: y's numbers in one array (TiltwingModel.last_outputs_vector) where known."""
    return y if sensors is None else sensors.sense(y, outputs_vector)


@dataclass
class ChainParams:
    """Validated parameters of every stage, from the files in ``params/``: the plant's vehicle
    (aircraft.yaml) and the controller's onboard model (onboard_model.yaml) each from its own file;
    the sensors (sensors.yaml, SENSORS_SCHEMA values; the defaults, off, where the file is absent);
    the plant's air (environment.yaml, ENVIRONMENT_SCHEMA values; default still air)."""

    vehicle: object
    onboard: OnboardModel
    controller: dict
    command_filter: dict
    active_stick: dict
    sensors: dict = field(default_factory=SENSORS_SCHEMA.defaults)
    environment: dict = field(default_factory=ENVIRONMENT_SCHEMA.defaults)

    @classmethod
    def from_dir(cls, params_dir: str | Path | None = None) -> ChainParams:
        d = Path(params_dir or find_params_dir())
        env = d / "environment.yaml"
        return cls(
            vehicle=load_vehicle(d / "aircraft.yaml"),
            onboard=OnboardModel.from_file(d / "onboard_model.yaml"),
            controller=load_params_file(d / "controller.yaml", CONTROLLER_SCHEMA),
            command_filter=load_params_file(d / "command_filter.yaml", COMMAND_FILTER_SCHEMA),
            active_stick=load_params_file(d / "force_feedback.yaml", ACTIVE_STICK_SCHEMA),
            sensors=load_params_file(d / "sensors.yaml", SENSORS_SCHEMA)
            if (d / "sensors.yaml").is_file()
            else SENSORS_SCHEMA.defaults(),
            environment=load_params_file(env, ENVIRONMENT_SCHEMA) if env.exists() else ENVIRONMENT_SCHEMA.defaults(),
        )


@dataclass
class PilotedCommander:
    """pilot(t, y) -> hand; active stick -> deflections; command filter -> FilterOutput.

    ``pilot`` is any object with step(t_s, outputs) -> HandInput (ScriptedPilot, or a test's own).
    The stick and heave values that reach the command filter are logged in ``log``.
    """

    pilot: object
    stick: ActiveStick
    command_filter: CommandFilter
    log: dict = field(default_factory=lambda: {"t": [], "stick": [], "zero_point": [], "resistance": []})
    _vdot_x_cmd: float = 0.0

    def __call__(self, t_s: float, y, truth=None):
        """FilterOutput for outputs y (sensed, with sensors); the pilot sees ``truth`` where given."""
        hand = self.pilot.step(t_s, y if truth is None else truth)
        st = self.stick.step(hand, float(y.v_c_mps[0]), float(y.euler_rad[0]), self._vdot_x_cmd)
        stick4 = (*st.stick.deflection, st.stick.dh)
        cmd = self.command_filter.step(stick4, y, released=False)
        self._vdot_x_cmd = float(cmd.v_c_dot_d_mps2[0])
        self.log["t"].append(t_s)
        self.log["stick"].append(stick4)
        self.log["zero_point"].append(list(st.zero_point))
        self.log["resistance"].append(list(st.resistance))
        return cmd


def build_chain(pilot, params: ChainParams | None = None, dt_s: float = 0.01, plant_vehicle=None):
    """(commander, controller, model) for one piloted run at step dt_s.

    The controller's onboard model is ``params.onboard``; the flight-dynamics model (the plant) is
    built from ``plant_vehicle`` where given, else from ``params.vehicle``, in the air of
    ``params.environment``.
    """
    params = params or ChainParams.from_dir()
    stick = ActiveStick(params.active_stick, dt_s)
    cf = CommandFilter(params.command_filter, dt_s)
    commander = PilotedCommander(pilot, stick, cf)
    plant = TiltwingModel(
        plant_vehicle if plant_vehicle is not None else params.vehicle, dt_s, Environment(params.environment)
    )
    return commander, Controller(params.onboard, params.controller, dt_s), plant


def fly(
    pilot, t_end_s: float, params: ChainParams | None = None, dt_s: float = 0.01, reset: dict | None = None, stop=None
) -> dict:
    """Fly ``pilot`` for up to t_end_s seconds; returns the runner's trajectory plus 'stick.*'.

    ``stop(t_s, outputs) -> bool`` ends the run early (for example when a mission is complete).
    """
    params = params or ChainParams.from_dir()
    commander, controller, model = build_chain(pilot, params, dt_s)
    traj = run_closed_loop(
        commander,
        t_end_s,
        controller=controller,
        model=model,
        dt_s=dt_s,
        reset=reset,
        stop=stop,
        sensors=sensors_or_none(params.sensors, dt_s),
    )
    for key, rows in commander.log.items():
        traj[f"stick.{key}"] = np.array(rows)
    return traj


def fly_mission(
    path: str | Path | None = None, t_end_s: float = 900.0, params: ChainParams | None = None, dt_s: float = 0.01
) -> tuple[dict, ScriptedPilot]:
    """Fly a mission script (default: the paper mission) until it ends; (trajectory, pilot)."""
    path = path or Path(find_params_dir()) / "missions" / "paper_mission.yaml"
    pilot = ScriptedPilot(load_mission(path))
    traj = fly(pilot, t_end_s, params, dt_s, stop=lambda t, y: pilot.progress.done)
    return traj, pilot


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing sim",
        description="Fly a mission in one process, without DDS "
        "(the same cores and parameter files as the ROS graph), and print its summary.",
    )
    p.add_argument("--mission", type=Path, default=None, help="mission script (default: the paper mission)")
    p.add_argument("--rate-hz", type=float, default=100.0, help="integration and control rate, Hz")
    p.add_argument("--max-sim-time", type=float, default=900.0, metavar="S", help="simulated seconds at most")
    p.add_argument("--plot", type=Path, default=None, help="write the fig:results_sim panels to this PNG")
    opts = p.parse_args(argv)
    import time

    from tiltwing_eval.mission_series import series_from_trajectory, summarize

    t0 = time.perf_counter()
    traj, pilot = fly_mission(opts.mission, opts.max_sim_time, dt_s=1.0 / opts.rate_hz)
    wall = time.perf_counter() - t0
    series = series_from_trajectory(traj)
    summary = summarize(series, [(n, True, t) for n, t in pilot.progress.reached])
    print(
        f"{pilot.progress.message or 'mission not complete'}; {traj['t'][-1]:.1f} s simulated in "
        f"{wall:.1f} s wall ({traj['t'][-1] / wall:.0f}x real time)"
    )
    print("\n".join(summary.lines()))
    for msg in pilot.progress.timeouts:
        print(msg)
    if opts.plot:
        from tiltwing_eval.figures import plot_series

        print(f"wrote {plot_series(series, opts.plot, title='tiltwing: in-process mission')}")
    return 0 if pilot.progress.done and not pilot.progress.failed else 1


if __name__ == "__main__":
    sys.exit(main())
