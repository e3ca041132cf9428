"""Benchmark of the in-process piloted chain on the paper mission: per-component split and real-time factor.

One run, two parts:
  1. the paper mission flown once with every stage's call timed (perf_counter around the bound
     method of each instance; the wrapper adds about 0.1 us per call): the scripted pilot, the
     active stick, the command filter, Controller.step with its parts (reference models,
     onboard-model effectiveness, tilt control, Allocator.solve and OSQP's solve within it; "NDI
     and the rest" is the controller step minus those), TiltwingModel.step (which also samples
     the air for the next step and computes the outputs' numbers) and TiltwingModel.outputs (the
     AircraftOutputs of those numbers), the sensors, and the loop with its logging (the
     loop body's time minus the stages; of which the log's columns built at the end). Median
     and mean per step in microseconds; the mean is what sets the real-time factor.
  2. the paper mission flown --repeat times without the timers (tiltwing_tools.sim_chain
     fly_mission, logging on, as `tiltwing sim`): wall and process CPU time, real-time factor
     (simulated / wall, and simulated / CPU: the machine is shared, CPU time is what one core
     spends), median of the repeats.

    python bench/bench_chain.py [--repeat 3] [--wind] [--sensors]

--wind flies the plant in a 5 m/s steady wind from the west with moderate Dryden turbulence
(seed 0); --sensors turns the sensor stage on with the shipped noise of params/sensors.yaml; the
power model is always on. Without them the parameters are those of params/ as shipped.
    python bench/compare_refs.py --base REF --rounds 3 -- bench/bench_chain.py

Run by hand; no threshold is checked here or in a test.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_common.params import find_params_dir
from tiltwing_fdm.sensors import sensors_or_none
from tiltwing_tools import sim_chain
from tiltwing_tools.sim_chain import ChainParams, build_chain, fly_mission, run_closed_loop


class Timed:
    """Replace obj.name (a bound method) by a timed wrapper; samples in seconds, one per call."""

    def __init__(self, obj, name: str):
        self.samples: list[float] = []
        fn = self.fn = getattr(obj, name)
        clock, add = time.perf_counter, self.samples.append

        def wrapper(*args, **kw):
            t0 = clock()
            out = fn(*args, **kw)
            add(clock() - t0)
            return out

        setattr(obj, name, wrapper)


def mission_path() -> Path:
    return Path(find_params_dir()) / "missions" / "paper_mission.yaml"


def _insert_after(rows: dict, after: str, key: str, value) -> dict:
    """rows with key: value placed right after the row ``after`` (the printed order)."""
    out = {}
    for k, v in rows.items():
        out[k] = v
        if k == after:
            out[key] = value
    return out


def split(params: ChainParams) -> tuple[dict, int, float]:
    """Fly the paper mission with every stage timed: ({row: samples in s}, steps, simulated s)."""
    pilot = ScriptedPilot(load_mission(mission_path()))
    commander, ctl, model = build_chain(pilot, params)
    sensors = sensors_or_none(params.sensors, 0.01)
    rows = {
        "pilot (ScriptedPilot.step)": Timed(pilot, "step"),
        "active stick (ActiveStick.step)": Timed(commander.stick, "step"),
        "command filter (CommandFilter.step)": Timed(commander.command_filter, "step"),
        "commander (pilot + stick + filter + its log)": Timed(commander, "__call__"),
        "controller (Controller.step)": Timed(ctl, "step"),
        # the controller calls step_lists where InnerReference has it (lists out), else step
        "  reference models (InnerReference.step)": Timed(
            ctl.ref, "step_lists" if hasattr(ctl.ref, "step_lists") else "step"
        ),
        "  effectiveness (OnboardModel.effectiveness)": Timed(ctl.model, "effectiveness"),
        "  tilt control (TiltControl.step)": Timed(ctl.tilt, "step"),
        "  allocation (Allocator.solve)": Timed(ctl.alloc, "solve"),
        "    of which OSQP update + solve (_osqp)": Timed(ctl.alloc, "_osqp"),
        "model step (TiltwingModel.step)": Timed(model, "step"),
        "model outputs (TiltwingModel.outputs)": Timed(model, "outputs"),
    }
    if hasattr(ctl.alloc, "solve_prepared"):
        # the compiled controller writes the QP's data itself and calls solve_prepared (OSQP, fallback)
        rows = _insert_after(
            rows,
            "  allocation (Allocator.solve)",
            "  allocation QP and fallback (Allocator.solve_prepared)",
            Timed(ctl.alloc, "solve_prepared"),
        )
    if sensors is not None:
        rows["sensors (Sensors.sense)"] = Timed(sensors, "sense")
    # the log's columns, built once at the end of the run (sim_chain's _columns, _columns_vec)
    columns = {name: Timed(sim_chain, name) for name in ("_columns", "_columns_vec") if hasattr(sim_chain, name)}
    # run_closed_loop calls commander(t, y), which looks __call__ up on the class: call the timed one
    timed_call = commander.__call__

    def commander_fn(t_s, y, truth=None):
        return timed_call(t_s, y, truth)

    t0 = time.perf_counter()
    traj = run_closed_loop(
        commander_fn,
        900.0,
        controller=ctl,
        model=model,
        dt_s=0.01,
        stop=lambda t, y: pilot.progress.done,
        sensors=sensors,
    )
    wall = time.perf_counter() - t0
    for name, tm in columns.items():
        setattr(sim_chain, name, tm.fn)
    if not pilot.progress.done:
        raise SystemExit("bench_chain: the paper mission did not complete")
    out = {k: np.asarray(v.samples) for k, v in rows.items()}
    n = len(traj["t"])
    ctl_parts = sum(
        out[k].sum()
        for k in (
            "  reference models (InnerReference.step)",
            "  effectiveness (OnboardModel.effectiveness)",
            "  tilt control (TiltControl.step)",
            "  allocation (Allocator.solve)",
        )
    ) + sum(out[k].sum() for k in ("  allocation QP and fallback (Allocator.solve_prepared)",) if k in out)
    out["  NDI and the rest of the step"] = np.array([(out["controller (Controller.step)"].sum() - ctl_parts) / n])
    stages = sum(
        out[k].sum()
        for k in out
        if k
        in (
            "sensors (Sensors.sense)",
            "commander (pilot + stick + filter + its log)",
            "controller (Controller.step)",
            "model step (TiltwingModel.step)",
            "model outputs (TiltwingModel.outputs)",
        )
    )
    # one outputs() call before the loop; the 4 wrappers around the stages cost about 0.1 us each
    out["loop and logging (run_closed_loop minus stages)"] = np.array([(wall - stages) / n])
    out["  of which the log's columns at the end of the run"] = np.array(
        [sum(sum(c.samples) for c in columns.values()) / n]
    )
    out["whole step (wall / steps)"] = np.array([wall / n])
    return out, n, float(traj["t"][-1])


def bench_params(wind: bool, sensors: bool) -> ChainParams:
    """The chain's parameters from params/, with wind (5 m/s steady, moderate turbulence) and the
    sensor stage (shipped noise) turned on where asked."""
    params = ChainParams.from_dir()
    if wind:
        params.environment = {
            **params.environment,
            "wind.speed_mps": 5.0,
            "wind.from_deg": 270.0,
            "turbulence.intensity": "moderate",
            "turbulence.seed": 0,
        }
    if sensors:
        params.sensors = {**params.sensors, "sensors.enabled": True}
    return params


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="untimed mission runs (median reported)")
    ap.add_argument("--wind", action="store_true", help="5 m/s steady wind and moderate turbulence")
    ap.add_argument("--sensors", action="store_true", help="sensor stage on (shipped noise)")
    a = ap.parse_args(argv)
    params = bench_params(a.wind, a.sensors)
    fly_mission(t_end_s=5.0, params=params)  # compiled kernels loaded, caches warm

    out, n, t_sim = split(params)
    print(f"wind and turbulence: {'on' if a.wind else 'off'}; sensors: {'on' if a.sensors else 'off'}; power model on")
    print(f"paper mission, {n} steps at 100 Hz, {t_sim:.2f} s simulated; per step:\n")
    print(f"{'component':52s} {'median us':>9s} {'mean us':>9s}")
    for k, v in out.items():
        if v.size == 0:  # not called: compiled into the controller's kernels (controller_kernels)
            print(f"{k:52s} {'-':>9s} {'-':>9s}")
            continue
        med = f"{np.median(v) * 1e6:9.1f}" if v.size > 1 else f"{'':9s}"
        print(f"{k:52s} {med} {v.mean() * 1e6 if v.size > 1 else v[0] * 1e6:9.1f}")

    walls, cpus = [], []
    for _ in range(a.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        traj, pilot = fly_mission(params=params)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
        if not pilot.progress.done:
            raise SystemExit("bench_chain: the paper mission did not complete")
    t_sim = float(traj["t"][-1])
    wall, cpu = float(np.median(walls)), float(np.median(cpus))
    print(f"\nmission (fly_mission, logging on, median of {a.repeat}), {t_sim:.2f} s simulated:")
    print(f"{'  wall time, s':52s} {wall:9.2f}")
    print(f"{'  process CPU time, s':52s} {cpu:9.2f}")
    print(f"{'  real-time factor, simulated / wall':52s} {t_sim / wall:9.1f}")
    print(f"{'  real-time factor, simulated / CPU (one core)':52s} {t_sim / cpu:9.1f}")
    print("target: >= 50x real time at 100 Hz with wind, sensors and power on")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
