"""tiltwing launch --mode realtime: the loop's node processes, and only they, run SCHED_FIFO."""

from __future__ import annotations

import os
import subprocess
import sys
from types import SimpleNamespace

import pytest

from tiltwing_tools.launch import LOOP_NODES, realtime_loop
from tiltwing_tools.processes import NodeSpec


@pytest.fixture
def two_processes():
    """Two idle child processes with a second thread each (a node has DDS threads)."""
    code = "import threading, time; threading.Thread(target=time.sleep, args=(30,)).start(); time.sleep(30)"
    procs = [subprocess.Popen([sys.executable, "-c", code]) for _ in range(2)]
    yield procs
    for p in procs:
        p.kill()
        p.wait()


@pytest.mark.skipif(not hasattr(os, "sched_setscheduler"), reason="no sched_setscheduler on this OS")
def test_loop_nodes_get_fifo_and_the_others_stay_time_shared(two_processes):
    import time

    time.sleep(0.5)  # the children's second threads exist
    fdm, recorder = two_processes
    specs = [NodeSpec("fdm", "tiltwing_fdm", "fdm"), NodeSpec("recorder", "tiltwing_tools", "recorder")]
    procs = {"fdm": SimpleNamespace(proc=fdm), "recorder": SimpleNamespace(proc=recorder)}
    line = realtime_loop(procs, specs, 5)
    assert "fdm" in LOOP_NODES and "recorder" not in LOOP_NODES
    for tid in os.listdir(f"/proc/{recorder.pid}/task"):
        assert os.sched_getscheduler(int(tid)) == os.SCHED_OTHER
    if "not permitted" in line:  # an ordinary user without RLIMIT_RTPRIO: said, and nothing changed
        assert os.sched_getscheduler(fdm.pid) == os.SCHED_OTHER
        return
    assert line == "[launch] SCHED_FIFO priority 5 for fdm"
    tids = [int(t) for t in os.listdir(f"/proc/{fdm.pid}/task")]
    assert len(tids) >= 2  # every thread, not the main one alone
    for tid in tids:
        assert os.sched_getscheduler(tid) == os.SCHED_FIFO
        assert os.sched_getparam(tid).sched_priority == 5
