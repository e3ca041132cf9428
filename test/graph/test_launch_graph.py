"""The whole graph as a user starts it (`tiltwing launch`): every node its own process over DDS,
recorded to MCAP; stopped by SIGINT with a finished bag and no process left; and the same scripted
input flown by the in-process runner gives the same trajectory within a stated tolerance."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_mission.yaml"
pytestmark = pytest.mark.ros


def _launch(tmp_path, *extra):
    log = open(tmp_path / "launch.out", "wb")
    proc = subprocess.Popen([sys.executable, "-m", "tiltwing_tools.cli", "launch", "--mission", str(MISSION),
                             "--out", str(tmp_path / "run"), *extra],
                            stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True)
    return proc, tmp_path / "launch.out"


def _wait_for(path: Path, pattern: str, proc, timeout_s: float) -> re.Match:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        m = re.search(pattern, path.read_text(errors="replace"))
        if m:
            return m
        if proc.poll() is not None:
            break
        time.sleep(0.2)
    raise AssertionError(f"{pattern!r} not seen:\n{path.read_text(errors='replace')[-3000:]}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:        # a zombie is gone for our purposes
        return fh.read().split()[2] != "Z"


@pytest.fixture(scope="module")
def sigint_run(tmp_path_factory):
    """Launch with no end, fly past 20 s of simulated time, then SIGINT the launcher."""
    tmp = tmp_path_factory.mktemp("launch")
    proc, out = _launch(tmp)
    try:
        up = _wait_for(out, r"graph up after .*", proc, 120)
        pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", up.group(0))]
        _wait_for(out, r"\[sim\s+2[0-9]\.\d s\]", proc, 240)
        proc.send_signal(signal.SIGINT)
        status = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    return status, pids, tmp / "run" / "bag.mcap", out.read_text()


def test_sigint_stops_every_node_and_leaves_a_finished_bag(sigint_run):
    status, pids, bag, text = sigint_run
    assert status == 0, text
    assert len(pids) == 6, text                                    # recorder + 5 nodes
    time.sleep(0.5)
    assert not [p for p in pids if _alive(p)], text
    assert "[launch] stopping (interrupted)" in text, text
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:                               # seeking reader: needs the index
        topics = {c.topic for c in reader.connections}
        assert {"/fdm/state", "/fcs/command", "/fcs/actuator_command", "/pilot/stick", "/clock"} <= topics
        state = [c for c in reader.connections if c.topic == "/fdm/state"]
        assert sum(1 for _ in reader.messages(connections=state)) > 2000   # >= 20 s at 100 Hz


def test_bag_holds_the_flight_from_its_first_step(sigint_run):
    _, _, bag, text = sigint_run
    from tiltwing_tools.mission_series import series_from_bag

    s = series_from_bag(bag)
    seq = s["state.seq"]
    assert seq[0] == 0 and s["state.t_s"][-1] >= 20.0, text
    steps = np.diff(np.unique(seq))
    assert np.all(steps == 1), "a state is missing from the bag"
    assert s["state.h"].max() > 10.0                                # it climbed
    # other topics start when the recorder's subscription has matched their publisher (DDS
    # discovery), a few steps after the first state at most
    assert s["cmd.t_s"].size >= 0.99 * seq.max() and s["cmd.t_s"][0] < 0.2
    assert s["stick.t_s"].size > 0 and s["stick.t_s"][0] < 0.2


def test_graph_and_in_process_runner_fly_the_same_trajectory(tmp_path):
    """Same script, same cores and parameters: the multi-process lockstep graph and the in-process
    chain agree within 1 m in altitude, 0.75 m/s in v^C and 1 deg in attitude over 20 s, while
    the flight climbs 33 m and accelerates to 5.5 m/s. Not to the bit: the pilot's hand and the
    stick sample reach the command filter through their own processes, so on a loaded machine an
    input can take effect one 10 ms step earlier or later than in the runner (seen: 0.1 m/s on a
    quiet machine, 0.37 m/s under a load average of 8)."""
    from pilot_interface.mission_script import ScriptedPilot, load_mission
    from tiltwing_tools.mission_series import series_from_bag, series_from_trajectory
    from tiltwing_tools.sim_chain import fly

    proc, out = _launch(tmp_path, "--duration", "20")
    status = proc.wait(timeout=400)
    assert status == 0, out.read_text()[-3000:]
    g = series_from_bag(tmp_path / "run" / "bag.mcap")
    r = series_from_trajectory(fly(ScriptedPilot(load_mission(MISSION)), 20.0))
    t = np.linspace(1.0, 19.5, 200)
    _, first = np.unique(g["state.t_s"], return_index=True)
    for key, tol in (("h", 1.0), ("v_c_x", 0.75), ("v_c_y", 0.75), ("v_c_z", 0.75),
                     ("phi", np.radians(1.0)), ("theta", np.radians(1.0)), ("psi", np.radians(1.0))):
        a = np.interp(t, g["state.t_s"][first], g[f"state.{key}"][first])
        b = np.interp(t, r["state.t_s"], r[f"state.{key}"])
        assert np.max(np.abs(a - b)) < tol, f"{key}: graph and runner differ by {np.max(np.abs(a - b)):.3g}"
    assert r["state.h"].max() > 10.0 and r["state.v_c_x"].max() > 2.0   # the comparison saw motion


def test_plot_and_summary_of_the_recorded_run(sigint_run, tmp_path):
    _, _, bag, _ = sigint_run
    png = tmp_path / "run.png"
    res = subprocess.run([sys.executable, "-m", "tiltwing_tools.cli", "plot", str(bag), "-o", str(png),
                          "--summary"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 20_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.search(r"lift-off at\s+\d", res.stdout) and "max altitude" in res.stdout, res.stdout
