"""ActiveStick (cue laws + virtual stick), its parameter file, and the active_stick executable's
clear failure without a force-feedback device."""

import math

import pytest

from force_feedback.active_stick import ACTIVE_STICK_SCHEMA, ActiveStick
from force_feedback.hand import HandInput
from tiltwing_common.params import ParamError, load_params_file


def test_released_stick_runs_to_the_cue_zero_point_through_the_transition():
    """Case 2c of sec:res:ocp: hand off, the stick follows delta_0 by itself. At v^C_x = 10.5 m/s with
    a commanded acceleration, delta_0,x = (10.5 - 8.5)/5 = 0.4 (V_h/t less the capture margin: 8.5 m/s); decelerating commands pull it to -0.4."""
    stick = ActiveStick(ACTIVE_STICK_SCHEMA.defaults(), dt_s=0.01)
    for _ in range(300):
        out = stick.step(HandInput.off(), 10.5, 0.0, 1.0)
    assert out.zero_point[0] == pytest.approx(0.4) and out.resistance[0] == 1.0
    assert out.stick.deflection[0] == pytest.approx(0.4, abs=1e-6) and not out.stick.hand_on
    for _ in range(300):
        out = stick.step(HandInput.off(), 10.5, 0.0, -1.0)
    assert out.stick.deflection[0] == pytest.approx(-0.4, abs=1e-6)
    # banked beyond phi_lim in forward flight: lateral zero point (30 - 15)/(45 - 15) = 0.5
    for _ in range(300):
        out = stick.step(HandInput.off(), 50.0, math.radians(30.0), 0.0)
    assert out.stick.deflection[:2] == pytest.approx([0.0, 0.5], abs=1e-6)


def test_felt_force_grows_with_resistance_when_holding_centre():
    """Holding the stick centred against delta_0 = 0.4: the hand feels k(R) (0 - delta_0) at rest,
    k(R) = k_max (r_0 + (1 - r_0) R), larger with the transition-band resistance R_x = 1."""
    p = ACTIVE_STICK_SCHEMA.defaults()
    stick = ActiveStick(p, dt_s=0.01)
    for _ in range(500):
        out = stick.step(HandInput.holding(0.0, 0.0, 0.0), 10.5, 0.0, 1.0)
    k, k_g = p["stick.stiffness_max_n"], p["stick.grip_stiffness_n"]
    x = k * 0.4 / (k + k_g)
    assert out.stick.deflection[0] == pytest.approx(x, abs=1e-6)
    assert out.stick.felt_force_n[0] == pytest.approx(k_g * (0.0 - x), abs=1e-4)
    assert out.stick.felt_force_n[0] == pytest.approx(k * (x - 0.4), abs=1e-4)


def test_parameter_file_matches_schema(params_dir, tmp_path):
    values = load_params_file(params_dir / "force_feedback.yaml", ACTIVE_STICK_SCHEMA)
    assert values["cue.base_resistance"] == 0.25 and values["backend"] == "virtual"
    bad = tmp_path / "ff.yaml"
    bad.write_text("active_stick:\n  ros__parameters:\n    cue:\n      dv_ffb: 3.0\n")
    with pytest.raises(ParamError, match="dv_ffb.*did you mean 'cue.dv_ffb_mps'"):
        load_params_file(bad, ACTIVE_STICK_SCHEMA)


@pytest.mark.ros
def test_evdev_backend_without_device_exits_with_clear_message(ros_proc):
    proc = ros_proc(
        "force_feedback", "active_stick", "-p", "backend:=evdev", "-p", "evdev.device_path:=/nonexistent/event42"
    )
    assert proc.wait_exit(30) == 1
    assert "no force-feedback joystick" in proc.output() and "/nonexistent/event42" in proc.output()


@pytest.mark.ros
def test_state_trigger_steps_once_per_state_with_its_stamp(ros_proc, ros_node, params_dir):
    """trigger 'state': at most one Inceptor per /fdm/state after the first, stamped like that state
    (a keep-last queue may drop states when the machine stalls), and the released stick follows
    the cue: delta_0,x = (10.5 - 8.5)/5 = 0.4 (V_h/t less the capture margin: 8.5 m/s) with a commanded acceleration."""
    from builtin_interfaces.msg import Time

    from tiltwing_msgs.msg import AircraftState, FcsCommand, Inceptor

    proc = ros_proc(
        "force_feedback", "active_stick", "-p", "trigger:=state", params=[params_dir / "force_feedback.yaml"]
    )
    node = ros_node.node
    state_pub = node.create_publisher(AircraftState, "/fdm/state", 100)
    cmd_pub = node.create_publisher(FcsCommand, "/fcs/command", 10)
    got = []
    node.create_subscription(Inceptor, "/pilot/stick", got.append, 1000)
    assert ros_node.wait_for_subscribers(state_pub, 1, timeout_s=30), proc.output()
    assert ros_node.wait_for_publishers("/pilot/stick", 1, timeout_s=30), proc.output()
    # the command is sent once: a sample written before the stick's reader is matched is lost
    # (volatile), and the stick then sees no commanded acceleration (delta_0,x = 0, seen in CI)
    assert ros_node.wait_for_subscribers(cmd_pub, 1, timeout_s=30), proc.output()
    cmd = FcsCommand()
    cmd.v_c_dot_d_mps2.x = 1.0
    cmd_pub.publish(cmd)
    ros_node.spin_for(0.5)
    n = 300
    for k in range(n):
        s = AircraftState()
        s.header.stamp = Time(sec=100 + k // 100, nanosec=(k % 100) * 10_000_000)
        s.v_c_mps.x = 10.5
        state_pub.publish(s)
        ros_node.spin_for(0.005)
    last = (100 + (n - 1) // 100) * 10**9 + ((n - 1) % 100) * 10_000_000
    stamp = lambda m: m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
    assert ros_node.spin_until(lambda: got and stamp(got[-1]) == last, timeout_s=30), (len(got), proc.output())
    ros_node.spin_for(0.3)
    sent = {100 * 10**9 + k * 10_000_000 for k in range(1, n)}
    stamps = [stamp(m) for m in got]
    assert set(stamps) <= sent and stamps == sorted(set(stamps))  # each from one state, none twice
    assert got[-1].dx == pytest.approx(0.4, abs=1e-4) and got[-1].hand_on is False
