"""TILTWING_PROFILE_DIR: a node process profiles its callbacks and writes them at the stop."""

from __future__ import annotations

import pstats
import signal
import time

import pytest

pytestmark = pytest.mark.ros


def test_a_stopped_node_leaves_a_profile_of_its_callbacks(ros_proc, tmp_path, params_dir):
    out = tmp_path / "prof"
    fdm = ros_proc(
        "tiltwing_fdm",
        "fdm",
        "-p",
        "mode:=realtime",
        params=[params_dir / "aircraft.yaml"],
        env={"TILTWING_PROFILE_DIR": str(out)},
    )
    assert fdm.wait_output("running in realtime mode", 30.0), fdm.output()
    time.sleep(1.5)  # let it step for a while
    fdm.signal(signal.SIGINT)
    assert fdm.wait_exit(20.0) == 0, fdm.output()
    files = list(out.glob("fdm-*.prof"))
    assert len(files) == 1, fdm.output()
    stats = pstats.Stats(str(files[0]))
    called = {func[2]: v[1] for func, v in stats.stats.items()}  # function name -> calls
    assert called.get("on_tick", 0) > 10, sorted(called)[:20]  # the 100 Hz wall-clock tick ran
    assert "profile of fdm written to" in fdm.output()
