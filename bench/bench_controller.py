"""Benchmark of the whole controller step and of the in-process closed loop at 100 Hz.

One run, side by side: hover steps then an accelerating transition to 50 m/s (the problems of
bench_allocation.py). Per step: Controller.step (reference models, NDI, effectiveness, tilt,
OSQP allocation) and the flight dynamics step (TiltwingModel.step + outputs), median and p99 in
microseconds, and the parts of the controller step (effectiveness, allocation). Then the closed
loop's real-time factor (simulated time / wall time) with run_closed_loop(log=False) and with
logging, against the target of 50x at 100 Hz.

    python bench/bench_controller.py [--seconds 30]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_allocation import commander  # noqa: E402

from tiltwing_fcs.controller import Controller  # noqa: E402
from tiltwing_fcs.onboard_model import OnboardModel  # noqa: E402
from tiltwing_fdm.model import TiltwingModel  # noqa: E402
from tiltwing_fdm.trim import trim_hover  # noqa: E402
from tiltwing_fdm.vehicle import load_vehicle  # noqa: E402
from tiltwing_tools.sim_chain import run_closed_loop  # noqa: E402


def stats(t_s) -> str:
    t = np.asarray(t_s) * 1e6
    return f"{np.median(t):9.1f} {np.percentile(t, 99):9.1f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=30.0, help="simulated time per run, s")
    ap.add_argument("--repeat", type=int, default=3, help="closed-loop runs per row (median reported)")
    a = ap.parse_args(argv)
    veh = load_vehicle()
    dt = 0.01
    tr = trim_hover(veh)
    x = tr.state()
    reset = dict(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)

    # per-step timing of controller and fdm, with the controller's parts
    model, ctl = TiltwingModel(veh, dt), Controller(OnboardModel.from_file(), {}, dt)
    parts = {"effectiveness": [], "allocation": []}
    eff = ctl.model.effectiveness

    def timed_eff(*args):
        t0 = time.perf_counter()
        out = eff(*args)
        parts["effectiveness"].append(time.perf_counter() - t0)
        return out

    alloc_solve = ctl.alloc.solve

    def timed_alloc(*args):
        t0 = time.perf_counter()
        out = alloc_solve(*args)
        parts["allocation"].append(time.perf_counter() - t0)
        return out

    ctl.model.effectiveness = timed_eff
    ctl.alloc.solve = timed_alloc
    model.reset(**reset)
    y = model.outputs()
    ctl.reset(y)
    t_ctl, t_fdm = [], []
    for _ in range(int(round(a.seconds / dt))):
        c = commander(model.t_s, y)
        t0 = time.perf_counter()
        u, _ = ctl.step(c, y)
        t1 = time.perf_counter()
        model.step(u)
        y = model.outputs()
        t2 = time.perf_counter()
        t_ctl.append(t1 - t0)
        t_fdm.append(t2 - t1)
    del ctl.model.effectiveness  # the class method again
    print(f"{len(t_ctl)} steps at {1 / dt:g} Hz, hover steps then transition to {y.v_c_mps[0]:.0f} m/s\n")
    print(f"{'per step':44s} {'median us':>9s} {'p99 us':>9s}")
    print(f"{'Controller.step (whole)':44s} {stats(t_ctl)}")
    print(f"{'  of which effectiveness (onboard model)':44s} {stats(parts['effectiveness'])}")
    print(f"{'  of which allocation (Allocator.solve)':44s} {stats(parts['allocation'])}")
    print(f"{'TiltwingModel.step + outputs':44s} {stats(t_fdm)}")
    ratio = np.median(t_ctl) / np.median(t_fdm)
    print(f"controller / fdm (medians): {ratio:.2f}\n")

    # closed-loop real-time factor, same scenario
    print(f"{'closed loop (run_closed_loop)':44s} {'wall s':>9s} {'x real time':>11s}")
    for log in (False, True):
        walls = []
        for _ in range(a.repeat):  # the machine is shared: report the median of the repeats
            t0 = time.perf_counter()
            run_closed_loop(commander, a.seconds, vehicle=veh, reset=reset, log=log)
            walls.append(time.perf_counter() - t0)
        wall = float(np.median(walls))
        print(
            f"{'log=' + str(log) + f' (median of {a.repeat}; best {a.seconds / min(walls):.1f}x)':44s} "
            f"{wall:9.2f} {a.seconds / wall:11.1f}"
        )
    t0 = time.perf_counter()
    model.reset(**reset)
    for _ in range(int(round(a.seconds / dt))):
        model.step(tr.u)
        model.outputs()
    wall = time.perf_counter() - t0
    print(f"{'fdm alone, constant trim command':44s} {wall:9.2f} {a.seconds / wall:11.1f}")
    print("target: closed loop >= 50x real time at 100 Hz")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
