"""Dask worker preload for clearance campaigns: a worker started with

    dask worker tcp://SCHEDULER:8786 --nthreads 1 --preload tiltwing_tools.campaign_preload

imports the campaign's modules, loads the compiled kernels from their cache and reads the
parameter files before it takes its first run (Dask calls :func:`dask_setup` at worker start).
Without it a fresh worker does all that inside its first run of the first campaign: about 1 s,
which on a 6-run campaign of 2 workers was a quarter of a paper-mission run per run
(docs/performance.md, campaign throughput). It also stops the worker's statistical profiler,
which cost a run about 10 %. One thread per worker: a run holds the GIL for all but OSQP's
solve, so threads of one worker would take turns.
"""

from __future__ import annotations

import os
import time

WARM_T_MAX_S = 1.0  # simulated s of the warm-up flight: every stage of the chain runs once


def warm_up(params_dir: str | None = None) -> float:
    """Fly the default paper mission for WARM_T_MAX_S through tiltwing_tools.campaign_run.run_case
    (imports, kernels, parameter cache); returns the wall time it took (s). ``params_dir``: the
    campaign's parameter directory (None: the workspace's, TILTWING_PARAMS_DIR)."""
    from .campaign_run import run_case
    from .campaign_spec import CampaignSpec

    t0 = time.perf_counter()
    row = run_case(
        CampaignSpec(name="warm", seed=0, t_max_s=WARM_T_MAX_S), {"run_id": "warm", "seed": 0, "inputs": {}}, params_dir
    )
    if row["status"] == "error":
        raise RuntimeError(f"tiltwing campaign preload: the warm-up flight failed: {row['error']}")
    return time.perf_counter() - t0


# the worker's statistical profiler: every 10 ms its event loop takes the GIL and walks the task
# thread's stack; a paper-mission run took 3.4-3.7 s with it and 3.0-3.3 s without it in a
# one-worker LocalCluster (2026-12-18)
PROFILER_CALLBACKS = ("profile", "profile-cycle")


def dask_setup(worker=None) -> None:
    """Dask's preload hook: stop the worker's profiler (PROFILER_CALLBACKS; the same as
    ``distributed.worker.profile.enabled: false``), then warm the worker up
    (TILTWING_PARAMS_DIR picks the parameters)."""
    for name in PROFILER_CALLBACKS:
        callback = getattr(worker, "periodic_callbacks", {}).pop(name, None)
        if callback is not None:
            callback.stop()
    wall_s = warm_up(os.environ.get("TILTWING_PARAMS_DIR") or None)
    print(f"[tiltwing] campaign worker warmed up in {wall_s:.2f} s, profiler off", flush=True)
