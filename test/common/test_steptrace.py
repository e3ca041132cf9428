"""tiltwing_common.steptrace: a late tick is put down to what grew over its gap."""

from __future__ import annotations

import gc

import numpy as np

from tiltwing_common.steptrace import GC_FIELDS, TICK_FIELDS, StepTrace, explain_gaps

F = {k: i for i, k in enumerate(TICK_FIELDS)}


def rows(*gaps):
    """Tick rows 5 ms apart, then for each (gap_s, thread_cpu_s, wait_s) a tick after that gap."""
    out, t, cpu, wait = [], 0.0, 0.0, 0.0
    for _ in range(3):
        r = np.zeros(len(TICK_FIELDS))
        r[F["t_s"]], r[F["t_end_s"]], r[F["thread_cpu_s"]], r[F["wait_ns"]] = t, t + 1e-4, cpu, wait * 1e9
        out.append(r)
        t, cpu = t + 0.005, cpu + 1e-4
    for gap, c, w in gaps:
        t, cpu, wait = t + gap, cpu + c, wait + w
        r = np.zeros(len(TICK_FIELDS))
        r[F["t_s"]], r[F["t_end_s"]], r[F["thread_cpu_s"]], r[F["wait_ns"]] = t, t + 1e-4, cpu, wait * 1e9
        out.append(r)
    return np.array(out)


def test_each_cause_is_the_largest_share_of_its_gap():
    ticks = rows((0.3, 0.02, 0.27), (0.2, 0.001, 0.0), (0.4, 0.39, 0.0), (0.25, 0.24, 0.0))
    # a collection over the whole last gap: its CPU is the collector's, not other work
    start = ticks[-2, F["t_s"]]
    gcs = np.array([[start + 0.001, start + 0.249, 2, 10]])
    got = explain_gaps(ticks, gcs, 0.1)
    assert [g["cause"] for g in got] == ["runqueue", "off-cpu", "cpu", "gc"]
    assert got[-1]["gc_generation"] == 2
    # the 5 ms ticks are no gaps at a 100 ms threshold
    assert len(got) == 4


def test_trace_records_ticks_and_collections_in_order():
    trace = StepTrace("test", capacity=8)
    try:
        for _ in range(12):  # more than the capacity: a ring keeps the last 8
            trace.tick()
            trace.done(1)
        gc.collect()
        a = trace.arrays()
    finally:
        trace.close()
    assert a["ticks"].shape == (8, len(TICK_FIELDS))
    assert np.all(np.diff(a["ticks"][:, F["t_s"]]) >= 0.0)  # oldest first after the wrap
    assert np.all(a["ticks"][:, F["steps"]] == 1)
    assert a["gcs"].shape[1] == len(GC_FIELDS) and (a["gcs"][:, 2] == 2).any()
