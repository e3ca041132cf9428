"""One run of a clearance campaign: a case (tiltwing_tools.campaign_spec) flown by the in-process
chain, judged, and returned as one row (a flat dict of inputs and results).

:func:`run_case` is a plain function of picklable arguments, so a process pool or a Dask worker
runs it as it is; it never raises: a run that fails keeps its inputs and its error in the row.
Results per row: status (ok: every segment reached and the envelope kept; envelope: a bound of
tab:Vars left; incomplete: the mission did not finish within t_max_s or a segment timed out;
error: the run could not be flown), the envelope's violations and the margins of
tiltwing_eval.compare.envelope_margins (deg, m/s; negative: outside), the mission time (s), the
simulated and the wall time (s), the electrical energy the motors drew over the run (kWh,
tiltwing_model.propulsion). No rclpy here.

A worker flies many runs of one campaign, so the parameter files and the mission script are read
and validated once per process (and again only when a file changes: the cache is keyed by path,
size and modification time); each run builds its own vehicles, models and controller from a copy
of those values, so no state crosses runs. Reading them took about 0.3 s per run, 2 % of a
paper-mission run.
"""

from __future__ import annotations

import copy
import math
import time
import traceback
from pathlib import Path

import numpy as np

from .campaign_spec import CampaignSpec

RESULT_COLUMNS = (
    "status",
    "error",
    "t_end_s",
    "mission_time_s",
    "energy_kwh",
    "segments_reached",
    "segments_missing",
    "violations",
    "first_violation",
    "margin_phi_deg",
    "margin_theta_deg",
    "margin_v_max_mps",
    "margin_v_min_mps",
    "margin_sink_mps",
    "released_at_s",
    "wall_s",
)
_MARGIN_KEYS = {
    "max abs phi (deg)": "margin_phi_deg",
    "max abs theta (deg)": "margin_theta_deg",
    "v^C_x to V_max (m/s)": "margin_v_max_mps",
    "v^C_x to V_min (m/s)": "margin_v_min_mps",
    "sink rate (m/s)": "margin_sink_mps",
}


class ReleasingPilot:
    """``pilot`` until v^C_x first passes ``at_v_c_x_mps`` in ``direction`` (accelerating: from
    below, decelerating: from above); from then on hand off, heave centred (requirement 2)."""

    def __init__(self, pilot, at_v_c_x_mps: float, direction: str = "accelerating"):
        if direction not in ("accelerating", "decelerating"):
            raise ValueError(f"release.direction = {direction!r} must be accelerating or decelerating")
        self.pilot, self.at, self.sign = pilot, float(at_v_c_x_mps), 1.0 if direction == "accelerating" else -1.0
        self.prev: float | None = None
        self.t_release: float | None = None

    def step(self, t_s, y):
        from force_feedback.hand import HandInput

        v = float(y.v_c_mps[0])
        if (
            self.t_release is None
            and self.prev is not None
            and self.sign * (self.prev - self.at) < 0.0 <= self.sign * (v - self.at)
        ):
            self.t_release = t_s
        self.prev = v
        return HandInput.off(0.0) if self.t_release is not None else self.pilot.step(t_s, y)


def random_stick_pilot(seed: int, pieces: list, piece_s: list, climb_s: float):
    """A climb of climb_s s from the ground (stick centred, heave climb), then a random sequence of
    pieces (pilot_interface.random_pilot) drawn from ``seed``: count in ``pieces`` [min, max],
    each piece_s [min, max] s long, kind, target deflections in [-1, 1]^3 and heave uniform."""
    from pilot_interface.random_pilot import KINDS, Piece, SequencePilot

    rng = np.random.default_rng(seed)
    seq = [Piece("step", float(climb_s), (0.0, 0.0, 0.0), heave=1)]
    for _ in range(int(rng.integers(pieces[0], pieces[1] + 1))):
        seq.append(
            Piece(
                KINDS[int(rng.integers(len(KINDS)))],
                float(rng.uniform(*piece_s)),
                tuple(float(v) for v in rng.uniform(-1.0, 1.0, 3)),
                heave=int(rng.integers(-1, 2)),
                period_s=float(rng.uniform(0.5, 2.0)),
            )
        )
    return SequencePilot(seq)


def chain_params(inputs: dict, params_dir: str | None):
    """(ChainParams, plant vehicle) with the case's param.* values and plant.* factors applied,
    each checked against its schema (ParamError naming the factor, the key and its range).

    ``param.aircraft.<key>`` is a changed design: the plant (aircraft.yaml) and the controller's
    onboard model (onboard_model.yaml, ``model.<key>``) both get the value. ``plant.<key>`` scales
    the plant's value only, so the onboard model no longer matches the aircraft it flies;
    ``param.onboard_model.mismatch.<key>`` sets a mismatch factor of the onboard model only
    (tiltwing_fcs.onboard_model.apply_mismatch), the other side of the same study."""
    from tiltwing_model.vehicle import vehicle_from_params

    from tiltwing_common.params import find_params_dir
    from tiltwing_fcs.onboard_model import PREFIX, OnboardModel
    from tiltwing_fdm.sensors import PREFIX as SENSORS_PREFIX
    from tiltwing_fdm.vehicle import FDM_SCHEMA

    from .sim_chain import ChainParams

    values = _param_values(Path(params_dir or find_params_dir()))
    aircraft, onboard = values["aircraft"], values["onboard_model"]
    schemas = _schemas()
    for key, value in inputs.items():
        head, _, rest = key.partition(".")
        if head == "param":
            file, _, k = rest.partition(".")
            k = SENSORS_PREFIX + k if file == "sensors" else k  # param.sensors.seed: sensors.seed
            where = f"campaign factor {key}"
            values[file][k] = _schema_param(schemas[file], k, where).check(value, where)
            if file == "aircraft" and PREFIX + k in onboard:
                onboard[PREFIX + k] = values[file][k]
    plant = dict(aircraft)
    for key, value in inputs.items():
        head, _, k = key.partition(".")
        if head == "plant":
            where = f"campaign factor {key} (x{float(value):g})"
            plant[k] = _schema_param(FDM_SCHEMA, k, where).check(_scaled(plant[k], float(value)), where)
    P = ChainParams(
        vehicle=vehicle_from_params(aircraft),
        onboard=OnboardModel.from_params(onboard),
        controller=values["controller"],
        command_filter=values["command_filter"],
        active_stick=values["force_feedback"],
        sensors=values["sensors"],
        environment=values["environment"],
    )
    return P, vehicle_from_params(plant)


# the files a run reads (campaign name -> file in params/), each validated by its schema
_FILES = {
    "aircraft": "aircraft.yaml",
    "onboard_model": "onboard_model.yaml",
    "controller": "controller.yaml",
    "command_filter": "command_filter.yaml",
    "force_feedback": "force_feedback.yaml",
    "sensors": "sensors.yaml",  # optional: absent, the schema's defaults (sensors off)
    "environment": "environment.yaml",  # optional: absent, still air
}
_OPTIONAL = ("sensors", "environment")
_cache: dict = {}


def _schemas() -> dict:
    from force_feedback.active_stick import ACTIVE_STICK_SCHEMA
    from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA
    from tiltwing_fcs.controller import CONTROLLER_SCHEMA
    from tiltwing_fcs.onboard_model import ONBOARD_MODEL_SCHEMA
    from tiltwing_fdm.environment import ENVIRONMENT_SCHEMA
    from tiltwing_fdm.sensors import SENSORS_SCHEMA
    from tiltwing_fdm.vehicle import FDM_SCHEMA

    return {
        "aircraft": FDM_SCHEMA,
        "onboard_model": ONBOARD_MODEL_SCHEMA,
        "controller": CONTROLLER_SCHEMA,
        "command_filter": COMMAND_FILTER_SCHEMA,
        "force_feedback": ACTIVE_STICK_SCHEMA,
        "sensors": SENSORS_SCHEMA,
        "environment": ENVIRONMENT_SCHEMA,
    }


def _stamp(path: Path) -> tuple:
    st = path.stat()
    return (str(path.resolve()), st.st_size, st.st_mtime_ns)


def _cached(key: tuple, load):
    """load() once per key in this process; every caller gets its own deep copy."""
    if key not in _cache:
        _cache[key] = load()
    return copy.deepcopy(_cache[key])


def _param_values(d: Path) -> dict:
    """{name: validated values} of every file of _FILES in ``d`` (module docstring: read once)."""
    from tiltwing_common.params import load_params_file

    schemas = _schemas()
    return {
        name: _cached(("params", name, *_stamp(d / f)), lambda p=d / f, s=schemas[name]: load_params_file(p, s))
        if name not in _OPTIONAL or (d / f).is_file()
        else schemas[name].defaults()
        for name, f in _FILES.items()
    }


def _mission(path: Path):
    """The mission script at ``path`` (its YAML read once per process, parsed for each run)."""
    from pilot_interface.mission_script import MissionError, parse_mission
    from tiltwing_common.params import read_yaml_file

    doc = _cached(("mission", *_stamp(path)), lambda: read_yaml_file(path, "mission script", MissionError))
    return parse_mission(doc, str(path))


def _schema_param(schema, key: str, where: str):
    from tiltwing_common.params import ParamError

    try:
        return schema.get(key)
    except KeyError:
        raise ParamError(f"{where}: {schema.node} has no parameter {key!r}") from None


def _scaled(value, factor: float):
    return [v * factor for v in value] if isinstance(value, list) else value * factor


def run_case(spec: CampaignSpec, case: dict, params_dir: str | None = None) -> dict:
    """Fly one case and judge it: the row of the module docstring (never raises)."""
    row = {"run_id": case["run_id"], "seed": case["seed"], **{f"in.{k}": v for k, v in case["inputs"].items()}}
    row.update({k: "" for k in RESULT_COLUMNS})
    t0 = time.perf_counter()
    try:
        row.update(_fly_and_judge(spec, case["inputs"], params_dir))
    except Exception as exc:  # noqa: BLE001 - a failed run is a result: its inputs and its error
        row["status"] = "error"
        row["error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:500]
        row["traceback"] = traceback.format_exc(limit=6)
    row["wall_s"] = round(time.perf_counter() - t0, 3)
    return row


def _fly_and_judge(spec: CampaignSpec, inputs: dict, params_dir: str | None) -> dict:
    from pilot_interface.mission_script import ScriptedPilot
    from tiltwing_common.params import find_params_dir
    from tiltwing_eval.compare import envelope_margins
    from tiltwing_eval.envelope import check_envelope
    from tiltwing_eval.mission_series import series_from_trajectory
    from tiltwing_fdm.sensors import sensors_or_none

    from .sim_chain import build_chain, run_closed_loop

    P, plant = chain_params(inputs, params_dir)
    dt = 1.0 / spec.rate_hz
    script = None
    if spec.pilot == "mission":
        script = ScriptedPilot(
            _mission(Path(spec.mission or Path(find_params_dir()) / "missions" / "paper_mission.yaml"))
        )
        pilot = script
    else:
        f = spec.fixed
        pilot = random_stick_pilot(
            int(inputs["sticks.seed"]), f["sticks.pieces"], f["sticks.piece_s"], float(f["sticks.climb_s"])
        )
    release = None
    if "release.at_v_c_x_mps" in inputs:
        release = pilot = ReleasingPilot(
            pilot, float(inputs["release.at_v_c_x_mps"]), str(inputs.get("release.direction", "accelerating"))
        )
    settle_s = float(inputs.get("release.settle_s", 30.0))
    # a random stick sequence ends 5 s after its last piece; a mission or a release ends by stop()
    t_end = spec.t_max_s if script is not None or release is not None else min(spec.t_max_s, pilot.total_s + 5.0)

    def stop(t_s, y):
        if release is not None and release.t_release is not None:
            return t_s >= release.t_release + settle_s
        return script is not None and script.progress.done

    commander, controller, model = build_chain(pilot, P, dt, plant_vehicle=plant)
    traj = run_closed_loop(
        commander, t_end, controller=controller, model=model, dt_s=dt, stop=stop, sensors=sensors_or_none(P.sensors, dt)
    )
    rep = check_envelope(traj)
    margins = envelope_margins(series_from_trajectory(traj))
    out = {
        "t_end_s": round(float(traj["t"][-1]), 4),
        "energy_kwh": round(float(traj["y.energy_kwh"][-1]), 6),
        "violations": len(rep.violations),
        "first_violation": rep.violations[0] if rep.violations else "",
        **{_MARGIN_KEYS[k]: round(v, 6) for k, v in margins.items()},
        "released_at_s": "" if release is None or release.t_release is None else round(release.t_release, 4),
    }
    complete = True
    if script is not None:
        names = [s.name for s in script.script.segments]
        reached = [n for n, _ in script.progress.reached]
        out["segments_reached"] = len(reached)
        out["segments_missing"] = ";".join(n for n in names if n not in reached)
        if release is None:
            complete = script.progress.done and not script.progress.failed
            out["mission_time_s"] = round(script.progress.reached[-1][1], 4) if complete and reached else ""
    if release is not None and release.t_release is None:
        complete = False
        out["error"] = (
            f"v^C_x never passed {inputs['release.at_v_c_x_mps']} m/s {inputs.get('release.direction', 'accelerating')}"
        )
    out["status"] = "envelope" if rep.violations else ("ok" if complete else "incomplete")
    if not all(math.isfinite(float(v)) for k, v in out.items() if k.startswith("margin_")):
        out["status"] = "envelope"
    return out
