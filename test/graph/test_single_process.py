"""``tiltwing launch --single-process``: every node but the recorder in one process, with each
node's own parameters and remappings; the recorded pilot and the sensed state (remapped for the
FCS nodes) work there as in the one-process-per-node graph."""

import subprocess
import sys

import numpy as np
import pytest

from tiltwing_tools.graph_process import parse_nodes
from tiltwing_tools.launch import graph_process_entry

T_END_S = 2.0  # s of simulation time flown
DT_S = 0.01  # s: the loop's step (rate_hz 100)


def test_a_node_keeps_its_parameters_and_remappings_in_the_graph_process():
    entry = graph_process_entry(
        ["-p", "rate_hz:=100.0", "-p", "lockstep_partners:=['a<b']", "-r", "fdm/state:=fdm/sensed_state"]
    )
    assert entry == {
        "params": {"rate_hz": 100.0, "lockstep_partners": ["a<b"]},
        "remaps": [["fdm/state", "fdm/sensed_state"]],
    }
    with pytest.raises(ValueError, match="unsupported ROS argument -r __ns:=/a1"):
        graph_process_entry(["-r", "__ns:=/a1"])
    with pytest.raises(ValueError, match="remaps must be a list"):
        parse_nodes('[{"name": "fdm", "remaps": [["fdm/state"]]}]')


@pytest.mark.ros
def test_the_recorded_pilot_flies_the_sensed_loop_in_one_process(tmp_path, params_dir):
    """A hand recording flown by the single-process graph with sensors on: the run ends at its
    duration, every state has its command in the bag, the FCS nodes were fed the sensed state,
    and no node fell back or held past its partners."""
    import shutil

    from mcap_ros2.reader import read_ros2_messages

    from force_feedback.hand import HandInput
    from pilot_interface.recorded_pilot import HandRecording

    params = tmp_path / "params"
    shutil.copytree(params_dir, params)
    sensors = params / "sensors.yaml"
    sensors.write_text(sensors.read_text().replace("enabled: false", "enabled: true", 1))
    hand = HandRecording.from_hands(
        [(k * DT_S, HandInput.holding(0.0, 0.0, 0.0)) for k in range(int(T_END_S / DT_S) + 1)]
    )
    csv = hand.save_csv(tmp_path / "hand.csv")
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "tiltwing_tools.cli", "launch", "--single-process", "--pilot", "recorded"]
    cmd += ["--hand", str(csv), "--params-dir", str(params), "--duration", str(T_END_S), "--out", str(run)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    logs = proc.stdout + proc.stderr + "".join(p.read_text(errors="replace") for p in (run / "logs").glob("*.log"))
    assert proc.returncode == 0, logs[-4000:]

    def stamps(topic):
        msgs = read_ros2_messages(str(run / "bag" / "bag_0.mcap"), topics=[topic])
        return np.array(sorted({m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec for m in msgs}))

    states, commands, sensed = stamps("/fdm/state"), stamps("/fcs/command"), stamps("/fdm/sensed_state")
    assert states[-1] >= T_END_S and sensed.size == states.size  # one sensed state per state
    assert np.array_equal(commands, states[: commands.size])  # a command for every state, from state 0
    assert commands.size >= states.size - 2  # the last states may be stepped as the run stops
    assert "still not seen" not in logs and "no longer repeatable" not in logs, logs[-4000:]
    assert "Traceback" not in logs, logs[-4000:]
