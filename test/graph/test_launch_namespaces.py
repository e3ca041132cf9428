"""Two whole graphs side by side in one ROS_DOMAIN_ID, under the namespaces /a1 and /a2
(`tiltwing launch --namespace`), in lockstep over DDS: neither takes the other's messages.

/a1 keeps running (``--keep-running``) for the whole life of /a2 (``--duration 5``), so the two
graphs overlap from /a2's start to its end. A third launch under /a1 is refused (the domain
check still guards a namespace) while /a2's was not (another namespace is no cross-talk)."""

import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from waiting import wait_text

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_mission.yaml"
pytestmark = pytest.mark.ros


def _launch(tmp_path, tag, *extra):
    out = tmp_path / f"{tag}.out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tiltwing_tools.cli",
            "launch",
            "--mission",
            str(MISSION),
            "--quiet",
            "--startup-timeout",
            "240",
            *extra,
        ],  # fmt: skip
        stdout=open(out, "wb"),
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
    )
    return proc, out


def _kill(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)


@pytest.fixture(scope="module")
def side_by_side(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ns")
    a1, out1 = _launch(tmp, "a1", "--namespace", "a1", "--keep-running", "--out", str(tmp / "a1"))
    procs = [a1]
    try:
        wait_text(lambda: out1.read_text(errors="replace"), r"graph up after", a1, 300)
        same, out_same = _launch(tmp, "same", "namespace:=a1", "--no-record", "--out", str(tmp / "same"))
        procs.append(same)
        same_status = same.wait(timeout=120)
        a2, out2 = _launch(tmp, "a2", "--namespace", "a2", "--duration", "5", "--out", str(tmp / "a2"))
        procs.append(a2)
        a2_status = a2.wait(timeout=400)
        assert a1.poll() is None, out1.read_text()  # /a1 flew all along
        a1.send_signal(signal.SIGINT)
        a1_status = a1.wait(timeout=60)
    finally:
        for p in procs:
            _kill(p)
    return {
        "a1": (a1_status, out1.read_text(), tmp / "a1" / "bag"),
        "a2": (a2_status, out2.read_text(), tmp / "a2" / "bag"),
        "same": (same_status, out_same.read_text(), None),
    }


def _topics_and_seq(bag: Path, ns: str):
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        topics = {c.topic for c in reader.connections}
        state = [c for c in reader.connections if c.topic == f"{ns}/fdm/state"]
        seq = [reader.deserialize(raw, c.msgtype).seq for c, _, raw in reader.messages(connections=state)]
    return topics, np.array(seq)


@pytest.mark.parametrize("ns", ["/a1", "/a2"])
def test_each_bag_holds_its_own_graph_only(side_by_side, ns):
    status, text, bag = side_by_side[ns.strip("/")]
    assert status == 0, text
    topics, seq = _topics_and_seq(bag, ns)
    assert {f"{ns}/fdm/state", f"{ns}/fcs/command", f"{ns}/fcs/actuator_command", f"{ns}/pilot/stick"} <= topics
    assert {f"{ns}/clock", f"{ns}/tf"} <= topics  # the globals remapped into the namespace
    assert all(t.startswith(ns + "/") for t in topics), topics
    # one fdm's states in log order: 0, 1, 2, ... (a repeated state is the lockstep republish);
    # a state of the other graph, at its own pace, would make seq go back or jump
    assert seq[0] == 0 and seq.size > 400, (seq[:10], text)  # > 4 s at 100 Hz
    steps = np.diff(seq)
    assert np.all((steps == 0) | (steps == 1)), np.flatnonzero((steps != 0) & (steps != 1))[:5]


def test_the_same_namespace_is_refused_another_is_not(side_by_side):
    status, text, _ = side_by_side["same"]
    assert status == 3, text
    assert re.search(r"refusing to start: .*/a1/", text), text
    assert "refusing" not in side_by_side["a2"][1]
