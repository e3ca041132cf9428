"""Per-tick trace of a paced loop, with the signals that explain a late tick beside each one.

A real-time node calls :meth:`StepTrace.tick` at the top of its periodic callback and
:meth:`StepTrace.done` at its end. Each tick row holds, at the callback's entry:

* ``t_s``: wall time (time.monotonic, s) and ``t_end_s`` at the callback's end;
* ``thread_cpu_s`` (time.thread_time of the calling thread) and ``process_cpu_s``
  (time.process_time, every thread): CPU actually used;
* ``run_ns``, ``wait_ns``, ``slices`` of the calling thread from /proc/thread-self/schedstat
  (Linux): nanoseconds on a CPU, nanoseconds runnable but waiting on a run queue, times it was
  scheduled in;
* ``minflt``, ``majflt``, ``nvcsw``, ``nivcsw`` of the thread (getrusage RUSAGE_THREAD): page faults
  and voluntary / involuntary context switches;
* ``steps``: the steps the callback took (given to :meth:`done`).

Every collection of Python's cyclic garbage collector in the process is logged as well (gc.callbacks):
start and stop wall time, generation, objects collected.

A gap between two tick entries is then read by what grew over it (:func:`explain_gaps`): the
thread's CPU time (it ran: in a collection, or in other callbacks), its run-queue wait (it was
runnable but the CPU was given to other processes), or neither (it slept or was blocked: a timer
that fired late, a lock, a blocking call). The rows live in preallocated numpy arrays, so tracing
itself allocates no Python objects per tick (it would feed the collector it watches).

Enabled in a node by ``$TILTWING_STEP_TRACE=<dir>``; :meth:`StepTrace.save` writes
``<dir>/<name>-<pid>.npz``. Pure Python and numpy, no rclpy.
"""

from __future__ import annotations

import gc
import os
import resource
import time

import numpy as np

TRACE_ENV = "TILTWING_STEP_TRACE"
TICK_FIELDS = (
    "t_s",
    "t_end_s",
    "thread_cpu_s",
    "process_cpu_s",
    "run_ns",
    "wait_ns",
    "slices",
    "minflt",
    "majflt",
    "nvcsw",
    "nivcsw",
    "steps",
)
GC_FIELDS = ("start_s", "stop_s", "generation", "collected")


class StepTrace:
    """Rows of :data:`TICK_FIELDS` per tick and :data:`GC_FIELDS` per collection, up to
    ``capacity`` ticks (later ticks overwrite the oldest: a ring) and ``capacity // 4`` collections."""

    def __init__(self, name: str, capacity: int = 400_000) -> None:
        self.name = name
        self.ticks = np.zeros((capacity, len(TICK_FIELDS)))
        self.gcs = np.zeros((max(16, capacity // 4), len(GC_FIELDS)))
        self.n_ticks = 0
        self.n_gcs = 0
        self._gc_start = 0.0
        self._row = None
        try:
            self._sched_fd = os.open("/proc/thread-self/schedstat", os.O_RDONLY)
        except OSError:
            self._sched_fd = None
        gc.callbacks.append(self._on_gc)

    def _schedstat(self) -> tuple[int, int, int]:
        if self._sched_fd is None:
            return 0, 0, 0
        run, wait, slices = os.pread(self._sched_fd, 100, 0).split()
        return int(run), int(wait), int(slices)

    def _on_gc(self, phase: str, info: dict) -> None:
        now = time.monotonic()
        if phase == "start":
            self._gc_start = now
            return
        row = self.gcs[self.n_gcs % len(self.gcs)]
        row[0], row[1], row[2], row[3] = self._gc_start, now, info["generation"], info["collected"]
        self.n_gcs += 1

    def tick(self) -> None:
        """At the callback's entry: the row's time, CPU, scheduler and fault counters."""
        row = self.ticks[self.n_ticks % len(self.ticks)]
        row[0] = time.monotonic()
        row[2] = time.thread_time()
        row[3] = time.process_time()
        row[4], row[5], row[6] = self._schedstat()
        ru = resource.getrusage(resource.RUSAGE_THREAD)
        row[7], row[8], row[9], row[10] = ru.ru_minflt, ru.ru_majflt, ru.ru_nvcsw, ru.ru_nivcsw
        self._row = row

    def done(self, steps: int) -> None:
        """At the callback's end: its end time and the steps it took."""
        if self._row is None:
            return
        self._row[1] = time.monotonic()
        self._row[11] = steps
        self._row = None
        self.n_ticks += 1

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded rows in time order: {'ticks': (n, len(TICK_FIELDS)), 'gcs': (m, 4)}."""

        def ordered(a, n):
            if n <= len(a):
                return a[:n].copy()
            k = n % len(a)
            return np.concatenate([a[k:], a[:k]])

        return {"ticks": ordered(self.ticks, self.n_ticks), "gcs": ordered(self.gcs, self.n_gcs)}

    def save(self, out_dir: str) -> str:
        """Write <out_dir>/<name>-<pid>.npz (arrays plus the field names); returns its path."""
        os.makedirs(out_dir, exist_ok=True)
        path = os.path.join(out_dir, f"{self.name}-{os.getpid()}.npz")
        a = self.arrays()
        np.savez(
            path,
            ticks=a["ticks"],
            gcs=a["gcs"],
            tick_fields=np.array(TICK_FIELDS),
            gc_fields=np.array(GC_FIELDS),
            gc_threshold=np.array(gc.get_threshold()),
            gc_frozen=np.array(gc.get_freeze_count()),
        )
        return path

    def close(self) -> None:
        if self._on_gc in gc.callbacks:
            gc.callbacks.remove(self._on_gc)
        if self._sched_fd is not None:
            os.close(self._sched_fd)
            self._sched_fd = None


def from_env(name: str, environ: dict | None = None) -> StepTrace | None:
    """A StepTrace if ``$TILTWING_STEP_TRACE`` names a directory, else None."""
    env = os.environ if environ is None else environ
    return StepTrace(name) if env.get(TRACE_ENV, "").strip() else None


def explain_gaps(ticks: np.ndarray, gcs: np.ndarray, min_gap_s: float) -> list[dict]:
    """Every gap of at least ``min_gap_s`` between two tick entries, with what grew over it.

    Over the gap from entry i to entry i+1 (``ticks`` rows as :data:`TICK_FIELDS`): ``gap_s``;
    ``thread_cpu_s`` and ``process_cpu_s`` used; ``runq_s``, the thread's run-queue wait; ``gc_s``,
    the time of the collections that overlap the gap, and the highest generation among them;
    ``majflt``, ``nivcsw``. ``cause`` is the largest share of the gap among: 'gc' (collections),
    'cpu' (the thread ran, outside collections), 'runqueue' (runnable, not running) and 'off-cpu'
    (the rest: sleeping or blocked, the thread neither ran nor waited for a CPU)."""
    f = {k: i for i, k in enumerate(TICK_FIELDS)}
    t = ticks[:, f["t_s"]]
    rows = []
    for i in np.flatnonzero(np.diff(t) >= min_gap_s):
        a, b = ticks[i], ticks[i + 1]
        gap = b[f["t_s"]] - a[f["t_s"]]
        over = (gcs[:, 1] > a[f["t_s"]]) & (gcs[:, 0] < b[f["t_s"]]) if len(gcs) else np.zeros(0, bool)
        gc_s = float(np.sum(np.minimum(gcs[over, 1], b[f["t_s"]]) - np.maximum(gcs[over, 0], a[f["t_s"]])))
        cpu = b[f["thread_cpu_s"]] - a[f["thread_cpu_s"]]
        runq = (b[f["wait_ns"]] - a[f["wait_ns"]]) * 1e-9
        shares = {
            "gc": gc_s,
            "cpu": max(0.0, cpu - gc_s),
            "runqueue": runq,
            "off-cpu": max(0.0, gap - cpu - runq),
        }
        rows.append(
            {
                "t_s": float(a[f["t_s"]]),
                "gap_s": float(gap),
                "thread_cpu_s": float(cpu),
                "process_cpu_s": float(b[f["process_cpu_s"]] - a[f["process_cpu_s"]]),
                "runq_s": float(runq),
                "gc_s": gc_s,
                "gc_generation": int(gcs[over, 2].max()) if over.any() else -1,
                "majflt": int(b[f["majflt"]] - a[f["majflt"]]),
                "nivcsw": int(b[f["nivcsw"]] - a[f["nivcsw"]]),
                "callback_s": float(a[f["t_end_s"]] - a[f["t_s"]]),
                "cause": max(shares, key=shares.get),
            }
        )
    return rows
