"""``tiltwing refly``: the recorded hand of a graph run flown again through a fresh lockstep graph,
with unchanged parameters (it reproduces the flight within the band of the graph-versus-runner
comparison) and, in process, with a changed gain (the difference is reported, and it is beyond
that band)."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from graph_bands import LatePilot, assert_within, deviation, graph_band, hand_lag_steps

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_mission.yaml"
T_END_S = 20.0
T_CMP = np.linspace(1.0, 19.0, 180)  # s: compared instants (the flight starts on the ground; the
#                                         run stops at about 20 s, so the end is left out)
pytestmark = pytest.mark.ros


def _cli(*args, log: Path, timeout_s: float = 600):
    with open(log, "wb") as out:
        proc = subprocess.run(
            [sys.executable, "-m", "tiltwing_tools.cli", *args],
            stdout=out,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            timeout=timeout_s,
        )
    return proc.returncode, log.read_text(errors="replace")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """The short mission through the whole lockstep graph for 20 s: the run to fly again."""
    tmp = tmp_path_factory.mktemp("recorded")
    status, text = _cli(
        "launch",
        "--mission",
        str(MISSION),
        "--out",
        str(tmp / "run"),
        "--duration",
        f"{T_END_S:g}",
        log=tmp / "launch.out",
    )
    assert status == 0, text[-3000:]
    return tmp / "run" / "bag"


@pytest.fixture(scope="module")
def reflown(recorded, tmp_path_factory):
    """tiltwing refly of that bag through a fresh lockstep graph, parameters unchanged."""
    out = tmp_path_factory.mktemp("refly") / "out"
    status, text = _cli("refly", str(recorded), "--out", str(out), log=out.parent / "refly.out")
    assert status == 0, text[-3000:]
    return out, text


def test_refly_flies_the_recorded_hand_and_writes_its_report(recorded, reflown):
    """hand.csv holds the bag's /pilot/hand as recorded; the new bag (read by rosbags' rosbag2
    reader) carries the recorded_pilot's hand, which at each of its stamps equals the newest
    recorded sample at or before it; the figure and the table are written."""
    from rosbags.highlevel import AnyReader

    from pilot_interface.recorded_pilot import HandRecording, RecordedPilot
    from tiltwing_tools.refly import read_hand_recording

    out, text = reflown
    rec = HandRecording.load_csv(out / "hand.csv")
    direct = read_hand_recording(recorded / "bag_0.mcap")
    for name in ("t_s", "hand_on", "mode", "force_n", "position", "dh"):
        assert np.array_equal(getattr(rec, name), getattr(direct, name)), name  # CSV keeps float64 exactly (repr)
    assert rec.dh.max() == 1.0 and np.abs(rec.position[:, 0]).max() > 0.5  # the script's climb and push are in it

    pilot = RecordedPilot(rec)
    flown = []
    with AnyReader([out / "bag"]) as reader:
        conns = [c for c in reader.connections if c.topic == "/pilot/hand"]
        for conn, _, raw in reader.messages(connections=conns):
            m = reader.deserialize(raw, conn.msgtype)
            flown.append((m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, m))
    assert len(flown) > 100
    for t, m in flown:
        want = pilot.step(t)
        assert (bool(m.hand_on), list(m.position), float(m.dh)) == (want.hand_on, want.position, want.dh), t
    assert (out / "refly.png").stat().st_size > 10_000
    table = (out / "refly.txt").read_text()
    for label in ("v^C_x (m/s)", "h (m)", "phi (deg)", "psi (deg)", "envelope margin"):
        assert label in table and label in text


def _in_process(hand_csv: Path, late_steps=0, eps=0.0, cold_every=0, params_dir=None):
    """The recording flown by the in-process chain, its hand late_steps steps late, started eps
    (m, m/s) off, the solver cold-started every cold_every steps."""
    from pilot_interface.recorded_pilot import HandRecording, RecordedPilot
    from tiltwing_eval.mission_series import series_from_trajectory
    from tiltwing_fcs.allocation import Allocator
    from tiltwing_fdm.model import ground_rest_height
    from tiltwing_tools.sim_chain import ChainParams, build_chain, run_closed_loop

    P = ChainParams.from_dir(params_dir)
    pilot = LatePilot(RecordedPilot(HandRecording.load_csv(hand_csv)), late_steps)
    commander, ctl, model = build_chain(pilot, P)
    n = [0]

    def cmd(t_s, y):
        n[0] += 1
        if cold_every and n[0] % cold_every == 0:
            ctl.alloc = Allocator(ctl.alloc.cfg, ctl.alloc.dt)
        return commander(t_s, y)

    model.reset(r_n_m=(eps, eps, -ground_rest_height(P.vehicle) + eps), v_b_mps=(eps, eps, eps))
    return series_from_trajectory(run_closed_loop(cmd, T_END_S, controller=ctl, model=model, dt_s=model.dt))


def test_reflown_graph_flight_matches_the_recorded_one_within_the_graph_band(recorded, reflown, tmp_path):
    """Both graph flights, the recorded and the re-flown, stay inside the graph-versus-runner band
    of the in-process flight of the same hand recording (graph_bands.graph_band, the lag measured
    from each bag). A changed gain (the forward filter's k_omega halved) moves the in-process
    flight of the same hand by more than 10x what a start offset and OSQP's history move it (the
    part of the band that does not depend on the machine's load), and refly reports a difference
    of that size."""
    from tiltwing_eval.mission_series import series_from_bag

    out, _ = reflown
    hand_csv = out / "hand.csv"
    lag = max(hand_lag_steps(recorded / "bag_0.mcap", T_CMP[-1]), hand_lag_steps(out / "bag" / "bag_0.mcap", T_CMP[-1]))
    assert lag <= 100, f"the pilot's hand lagged the stick by {lag} steps: the comparison would say little"
    r, band, other = graph_band(lambda **kw: _in_process(hand_csv, **kw), lag, T_CMP)
    a, b = series_from_bag(recorded / "bag_0.mcap"), series_from_bag(out / "bag" / "bag_0.mcap")
    assert_within(a, r, band, T_CMP, "recorded graph flight and in-process flight of its hand")
    assert_within(b, r, band, T_CMP, "re-flown graph flight and in-process flight of the same hand")
    assert r["state.h"].max() > 10.0 and r["state.v_c_x"].max() > 2.0  # the comparison saw motion

    changed = tmp_path / "params"
    shutil.copytree(Path(__file__).resolve().parents[2] / "params", changed)
    cf = changed / "command_filter.yaml"
    text = cf.read_text()
    assert "      k_omega: 3.0   # 1/s\n      k_envelope" in text
    cf.write_text(
        text.replace("      k_omega: 3.0   # 1/s\n      k_envelope", "      k_omega: 1.5   # 1/s\n      k_envelope", 1)
    )
    c = _in_process(hand_csv, params_dir=changed)
    dev = deviation(r, c, T_CMP)
    assert dev["v_c_x"] > 10 * other["v_c_x"], (dev, other)  # the change shows far beyond the band
    status, text = _cli(
        "refly",
        str(recorded),
        "--in-process",
        "--params-dir",
        str(changed),
        "--out",
        str(tmp_path / "changed"),
        log=tmp_path / "changed.out",
    )
    assert status == 0, text[-3000:]
    row = next(line for line in text.splitlines() if line.startswith("| v^C_x (m/s)"))
    assert float(row.split("|")[2]) > 10 * other["v_c_x"], (row, other)
