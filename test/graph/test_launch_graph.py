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


@pytest.fixture(scope="module")
def graph_run_20s(tmp_path_factory):
    """The short mission through the whole lockstep graph for 20 s of simulated time."""
    tmp = tmp_path_factory.mktemp("graph20")
    proc, out = _launch(tmp, "--duration", "20")
    status = proc.wait(timeout=400)
    assert status == 0, out.read_text()[-3000:]
    return tmp / "run" / "bag.mcap"


def _stick_samples(bag):
    from mcap_ros2.reader import read_ros2_messages

    rows = sorted((m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec,
                   m.ros_msg.dx, m.ros_msg.dy, m.ros_msg.dz, m.ros_msg.dh)
                  for m in read_ros2_messages(str(bag), topics=["/pilot/stick"]))
    a = np.array(rows)
    return a[:, 0], a[:, 1:]


def _compare(g, r, bands):
    t = np.linspace(1.0, 19.5, 200)
    _, first = np.unique(g["state.t_s"], return_index=True)
    worst = {}
    for key, tol in bands.items():
        a = np.interp(t, g["state.t_s"][first], g[f"state.{key}"][first])
        b = np.interp(t, r["state.t_s"], r[f"state.{key}"])
        worst[key] = float(np.max(np.abs(a - b)))
    bad = {k: v for k, v in worst.items() if v >= bands[k]}
    assert not bad, f"graph and runner differ: {bad} (all: {worst})"


def test_graph_and_runner_fly_the_same_stick_input_to_the_same_trajectory(graph_run_20s):
    """The stick deflections the graph's command filter received (recorded, stamped per state) fed
    to the in-process command filter -> controller -> fdm give the graph's trajectory: both run the
    same cores on the same parameter files in the same step order (lockstep pairs state, stick,
    command and actuator command by stamp and seq), and CDR carries float64 exactly, so the
    agreement is to round-off unless a stick sample missed its wait (then by one 10 ms step).
    Measured: 7e-13 m in altitude, 8e-13 m/s in v^C_x."""
    from tiltwing_fcs.command_filter import CommandFilter
    from tiltwing_fcs.controller import Controller
    from tiltwing_fcs.runner import run_closed_loop
    from tiltwing_fdm.model import TiltwingModel
    from tiltwing_tools.mission_series import series_from_bag, series_from_trajectory
    from tiltwing_tools.sim_chain import ChainParams

    g = series_from_bag(graph_run_20s)
    t_stick, sticks = _stick_samples(graph_run_20s)
    P, dt = ChainParams.from_dir(), 0.01
    cf = CommandFilter(P.command_filter, dt)

    def commander(t_s, y):
        k = max(int(np.searchsorted(t_stick, t_s + 1e-6)) - 1, 0)    # the sample stamped t_s
        return cf.step(sticks[k], y)

    traj = run_closed_loop(commander, 20.0, controller=Controller(P.vehicle, P.controller, dt),
                           model=TiltwingModel(P.vehicle, dt), dt_s=dt)
    r = series_from_trajectory(traj)
    _compare(g, r, {"h": 0.2, "v_c_x": 0.1, "v_c_y": 0.1, "v_c_z": 0.1, "phi": np.radians(0.2),
                    "theta": np.radians(0.2), "psi": np.radians(0.2)})
    assert r["state.h"].max() > 10.0 and r["state.v_c_x"].max() > 2.0   # the comparison saw motion


def test_graph_and_runner_fly_the_same_script_alike(graph_run_20s):
    """End to end from the same script: the pilot's hand reaches the stick through its own process,
    so a hand change can land some steps later than in the runner on a loaded machine; the flights
    still agree within 3 m in altitude, 2 m/s in v^C and 2 deg in attitude (measured: 0.06 m and
    0.09 m/s at a load average of 2; 1.26 m/s in v^C_x at about 4)."""
    from pilot_interface.mission_script import ScriptedPilot, load_mission
    from tiltwing_tools.mission_series import series_from_bag, series_from_trajectory
    from tiltwing_tools.sim_chain import fly

    g = series_from_bag(graph_run_20s)
    r = series_from_trajectory(fly(ScriptedPilot(load_mission(MISSION)), 20.0))
    _compare(g, r, {"h": 3.0, "v_c_x": 2.0, "v_c_y": 2.0, "v_c_z": 2.0, "phi": np.radians(2.0),
                    "theta": np.radians(2.0), "psi": np.radians(2.0)})


def test_plot_and_summary_of_the_recorded_run(sigint_run, tmp_path):
    _, _, bag, _ = sigint_run
    png = tmp_path / "run.png"
    res = subprocess.run([sys.executable, "-m", "tiltwing_tools.cli", "plot", str(bag), "-o", str(png),
                          "--summary"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 20_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.search(r"lift-off at\s+\d", res.stdout) and "max altitude" in res.stdout, res.stdout
