"""Benchmark of the tilt-wing flight dynamics against JSBSim, side by side in one run.

Prints microseconds per RK4 step of the full model (actuators, 4 load evaluations with 8
propeller/strip stations, airframe, gear) and the real-time factor it implies at 100 and 200 Hz,
next to JSBSim (PyPI wheel, c172x) stepping the same number of steps at the same rates, and the
ratios. Also the cost of outputs(), forces_moments and the effectiveness matrix, and the same
calls compiled (numba, tiltwing_fdm.kernels) next to the same kernels run as plain Python
(kernels.pure_python(), every kernel's .py_func), with the ratio.

    python bench/bench_fdm.py [--steps 3000] [--repeat 5]

Run by hand, not in a loop: the machine is shared. Medians over the repeats are reported.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def _median_us(fn, n: int, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(n)
        times.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(times)


def tiltwing_runner(dt: float, case: str):
    from tiltwing_fdm.model import TiltwingModel
    from tiltwing_fdm.trim import trim_cruise, trim_hover
    from tiltwing_fdm.vehicle import load_vehicle

    v = load_vehicle()
    tr = trim_hover(v) if case == "hover" else trim_cruise(v, 50.0)
    m = TiltwingModel(v, dt)
    x0 = tr.state()

    def run(n, with_outputs=False):
        m.reset(r_n_m=x0[:3], euler_rad=x0[3:6], v_b_mps=x0[6:9], u=tr.u)
        u = tr.u
        for _ in range(n):
            m.step(u)
            if with_outputs:
                m.outputs()

    return run, v, tr


def jsbsim_runner(dt: float):
    import jsbsim

    f = jsbsim.FGFDMExec(jsbsim.get_default_root_dir(), None)
    f.set_debug_level(0)
    f.load_model("c172x")
    f.set_dt(dt)
    f["ic/h-sl-ft"] = 3000.0
    f["ic/vc-kts"] = 100.0
    f["ic/gamma-deg"] = 0.0
    f.run_ic()
    f["propulsion/set-running"] = -1

    def run(n):
        step = f.run
        for _ in range(n):
            step()

    return run


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    n, rep = a.steps, a.repeat
    runners = {}
    for hz in (100, 200):
        runners[(hz, "jsbsim")] = jsbsim_runner(1.0 / hz)
        for case in ("cruise", "hover"):
            run, _, _ = tiltwing_runner(1.0 / hz, case)
            runners[(hz, case)] = run
            runners[(hz, case + "+out")] = (lambda r: lambda k: r(k, True))(run)
    samples = {key: [] for key in runners}
    for _ in range(rep):  # interleaved: load on the machine hits all alike
        for key, fn in runners.items():
            samples[key].append(_median_us(fn, n, 1))
    med = {key: statistics.median(v) for key, v in samples.items()}
    rows = [
        (hz, label, med[(hz, case)], med[(hz, case + "+out")], med[(hz, "jsbsim")])
        for hz in (100, 200)
        for case, label in (("cruise", "cruise 50 m/s"), ("hover", "hover"))
    ]
    print(f"{n} steps per run, median of {rep} runs, same process, interleaved")
    print(
        f"{'rate':>6} {'case':<14} {'tiltwing us/step':>17} {'+outputs us':>12} {'RTF':>7} "
        f"{'JSBSim c172x us':>16} {'JSBSim RTF':>11} {'tiltwing/JSBSim time':>21}"
    )
    for hz, case, us, us_out, jsb in rows:
        dt_us = 1e6 / hz
        print(
            f"{hz:>4}Hz {case:<14} {us:17.1f} {us_out:12.1f} {dt_us / us:7.0f} {jsb:16.1f} "
            f"{dt_us / jsb:11.0f} {us / jsb:21.1f}"
        )
    # pieces the controller calls
    from tiltwing_model.effectiveness import pseudo_control_effectiveness

    from tiltwing_fdm.model import forces_moments

    _, v, tr = tiltwing_runner(0.01, "cruise")
    x = tr.state()
    k = max(200, n // 10)
    fm_us = _median_us(lambda m: [forces_moments(x, tr.u, v) for _ in range(m)], k, rep)
    eff_us = _median_us(lambda m: [pseudo_control_effectiveness(x, tr.u, v) for _ in range(m)], k, rep)
    print(
        f"forces_moments (numpy in/out): {fm_us:.1f} us   pseudo_control_effectiveness: {eff_us:.1f} us"
        f"  ({eff_us / fm_us:.1f} x one load evaluation)"
    )
    print(f"target: <= 100 us per step at 100 Hz (RTF >= 100); met: {all(r[2] <= 100.0 for r in rows if r[0] == 100)}")
    compiled_vs_python(n, rep)
    return 0


def compiled_vs_python(n: int, rep: int) -> None:
    """The same calls compiled and as plain Python (kernels.pure_python), interleaved, 100 Hz."""
    from tiltwing_model.effectiveness import pseudo_control_effectiveness

    from tiltwing_fdm import kernels
    from tiltwing_fdm.model import forces_moments

    n_py = max(50, n // 20)  # plain Python is slow: fewer calls per run
    calls = {}
    for case in ("hover", "cruise"):
        run, v, tr = tiltwing_runner(0.01, case)
        x = tr.state()
        calls[f"TiltwingModel.step, {case}"] = run
        calls[f"step + outputs, {case}"] = (lambda r: lambda k: r(k, True))(run)
        calls[f"forces_moments, {case}"] = (
            lambda x0, u0, v0: lambda k: [forces_moments(x0, u0, v0) for _ in range(k)]
        )(x, tr.u, v)
        calls[f"pseudo_control_effectiveness, {case}"] = (
            lambda x0, u0, v0: lambda k: [pseudo_control_effectiveness(x0, u0, v0) for _ in range(k)]
        )(x, tr.u, v)
    jit = {key: [] for key in calls}
    py = {key: [] for key in calls}
    for _ in range(rep):
        for key, fn in calls.items():
            jit[key].append(_median_us(fn, n, 1))
            with kernels.pure_python():
                py[key].append(_median_us(fn, n_py, 1))
    print(
        f"\ncompiled (numba) vs the same kernels as plain Python (.py_func), 100 Hz, median of {rep} "
        f"runs of {n} / {n_py} calls, interleaved"
    )
    print(f"{'call':<40} {'compiled us':>12} {'plain Python us':>16} {'python/compiled':>16}")
    med = {}
    for key in calls:
        a, b = statistics.median(jit[key]), statistics.median(py[key])
        med[key] = a
        print(f"{key:<40} {a:12.1f} {b:16.1f} {b / a:16.1f}")
    so = max(med["step + outputs, hover"], med["step + outputs, cruise"])
    ef = max(med["pseudo_control_effectiveness, hover"], med["pseudo_control_effectiveness, cruise"])
    print(
        f"targets: step + outputs <= 25 us: {so:.1f} us, met {so <= 25.0}; "
        f"effectiveness <= 10 us: {ef:.1f} us, met {ef <= 10.0}"
    )


if __name__ == "__main__":
    np.seterr(all="raise")
    raise SystemExit(main())
