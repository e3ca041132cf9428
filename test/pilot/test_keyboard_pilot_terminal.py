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
    proc = subprocess.Popen(
        [str(exe), "--ros-args", "-p", "keyboard.step:=0.25"],
        stdin=slave,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    os.close(slave)
    try:
        hands = []
        ros_node.node.create_subscription(PilotHand, "/pilot/hand", hands.append, 50)
        assert ros_node.spin_until(lambda: hands, timeout_s=30), (tmp_path / "keyboard_pilot.log").read_text()
        assert list(hands[-1].position) == [0.0, 0.0, 0.0] and hands[-1].hand_on
        os.write(master, b"ww\x1b[Cqr")  # x +0.5, right arrow y +0.25, twist left, climb
        target = ([0.5, 0.25, -0.25], 1.0)
        ok = ros_node.spin_until(lambda: (list(hands[-1].position), hands[-1].dh) == target, timeout_s=30)
        assert ok, (hands[-1], (tmp_path / "keyboard_pilot.log").read_text())
        os.write(master, b"h")  # hand off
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


def _read_terminal(master: int, until, timeout_s: float) -> str:
    """What the node wrote to the terminal (the pty's master side) until ``until(text)`` holds."""
    import select
    import time

    text, end = "", time.monotonic() + timeout_s
    while time.monotonic() < end and not until(text):
        if select.select([master], [], [], 0.1)[0]:
            try:
                text += os.read(master, 4096).decode(errors="replace")
            except OSError:
                break
    return text


def test_help_and_live_status_are_shown_on_the_keys_terminal(ros_node, tmp_path):
    """With its output in a log file (as under tiltwing launch), the node still writes the key help
    and a status line with the pilot's inputs and the published flight state to the terminal the
    keys are typed into."""
    import math

    from pilot_interface.keyboard import HELP
    from tiltwing_msgs.msg import AircraftState

    exe = ROOT / "install" / "pilot_interface" / "lib" / "pilot_interface" / "keyboard_pilot"
    master, slave = pty.openpty()
    log = open(tmp_path / "keyboard_pilot.log", "wb")
    proc = subprocess.Popen([str(exe)], stdin=slave, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    os.close(slave)
    try:
        shown = _read_terminal(master, lambda t: HELP in t and "no state yet" in t, 30)
        assert HELP in shown and "no state yet" in shown, shown
        pub = ros_node.node.create_publisher(AircraftState, "/fdm/state", 10)
        msg = AircraftState()
        msg.phase, msg.v_c_mps.x, msg.altitude_m = AircraftState.PHASE_TRANSITION, 23.4, 57.0
        msg.euler_rad.x, msg.euler_rad.z = math.radians(-12.0), math.radians(90.0)
        os.write(master, b"wr")  # stick x +0.1, heave climb

        def state_shown(t):
            ros_node.spin_until(lambda: False, timeout_s=0.05)
            pub.publish(msg)
            return "transition" in t and "x +0.10" in t

        shown = _read_terminal(master, state_shown, 30)
        line = shown.split("\r")[-1]
        # the newest status line: inputs and the state, angles in degrees as published
        assert "x +0.10" in line and "heave +1" in line, line
        assert "transition" in line and "v_x  23.4 m/s" in line and "h   57.0 m" in line, line
        assert "phi -12.0 deg" in line and "psi  90.0 deg" in line, line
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
