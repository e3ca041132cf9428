"""``tiltwing campaign SPEC.yaml``: a clearance campaign, many in-process chains, one table.

Each case of the spec (tiltwing_tools.campaign_spec: grid or random draws of release instants,
plant-model mismatch factors, parameter values and random stick sequences) is flown by the
in-process chain and judged (tiltwing_tools.campaign_run); each finished run appends one row to
``OUT/results.csv`` at once (flushed), so a campaign that is interrupted (Ctrl-C, a lost machine)
resumes where it stopped: the same command again skips the runs already in the table (the spec
must be unchanged; its digest is kept in ``OUT/spec.json``). Ctrl-C (or SIGTERM, SIGHUP) lets the
runs in flight finish and write their rows; a second Ctrl-C stops at once. A run that fails keeps its inputs
and its error in its row (status ``error``, its traceback in ``OUT/errors/``).

Where the runs go:

* default: ``--workers N`` local processes (default: the number of cores), plain
  ``concurrent.futures`` (1: in this process);
* ``--scheduler ADDRESS``: an existing Dask distributed scheduler (``tcp://host:8786``), for a
  cluster. Dask was chosen over Ray because it is a pure-Python wheel whose workers are ordinary
  processes started by ``dask worker`` (or ``LocalCluster``), and a campaign needs only
  submit-and-collect of independent tasks; Ray brings a C++ runtime, an object store and a
  dashboard per node, far heavier on a 2-core machine. Every worker needs this workspace
  (``source scripts/env.sh``), as the runs import its packages. Start the workers with the
  campaign preload, one thread each::

      dask scheduler --host 127.0.0.1
      dask worker tcp://127.0.0.1:8786 --nworkers 2 --nthreads 1 --preload tiltwing_tools.campaign_preload

  (tiltwing_tools.campaign_preload: the imports and kernel loads happen at worker start, not in
  a campaign's first runs, and the worker's profiler, which cost a run about 10 %, is off).

Every run is deterministic per seed wherever it runs. At the end: ``OUT/summary.txt`` (counts by
status, the worst margins with their inputs, the energy drawn) and ``OUT/summary.png`` (a histogram per envelope
margin, runs that failed in red).
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import json
import multiprocessing
import os
import signal
import sys
import time
from pathlib import Path

from .campaign_run import RESULT_COLUMNS, run_case
from .campaign_spec import CampaignSpec, SpecError, cases, load_spec

MARGINS = ("margin_phi_deg", "margin_theta_deg", "margin_v_max_mps", "margin_v_min_mps", "margin_sink_mps")


def columns(case_list: list[dict]) -> list[str]:
    inputs = sorted({f"in.{k}" for c in case_list for k in c["inputs"]})
    return ["run_id", "seed", *inputs, *RESULT_COLUMNS]


def read_rows(path: Path) -> list[dict]:
    """Rows of a results table; a last line cut short by an interruption is dropped."""
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [r for r in rows if r.get("wall_s") not in (None, "")]


class Table:
    """results.csv, one row appended and flushed per finished run."""

    def __init__(self, path: Path, cols: list[str]):
        self.path, self.cols = path, cols
        kept = read_rows(path)
        with open(path, "w", newline="") as f:  # rewritten: a cut-off last line goes
            w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
            w.writeheader()
            w.writerows(kept)
        self.done = {r["run_id"] for r in kept}
        self._f = open(path, "a", newline="")
        self._w = csv.DictWriter(self._f, fieldnames=cols, extrasaction="ignore")

    def add(self, row: dict) -> None:
        self._w.writerow(row)
        self._f.flush()
        os.fsync(self._f.fileno())
        self.done.add(row["run_id"])

    def close(self) -> None:
        self._f.close()


class Engine:
    """Where the runs go: rows(todo, stopping) yields the row of each case as its run finishes;
    close(cancel) ends the engine (cancel: drop what is in flight).

    The pool and the cluster hold at most a window of runs submitted at a time (the workers plus
    one queued each, so none waits for work): the runs in flight are exactly those submitted.
    Once ``stopping()`` is true no run is submitted any more and the ones in flight finish and
    are yielded, so a stop request loses no run that had started."""

    def __init__(self, spec: CampaignSpec, params_dir: str | None, workers: int, scheduler: str | None):
        self.spec, self.params_dir, self.workers, self.scheduler = spec, params_dir, workers, scheduler
        self._pool = self._client = None
        self._live: set = set()
        if scheduler:
            from distributed import Client

            self._client = Client(scheduler, timeout="20s")
        elif workers > 1:
            from concurrent.futures import ProcessPoolExecutor

            # the workers leave Ctrl-C to this process, which lets the runs in flight finish
            self._pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_interrupts)

    def rows(self, todo: list[dict], stopping=lambda: False):
        if self._pool is None and self._client is None:
            for c in todo:
                if stopping():
                    return
                yield run_case(self.spec, c, self.params_dir)
            return
        if self._client is not None:
            from distributed import wait

            window = 2 * max(1, sum(self._client.nthreads().values()))

            def submit(c):
                return self._client.submit(run_case, self.spec, c, self.params_dir, pure=False)

            def first_done(fs):
                return wait(fs, return_when="FIRST_COMPLETED").done
        else:
            from concurrent.futures import FIRST_COMPLETED, wait

            window = 2 * self.workers

            def submit(c):
                return self._pool.submit(run_case, self.spec, c, self.params_dir)

            def first_done(fs):
                return wait(fs, return_when=FIRST_COMPLETED).done

        pending, live = iter(todo), self._live
        while True:
            while len(live) < window and not stopping():
                c = next(pending, None)
                if c is None:
                    break
                live.add(submit(c))
            if not live:
                return
            for fut in first_done(list(live)):
                live.discard(fut)
                yield fut.result()

    def close(self, cancel: bool) -> None:
        if self._pool is not None:
            if cancel:  # stop at once: the runs in flight are lost (their rows were never written)
                self._pool.shutdown(wait=False, cancel_futures=True)
                for proc in multiprocessing.active_children():
                    proc.terminate()
                    proc.join(timeout=5)
            else:
                self._pool.shutdown(wait=True)
        if self._client is not None:
            if cancel and self._live:
                self._client.cancel(list(self._live))  # nothing left running on the cluster
            self._client.close()


def _ignore_interrupts() -> None:
    """Pool worker start: Ctrl-C is the campaign process's to handle (it lets the runs in flight
    finish); SIGTERM and SIGHUP end the worker (a forked worker would otherwise inherit the
    campaign's StopRequest handler and outlive a stop at once)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


class StopRequest:
    """Ctrl-C, SIGTERM or SIGHUP once: stop after the runs in flight (their rows are written);
    a second time: stop at once (the runs in flight are lost, the table stays complete)."""

    def __init__(self) -> None:
        self.requested = False

    def install(self, say=print) -> None:
        def on_signal(signum, frame):
            if self.requested:
                raise KeyboardInterrupt
            self.requested = True
            say("[campaign] stopping after the runs in flight (Ctrl-C again: stop now)")

        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, on_signal)


def run_campaign(
    spec: CampaignSpec,
    out: Path,
    workers: int = 1,
    scheduler: str | None = None,
    params_dir: str | None = None,
    limit: int | None = None,
    progress=print,
    stop: StopRequest | None = None,
) -> list[dict]:
    """Fly every case not yet in OUT/results.csv; returns all rows of the table. Raises
    KeyboardInterrupt when ``stop`` was requested (after the rows of the runs that finished)."""
    out.mkdir(parents=True, exist_ok=True)
    meta = out / "spec.json"
    if meta.is_file():
        old = json.loads(meta.read_text())
        if old.get("digest") != spec.digest():
            raise SpecError(
                f"{out} holds results of another spec ({old.get('source')}, digest {old.get('digest')}); "
                "choose another --out or remove the folder"
            )
    meta.write_text(json.dumps({"digest": spec.digest(), "source": spec.source, "name": spec.name}, indent=1))
    all_cases = cases(spec)
    table = Table(out / "results.csv", columns(all_cases))
    todo = [c for c in all_cases if c["run_id"] not in table.done][:limit]
    progress(
        f"[campaign] {spec.name}: {len(all_cases)} runs, {len(table.done)} already in {out / 'results.csv'}, "
        f"{len(todo)} to fly on {'scheduler ' + scheduler if scheduler else f'{workers} local worker(s)'}"
    )
    engine = Engine(spec, params_dir, workers, scheduler)
    t0, n, cancel = time.monotonic(), 0, False
    stopping = (lambda: stop.requested) if stop is not None else (lambda: False)
    try:
        for row in engine.rows(todo, stopping):
            if row.get("traceback"):
                (out / "errors").mkdir(exist_ok=True)
                (out / "errors" / f"{row['run_id']}.txt").write_text(row["traceback"])
            table.add(row)
            n += 1
            eta = (time.monotonic() - t0) / n * (len(todo) - n)
            progress(
                f"[campaign] {n}/{len(todo)} {row['run_id']} {row['status']}"
                f"{' (' + row['error'] + ')' if row['error'] else ''} in {row['wall_s']:.1f} s; eta {eta:.0f} s"
            )
        if n < len(todo):  # stopped: the runs in flight have finished and are in the table
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        cancel = True
        progress(
            f"[campaign] interrupted: {n} runs finished in this session are in the table; run the same "
            "command again to go on"
        )
        raise
    finally:
        engine.close(cancel)
        table.close()
    return read_rows(out / "results.csv")


def summary_lines(rows: list[dict]) -> list[str]:
    """Counts by status, the worst margin of each kind with the run's inputs, and the energy the
    runs drew (min, median, max over the runs flown)."""
    by = {}
    for r in rows:
        by[r["status"]] = by.get(r["status"], 0) + 1
    lines = [f"{len(rows)} runs: " + ", ".join(f"{k} {v}" for k, v in sorted(by.items()))]
    flown = [r for r in rows if r["status"] != "error"]
    for m in MARGINS:
        vals = [(float(r[m]), r) for r in flown if r[m] not in ("", None)]
        if not vals:
            continue
        v, r = min(vals, key=lambda x: x[0])
        ins = ", ".join(f"{k[3:]}={r[k]}" for k in r if k.startswith("in."))
        lines.append(f"worst {m}: {v:.3f} in {r['run_id']} ({ins or 'no varied input'})")
    energy = sorted(float(r["energy_kwh"]) for r in flown if r.get("energy_kwh") not in ("", None))
    if energy:
        lines.append(
            f"energy_kwh over {len(energy)} runs: min {energy[0]:.3f}, median {energy[len(energy) // 2]:.3f}, "
            f"max {energy[-1]:.3f} kWh"
        )
    for r in rows:
        if r["status"] == "error":
            lines.append(f"error in {r['run_id']}: {r['error']}")
    return lines


def plot_summary(rows: list[dict], png: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(MARGINS), figsize=(3.2 * len(MARGINS), 3.2))
    for ax, m in zip(axes, MARGINS):
        good = [float(r[m]) for r in rows if r[m] not in ("", None) and r["status"] == "ok"]
        bad = [float(r[m]) for r in rows if r[m] not in ("", None) and r["status"] != "ok"]
        ax.hist([good, bad], bins=15, stacked=True, color=["#4a7fb5", "#d04040"], label=["ok", "failed"])
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_title(m.replace("margin_", ""), fontsize=9)
    axes[0].legend(fontsize=8)
    fig.suptitle("envelope margins (bound minus extreme; < 0 outside)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return png


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing campaign", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("spec", type=Path, help="campaign spec (YAML, see tiltwing_tools.campaign_spec)")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: runs/campaign-<name>-<date-time>)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local worker processes (default: cores)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="Dask scheduler address, e.g. tcp://127.0.0.1:8786 (workers: dask worker ADDRESS --nthreads 1 "
        "--preload tiltwing_tools.campaign_preload)",
    )
    p.add_argument("--params-dir", type=Path, default=None, help="parameter files (default: the workspace params/)")
    p.add_argument("--limit", type=int, default=None, help="fly at most this many of the remaining runs")
    opts = p.parse_args(argv)
    if opts.workers < 1:
        p.error("--workers must be >= 1")
    try:
        spec = load_spec(opts.spec)
    except SpecError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    root = Path(os.environ.get("TILTWING_ROOT", Path.cwd()))
    out = opts.out or root / "runs" / f"campaign-{spec.name}-{_dt.datetime.now().strftime('%Y%m%d-%H%M%S')}"
    stop = StopRequest()
    stop.install()
    try:
        rows = run_campaign(
            spec,
            out,
            opts.workers,
            opts.scheduler,
            str(opts.params_dir) if opts.params_dir else None,
            opts.limit,
            stop=stop,
        )
    except SpecError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    lines = summary_lines(rows)
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    png = plot_summary(rows, out / "summary.png")
    print("\n".join(lines))
    print(f"[campaign] table {out / 'results.csv'}, summary {out / 'summary.txt'}, figure {png}")
    return 0 if all(r["status"] == "ok" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
