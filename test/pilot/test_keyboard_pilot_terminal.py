"""keyboard_pilot in a (pseudo-)terminal: key presses arrive as the held stick on /pilot/hand."""
import os
import pty
import signal
import subprocess
from pathlib import Path

import pytest

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]


def test_keys_typed_in_a_terminal_move_the_held_stick(ros_node, tmp_path):
    from tiltwing_msgs.msg import PilotHand

    exe = ROOT / "install" / "pilot_interface" / "lib" / "pilot_interface" / "keyboard_pilot"
    master, slave = pty.openpty()
    log = open(tmp_path / "keyboard_pilot.log", "wb")
    proc = subprocess.Popen([str(exe), "--ros-args", "-p", "keyboard.step:=0.25"], stdin=slave,
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    os.close(slave)
    try:
        hands = []
        ros_node.node.create_subscription(PilotHand, "/pilot/hand", hands.append, 50)
        assert ros_node.spin_until(lambda: hands, timeout_s=30), (tmp_path / "keyboard_pilot.log").read_text()
        assert list(hands[-1].position) == [0.0, 0.0, 0.0] and hands[-1].hand_on
        os.write(master, b"ww\x1b[Cqr")        # x +0.5, right arrow y +0.25, twist left, climb
        target = ([0.5, 0.25, -0.25], 1.0)
        ok = ros_node.spin_until(lambda: (list(hands[-1].position), hands[-1].dh) == target, timeout_s=30)
        assert ok, (hands[-1], (tmp_path / "keyboard_pilot.log").read_text())
        os.write(master, b"h")                  # hand off
        assert ros_node.spin_until(lambda: not hands[-1].hand_on, timeout_s=30)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout=10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        os.close(master)
        log.close()
    assert proc.returncode == 0, (tmp_path / "keyboard_pilot.log").read_text()
