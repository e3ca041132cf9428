"""The whole graph as a user starts it (`tiltwing launch`): every node its own process over DDS,
recorded to a rosbag2 bag folder (runs/<t>/bag: metadata.yaml, bag_0.mcap); stopped by SIGINT with a
finished bag and no process left; and the same scripted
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
from graph_bands import FLOORS, LatePilot, assert_within, bands, graph_band, hand_lag_steps
from waiting import wait_text

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_mission.yaml"
pytestmark = pytest.mark.ros


def _launch(tmp_path, *extra):
    log = open(tmp_path / "launch.out", "wb")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tiltwing_tools.cli",
            "launch",
            "--mission",
            str(MISSION),
            "--out",
            str(tmp_path / "run"),
            *extra,
        ],
        stdout=log,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
    )
    return proc, tmp_path / "launch.out"


def _wait_for(path: Path, pattern: str, proc, timeout_s: float) -> re.Match:
    return wait_text(lambda: path.read_text(errors="replace"), pattern, proc, timeout_s)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie is gone for our purposes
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
    return status, pids, tmp / "run" / "bag" / "bag_0.mcap", out.read_text()


def test_sigint_stops_every_node_and_leaves_a_finished_bag(sigint_run):
    status, pids, bag, text = sigint_run
    assert status == 0, text
    assert len(pids) == 7, text  # recorder + 6 nodes
    time.sleep(0.5)
    assert not [p for p in pids if _alive(p)], text
    assert "[launch] stopping (interrupted)" in text, text
    from rosbags.highlevel import AnyReader

    assert sorted(p.name for p in bag.parent.iterdir()) == ["bag_0.mcap", "metadata.yaml"]
    with AnyReader([bag.parent]) as reader:  # the bag folder, through its metadata.yaml
        topics = {c.topic for c in reader.connections}
        assert {"/fdm/state", "/fcs/command", "/fcs/actuator_command", "/pilot/stick", "/clock"} <= topics
        state = [c for c in reader.connections if c.topic == "/fdm/state"]
        assert sum(1 for _ in reader.messages(connections=state)) > 2000  # >= 20 s at 100 Hz


def test_bag_holds_the_flight_from_its_first_step(sigint_run):
    _, _, bag, text = sigint_run
    from tiltwing_eval.mission_series import series_from_bag

    s = series_from_bag(bag)
    seq = s["state.seq"]
    assert seq[0] == 0 and s["state.t_s"][-1] >= 20.0, text
    steps = np.diff(np.unique(seq))
    assert np.all(steps == 1), "a state is missing from the bag"
    assert s["state.h"].max() > 10.0  # it climbed
    # the loop's other topics from the first steps too: in lockstep the recorder subscribes
    # /fdm/state, for which the fdm holds its first state, only once it has matched a publisher on
    # each of them (recorder hold_topic); 5 steps allowed because a publisher learns of the
    # match a moment after the recorder does (the stick's first sample is for state 1). Counted
    # up to the last command (the launcher stops the fdm first; a 1 % margin for the states
    # stepped while it stops)
    t_cmd = s["cmd.t_s"]
    assert t_cmd[0] < 0.05 and t_cmd[-1] >= 20.0, text
    assert t_cmd.size >= 0.99 * np.count_nonzero(s["state.t_s"] <= t_cmd[-1]), "commands missing from the bag"
    assert s["stick.t_s"].size > 0 and s["stick.t_s"][0] < 0.05


# the stamped topics of the release chain (tiltwing_common.lockstep, rules 1-3), and the pilot's,
# which no node waits for
STAMPED_LOOP_TOPICS = (
    "/fdm/state",
    "/fdm/odom",
    "/pilot/stick",
    "/force_feedback/cue",
    "/fcs/command",
    "/fcs/actuator_command",
    "/fcs/status",
)
OFF_CHAIN = ("/pilot/hand",)


def test_lockstep_bag_is_in_simulation_time(sigint_run):
    """The recorder of a lockstep launch logs in simulation time (--use-sim-time): every message
    of the release chain at its header stamp, /clock at its own value, the bag's start at step 0.
    Two exceptions the protocol allows (tiltwing_common.lockstep, rules 6 and 7): answers to a
    repeat of state 0 may go out after step 1 (logged one step late), and the pilot's hand, which
    no node waits for, may be sent any number of steps later, but never before its time (the
    pilot answers a state, which comes after its /clock)."""
    _, _, bag, text = sigint_run
    from mcap_ros2.reader import read_ros2_messages

    wrong, counts = {}, {}
    for m in read_ros2_messages(str(bag)):
        topic = m.channel.topic
        if topic == "/clock":
            t = m.ros_msg.clock
        elif topic in STAMPED_LOOP_TOPICS + OFF_CHAIN:
            t = m.ros_msg.header.stamp
        else:
            continue
        counts[topic] = counts.get(topic, 0) + 1
        stamp = t.sec * 10**9 + t.nanosec
        if topic in OFF_CHAIN:
            ok = m.log_time_ns >= stamp
        else:  # a repeat of state 0 answered after one step of 10 ms (launch --rate-hz 100)
            ok = m.log_time_ns == stamp or (stamp == 0 and m.log_time_ns == 10_000_000)
        if not ok:
            wrong.setdefault(topic, []).append((m.log_time_ns, stamp))
    assert set(counts) == {"/clock", *STAMPED_LOOP_TOPICS, *OFF_CHAIN}, (counts, text[-2000:])
    assert not wrong, {k: (len(v), v[:3]) for k, v in wrong.items()}
    import yaml

    meta = yaml.safe_load((bag.parent / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["starting_time"]["nanoseconds_since_epoch"] == 0  # simulation time 0
    assert 20e9 <= meta["duration"]["nanoseconds"] < 40e9  # >= 20 s flown, not wall


@pytest.fixture(scope="module")
def graph_run_20s(tmp_path_factory):
    """The short mission through the whole lockstep graph for 20 s of simulated time."""
    tmp = tmp_path_factory.mktemp("graph20")
    proc, out = _launch(tmp, "--duration", "20")
    status = proc.wait(timeout=400)
    assert status == 0, out.read_text()[-3000:]
    bag = tmp / "run" / "bag" / "bag_0.mcap"
    from mcap_ros2.reader import read_ros2_messages

    # --duration 20 is the fdm's end_s: the state at 20 s is the last, wherever the stop caught the loop
    last = max(
        m.ros_msg.header.stamp.sec * 10**9 + m.ros_msg.header.stamp.nanosec
        for m in read_ros2_messages(str(bag), topics=["/fdm/state"])
    )
    assert last == 20_000_000_000, last
    return bag


def _stick_samples(bag):
    from mcap_ros2.reader import read_ros2_messages

    rows = sorted(
        (
            m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec,
            m.ros_msg.dx,
            m.ros_msg.dy,
            m.ros_msg.dz,
            m.ros_msg.dh,
        )
        for m in read_ros2_messages(str(bag), topics=["/pilot/stick"])
    )
    a = np.array(rows)
    return a[:, 0], a[:, 1:]


T_CMP = np.linspace(1.0, 19.5, 200)  # s: the compared instants (the flight starts on the ground)


def _bands(nominal, variants, factor: float, floors: dict) -> dict:
    return bands(nominal, variants, factor, T_CMP, floors)


def _compare(g, r, band):
    assert_within(g, r, band, T_CMP)


def test_graph_and_runner_fly_the_same_stick_input_to_the_same_trajectory(graph_run_20s):
    """The stick deflections the graph's command filter received (recorded, stamped per state) fed
    to the in-process command filter -> controller -> fdm give the graph's trajectory: both run the
    same cores on the same parameter files in the same step order (lockstep pairs state, stick,
    command and actuator command by stamp and seq), and CDR carries float64 exactly. What may
    differ: rounding on another CPU, OSQP's warm-start history, and a stick sample that missed its
    wait (the previous one is used, one 10 ms step late). Band: 4x the largest deviation, from the
    nominal runner, of runners (a) started 1e-9 m and m/s off, (b) with the solver cold-started
    every 7 steps, (c) with every stick sample one step late (more than any run of missed waits)."""
    from tiltwing_eval.mission_series import series_from_bag, series_from_trajectory
    from tiltwing_fcs.allocation import Allocator
    from tiltwing_fcs.command_filter import CommandFilter
    from tiltwing_fcs.controller import Controller
    from tiltwing_fdm.model import TiltwingModel, ground_rest_height
    from tiltwing_tools.sim_chain import ChainParams, run_closed_loop

    g = series_from_bag(graph_run_20s)
    t_stick, sticks = _stick_samples(graph_run_20s)
    P, dt = ChainParams.from_dir(), 0.01

    def runner(eps=0.0, cold_every=0, late_steps=0):
        cf, ctl = CommandFilter(P.command_filter, dt), Controller(P.onboard, P.controller, dt)
        n = [0]

        def commander(t_s, y):
            n[0] += 1
            if cold_every and n[0] % cold_every == 0:
                ctl.alloc = Allocator(ctl.alloc.cfg, ctl.alloc.dt)
            k = max(int(np.searchsorted(t_stick, t_s - late_steps * dt + 1e-6)) - 1, 0)  # stamped t_s
            return cf.step(sticks[k], y)

        model = TiltwingModel(P.vehicle, dt)
        model.reset(r_n_m=(eps, eps, -ground_rest_height(P.vehicle) + eps), v_b_mps=(eps, eps, eps))
        return series_from_trajectory(run_closed_loop(commander, 20.0, controller=ctl, model=model, dt_s=dt))

    r = runner()
    bands = _bands(r, [runner(eps=1e-9), runner(cold_every=7), runner(late_steps=1)], 4.0, FLOORS)
    _compare(g, r, bands)
    assert r["state.h"].max() > 10.0 and r["state.v_c_x"].max() > 2.0  # the comparison saw motion


def _hand_lag_steps(bag, dt_s: float = 0.01) -> int:
    return hand_lag_steps(bag, T_CMP[-1], dt_s)


def test_graph_and_runner_fly_the_same_script_alike(graph_run_20s):
    """End to end from the same script: the pilot's hand reaches the stick through its own
    process, and the stick steps on state k once the hand of state k is there (lockstep rule 7),
    so the graph flies the in-process chain's steps. Band: graph_bands.graph_band (rounding,
    OSQP's history and waits that fell back under load, from in-process variants), with the hand
    lag measured from the bag. Before the stick waited for the hand it stepped with the latest one
    it held, and under load the two flights ended 8.5 m of altitude apart in 20 s."""
    from pilot_interface.mission_script import ScriptedPilot, load_mission
    from tiltwing_eval.mission_series import series_from_bag, series_from_trajectory
    from tiltwing_fcs.allocation import Allocator
    from tiltwing_fdm.model import ground_rest_height
    from tiltwing_tools.sim_chain import ChainParams, build_chain, run_closed_loop

    P = ChainParams.from_dir()

    def runner(late_steps=0, eps=0.0, cold_every=0):
        commander, ctl, model = build_chain(LatePilot(ScriptedPilot(load_mission(MISSION)), late_steps), P)
        n = [0]

        def cmd(t_s, y):
            n[0] += 1
            if cold_every and n[0] % cold_every == 0:
                ctl.alloc = Allocator(ctl.alloc.cfg, ctl.alloc.dt)
            return commander(t_s, y)

        model.reset(r_n_m=(eps, eps, -ground_rest_height(P.vehicle) + eps), v_b_mps=(eps, eps, eps))
        return series_from_trajectory(run_closed_loop(cmd, 20.0, controller=ctl, model=model, dt_s=model.dt))

    lag = _hand_lag_steps(graph_run_20s)
    assert lag <= 100, f"the pilot's hand lagged the stick by {lag} steps: the comparison would say little"
    r, band, _ = graph_band(runner, lag, T_CMP)
    _compare(series_from_bag(graph_run_20s), r, band)
    assert r["state.h"].max() > 10.0 and r["state.v_c_x"].max() > 2.0  # the comparison saw motion


def test_plot_and_summary_of_the_recorded_run(sigint_run, tmp_path):
    _, _, bag, _ = sigint_run
    png = tmp_path / "run.png"
    res = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "plot", str(bag.parent), "-o", str(png), "--summary"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    assert png.stat().st_size > 20_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.search(r"lift-off at\s+\d", res.stdout) and "max altitude" in res.stdout, res.stdout
