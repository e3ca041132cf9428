"""Ground handling over DDS (tiltwing_fcs CONTROLLER.md "Ground handling"): the whole graph
(`tiltwing launch`, every node its own process) flies a short hop and keeps the heave switch at
sink after the touchdown (--keep-running holds the last segment's input); from the bag, over
60 s after the touchdown (the first state on the ground after take-off) the aircraft stays where
it is: ground speed <= 0.2 m/s and drift <= 0.5 m (the ground-handling requirement), still on the
ground, and the whole flight inside the envelope (tiltwing_eval.envelope.check_envelope)."""

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from mcap_ros2.reader import read_ros2_messages

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.state_convert import stamp_to_s, state_msg_to_outputs
from tiltwing_eval.envelope import check_envelope

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_hop_ground.yaml"
HOLD_AFTER_TOUCHDOWN_S = 60.0  # the ground-handling requirement: over 60 s
pytestmark = pytest.mark.ros


def test_short_hop_with_sink_held_stays_put_over_dds(tmp_path):
    out = tmp_path / "launch.out"
    with open(out, "wb") as log:
        proc = subprocess.run(
            [
                sys.executable,
                "-m",
                "tiltwing_tools.cli",
                "launch",
                "--mission",
                str(MISSION),
                "--out",
                str(tmp_path / "run"),
                "--keep-running",
                "--duration",
                "110",
            ],
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            timeout=900,
        )
    text = out.read_text(errors="replace")
    assert proc.returncode == 0, text[-3000:]
    traj = _state_trajectory(tmp_path / "run" / "bag" / "bag_0.mcap")
    og = traj["y.on_ground"]
    air = np.nonzero(~og)[0]
    assert air.size, "never lifted off"
    assert traj["y.altitude_m"].max() > 5.0, "did not climb to 5 m"
    k = int(air[0]) + int(np.nonzero(og[air[0] :])[0][0])  # touchdown: first state on the ground after take-off
    t = traj["t"]
    assert t[-1] - t[k] >= HOLD_AFTER_TOUCHDOWN_S, f"only {t[-1] - t[k]:.1f} s on the ground recorded"
    assert og[k:].all(), "left the ground with sink held"
    assert traj["y.v_gnd_mps"][k:].max() <= 0.2
    r = traj["y.r_n_m"][k:, :2]
    assert np.hypot(*(r - r[0]).T).max() <= 0.5
    rep = check_envelope(traj)
    assert not rep.violations, rep.violations
    stick_dh = [
        m.ros_msg.dh
        for m in read_ros2_messages(str(tmp_path / "run" / "bag" / "bag_0.mcap"), topics=["/pilot/stick"])
        if stamp_to_s(m.ros_msg.header.stamp) > t[k]
    ]
    assert stick_dh and max(stick_dh) < 0.0, "sink not held after the touchdown"


def _state_trajectory(bag: Path) -> dict:
    """The recorded /fdm/state as the in-process runner's trajectory format ('t', 'y.<field>'),
    in seq order, for tiltwing_eval.envelope.check_envelope."""
    outs = sorted(
        (state_msg_to_outputs(m.ros_msg) for m in read_ros2_messages(str(bag), topics=["/fdm/state"])),
        key=lambda o: o.seq,
    )
    traj = {"t": np.array([o.t_s for o in outs])}
    for f in dataclasses.fields(AircraftOutputs):
        traj["y." + f.name] = np.array([getattr(o, f.name) for o in outs])
    traj["y.on_ground"] = traj["y.on_ground"].astype(bool)
    return traj
