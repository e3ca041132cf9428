"""Benchmark of campaign throughput: one worker, two local workers and a Dask cluster, side by side.

The same small campaign (N runs of the paper mission, each with its own small plant-mass
mismatch so no two runs are the same case; full missions unless --t-max shortens them) is flown
in one run of this script, through tiltwing_tools.campaign.run_campaign as `tiltwing campaign`
flies it:

1. one worker (``--workers 1``: the runs in this process, one after another; the modules are
   imported and the numba kernels loaded before the clock starts, the best case for one worker);
2. the local process pool (``--workers W``, default 2): a fresh pool, so its processes' start,
   imports and kernel loads are inside the time;
3. a Dask LocalCluster of W single-threaded worker processes (started before the clock, as a
   cluster exists before ``--scheduler ADDRESS`` is given; its workers import on their first run
   like the pool's).

Printed: wall time of each, the speed-up of the pool over one worker (target: >= 1.8x with 2
workers), and the cluster path's overhead per run: (T_dask - T_pool) W / N, the extra wall time
of each run in a worker's timeline, as a percentage of one paper-mission run's wall time (T_1 / N,
target <= 5 %). Also each engine's dispatch overhead per run, T W / N minus the mean of the runs'
own wall_s (the time inside run_case). The machine is shared: --repeat R alternates the pool and
the cluster R times and reports each pair and the median.

    python bench/bench_campaign.py [--runs 4] [--workers 2] [--t-max S] [--repeat 1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from tiltwing_common.params import find_params_dir
from tiltwing_tools.campaign import run_campaign
from tiltwing_tools.campaign_run import run_case
from tiltwing_tools.campaign_spec import load_spec

SPEC = """name: bench
seed: 7
pilot: mission
mission: {mission}
t_max_s: {t_max}
rate_hz: 100
random:
  n: {n}
  factors:
    plant.mass_kg: {{uniform: [0.98, 1.02]}}
"""


def timed(spec, out: Path, **kw) -> tuple[float, list[dict]]:
    t0 = time.perf_counter()
    rows = run_campaign(spec, out, progress=lambda s: None, **kw)
    return time.perf_counter() - t0, rows


def dispatch_per_run(t_s: float, workers: int, rows: list[dict]) -> float:
    """Worker-timeline time per run not spent inside run_case (s)."""
    return t_s * workers / len(rows) - statistics.mean(float(r["wall_s"]) for r in rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=4, help="runs in the campaign (N)")
    ap.add_argument("--workers", type=int, default=2, help="workers of the pool and of the cluster (W)")
    ap.add_argument("--t-max", type=float, default=400.0, help="simulated seconds at most per run (400: full mission)")
    ap.add_argument("--repeat", type=int, default=1, help="pool / cluster pairs, alternated")
    a = ap.parse_args(argv)
    from distributed import LocalCluster

    mission = Path(find_params_dir()) / "missions" / "paper_mission.yaml"
    with tempfile.TemporaryDirectory(prefix="bench_campaign_") as tmp:
        tmp = Path(tmp)
        (tmp / "spec.yaml").write_text(SPEC.format(mission=mission, t_max=a.t_max, n=a.runs))
        spec = load_spec(tmp / "spec.yaml")
        short = load_spec(tmp / "spec.yaml")
        short.t_max_s = 1.0
        run_case(short, {"run_id": "warm", "seed": 0, "inputs": {}})  # imports and kernels, off the clock
        print(
            f"[bench] load average {os.getloadavg()[0]:.2f}; {a.runs} runs, t_max {a.t_max:g} s, {a.workers} workers",
            flush=True,
        )

        t1, rows1 = timed(spec, tmp / "one", workers=1)
        mission_wall = t1 / a.runs
        statuses = sorted({r["status"] for r in rows1})
        print(
            f"[bench] one worker: {t1:.1f} s ({mission_wall:.2f} s per run; statuses {', '.join(statuses)}; "
            f"load average {os.getloadavg()[0]:.2f})",
            flush=True,
        )
        pairs = []
        for i in range(a.repeat):
            tp, rows_p = timed(spec, tmp / f"pool{i}", workers=a.workers)
            print(f"[bench] pair {i + 1}: pool {tp:.1f} s (load average {os.getloadavg()[0]:.2f})", flush=True)
            # a fresh cluster per pair, its workers cold as the pool's; started off the clock
            with LocalCluster(
                n_workers=a.workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
            ) as cluster:
                td, rows_d = timed(spec, tmp / f"dask{i}", scheduler=cluster.scheduler_address)
            pairs.append((tp, td, rows_p, rows_d))
            print(f"[bench] pair {i + 1}: cluster {td:.1f} s (load average {os.getloadavg()[0]:.2f})", flush=True)

    print()
    print("| engine | wall (s) | per run (s) | dispatch per run (s) | speed-up over one worker |")
    print("|---|---|---|---|---|")
    print(f"| 1 worker, in process | {t1:.1f} | {t1 / a.runs:.2f} | {dispatch_per_run(t1, 1, rows1):.3f} | 1.00x |")
    for i, (tp, td, rows_p, rows_d) in enumerate(pairs):
        tag = f" ({i + 1})" if a.repeat > 1 else ""
        print(
            f"| {a.workers} workers, process pool{tag} | {tp:.1f} | {tp / a.runs:.2f} "
            f"| {dispatch_per_run(tp, a.workers, rows_p):.3f} | {t1 / tp:.2f}x |"
        )
        print(
            f"| Dask LocalCluster, {a.workers} workers{tag} | {td:.1f} | {td / a.runs:.2f} "
            f"| {dispatch_per_run(td, a.workers, rows_d):.3f} | {t1 / td:.2f}x |"
        )
    speedups = [t1 / tp for tp, _, _, _ in pairs]
    overheads = [100.0 * (td - tp) * a.workers / a.runs / mission_wall for tp, td, _, _ in pairs]
    print()
    print(
        f"pool speed-up, {a.workers} workers over 1: {statistics.median(speedups):.2f}x "
        f"(target >= 1.8x with 2 workers){'; pairs ' + ', '.join(f'{s:.2f}x' for s in speedups) if a.repeat > 1 else ''}"
    )
    print(
        f"cluster overhead per run: {statistics.median(overheads):+.1f} % of a run's wall time "
        f"({mission_wall:.2f} s; target <= 5 %)"
        f"{'; pairs ' + ', '.join(f'{o:+.1f} %' for o in overheads) if a.repeat > 1 else ''}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
