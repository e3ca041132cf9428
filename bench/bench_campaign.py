"""Benchmark of campaign throughput: one worker, two local workers and a Dask cluster, side by side.

The same small campaign (N runs of the paper mission, each with its own small plant-mass
mismatch so no two runs are the same case; full missions unless --t-max shortens them) is flown
in one run of this script, through tiltwing_tools.campaign.run_campaign as `tiltwing campaign`
flies it:

1. one worker (``--workers 1``: the runs in this process, one after another; the modules are
   imported and the numba kernels loaded before the clock starts, the best case for one worker);
2. the local process pool (``--workers W``, default 2): a fresh pool, so its processes' start,
   imports and kernel loads are inside the time;
3. a Dask LocalCluster of W single-threaded worker processes started with the campaign preload
   (tiltwing_tools.campaign_preload, as the docs start a cluster's workers), before the clock, as
   a cluster exists before ``--scheduler ADDRESS`` is given;
4. the same cluster without the preload ("cold"): its workers import the workspace and load the
   kernels on their first run (about 1 s each), inside the time.

Printed: wall time of each, the speed-up of the pool over one worker (target: >= 1.8x with 2
workers), and the cluster path's overhead per run: (T_dask - T_pool) W / N, the extra wall time
of each run in a worker's timeline, as a percentage of one paper-mission run's wall time (T_1 / N,
target <= 5 %), for the preloaded cluster and the cold one. Also each engine's dispatch overhead
per run, T W / N minus the mean of the runs' own wall_s (the time inside run_case). The machine
is shared: --repeat R runs R rounds of all four, each ratio taken within its round, and reports
each round and the median.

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

PRELOAD = "tiltwing_tools.campaign_preload"  # the workers' preload the docs give (dask worker --preload)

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
    ap.add_argument(
        "--repeat", type=int, default=1, help="rounds of pool, preloaded cluster and cold cluster, alternated"
    )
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

        rounds = []  # per round: engine -> (wall s, rows); each round has its own one-worker time
        for i in range(a.repeat):
            t1, rows1 = timed(spec, tmp / f"one{i}", workers=1)
            statuses = sorted({r["status"] for r in rows1})
            print(
                f"[bench] round {i + 1}: one worker {t1:.1f} s ({t1 / a.runs:.2f} s per run; statuses "
                f"{', '.join(statuses)}; load average {os.getloadavg()[0]:.2f})",
                flush=True,
            )
            tp, rows_p = timed(spec, tmp / f"pool{i}", workers=a.workers)
            print(f"[bench] round {i + 1}: pool {tp:.1f} s (load average {os.getloadavg()[0]:.2f})", flush=True)
            # a fresh cluster per round, started off the clock: preloaded, then cold
            runs = {}
            for kind, preload in (("cluster", [PRELOAD]), ("cold cluster", [])):
                with LocalCluster(
                    n_workers=a.workers,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    preload=preload,
                ) as cluster:
                    runs[kind] = timed(spec, tmp / f"{kind.replace(' ', '_')}{i}", scheduler=cluster.scheduler_address)
                print(
                    f"[bench] round {i + 1}: {kind} {runs[kind][0]:.1f} s (load average {os.getloadavg()[0]:.2f})",
                    flush=True,
                )
            rounds.append({"one": (t1, rows1), "pool": (tp, rows_p), **runs})

    print()
    print("| engine | wall (s) | per run (s) | dispatch per run (s) | speed-up over one worker |")
    print("|---|---|---|---|---|")
    names = {
        "one": "1 worker, in process",
        "pool": f"{a.workers} workers, process pool",
        "cluster": f"Dask LocalCluster, {a.workers} workers, preloaded",
        "cold cluster": f"Dask LocalCluster, {a.workers} workers, cold",
    }
    for i, rnd in enumerate(rounds):
        tag = f" ({i + 1})" if a.repeat > 1 else ""
        t1 = rnd["one"][0]
        for kind, (t, rows) in rnd.items():
            workers = 1 if kind == "one" else a.workers
            print(
                f"| {names[kind]}{tag} | {t:.1f} | {t / a.runs:.2f} | {dispatch_per_run(t, workers, rows):.3f} "
                f"| {t1 / t:.2f}x |"
            )

    def summary(values, unit):
        rounds_text = "; rounds " + ", ".join(f"{v:{unit}}" for v in values) if len(values) > 1 else ""
        return f"{statistics.median(values):{unit}}", rounds_text

    speedups = [rnd["one"][0] / rnd["pool"][0] for rnd in rounds]
    med, each = summary(speedups, ".2f")
    print()
    print(f"pool speed-up, {a.workers} workers over 1 (same round): {med}x (target >= 1.8x with 2 workers){each}")
    for kind in ("cluster", "cold cluster"):
        overheads = [
            100.0 * (rnd[kind][0] - rnd["pool"][0]) * a.workers / a.runs / (rnd["one"][0] / a.runs) for rnd in rounds
        ]
        med, each = summary(overheads, "+.1f")
        target = "; target <= 5 %, workers preloaded as the docs start them" if kind == "cluster" else ""
        print(f"{kind} overhead per run: {med} % of a run's wall time (one worker, same round{target}){each}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
