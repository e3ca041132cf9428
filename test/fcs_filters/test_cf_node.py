"""command_filter node as its own process: one /fcs/command per /fdm/state with that state's
stamp, and the bad-input rules (NaN/inf released and counted, out of range clipped, stale
released), each with its warning in the node's log."""

import math
import time

import numpy as np
import pytest

pytestmark = pytest.mark.ros


@pytest.fixture
def graph(ros_proc, ros_node, params_dir):
    from tiltwing_msgs.msg import AircraftState, FcsCommand, Inceptor

    proc = ros_proc("tiltwing_fcs", "command_filter", params=[params_dir / "command_filter.yaml"])
    n = ros_node.node
    pubs = {
        "stick": n.create_publisher(Inceptor, "/pilot/stick", 10),
        "state": n.create_publisher(AircraftState, "/fdm/state", 10),
    }
    received = []
    n.create_subscription(FcsCommand, "/fcs/command", received.append, 50)
    for pub in pubs.values():
        assert ros_node.wait_for_subscribers(pub, 1, timeout_s=30), proc.output()
    assert ros_node.wait_for_publishers("/fcs/command", 1, timeout_s=30), proc.output()
    # one command per state, never resent, so it is lost if the filter's writer has not matched
    # our reader yet: state 0 (no stick yet: released, nothing conditioned) is resent until
    # answered, which proves that match before the first asserted command
    warm = _state(0)
    key = (warm.header.stamp.sec, warm.header.stamp.nanosec)
    answered = lambda: any((c.header.stamp.sec, c.header.stamp.nanosec) == key for c in received)
    end = time.monotonic() + 30  # as the discovery waits above
    while not answered() and time.monotonic() < end:
        pubs["state"].publish(warm)
        ros_node.spin_until(answered, timeout_s=0.5)  # the resend period, not a deadline
    assert answered(), proc.output()
    return proc, ros_node, pubs, received


def _state(k):
    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.state_convert import outputs_to_state_msg

    o = AircraftOutputs(t_s=0.01 * k, seq=k, altitude_m=50.0, h_hat_m=50.0, on_ground=False)
    o.actuators[8:10] = math.pi / 2
    return outputs_to_state_msg(o, 0.01 * k)


def _stick(dx, hand_on=True):
    from tiltwing_msgs.msg import Inceptor

    return Inceptor(dx=dx, dy=0.0, dz=0.0, dh=0.0, hand_on=hand_on)


def _exchange(ros, pubs, received, k):
    """Publish state k and return the command answering it (matched by stamp)."""
    msg = _state(k)
    pubs["state"].publish(msg)
    want = (msg.header.stamp.sec, msg.header.stamp.nanosec)
    match = lambda: [c for c in received if (c.header.stamp.sec, c.header.stamp.nanosec) == want]
    assert ros.spin_until(lambda: bool(match()), timeout_s=10), f"no command for state {k}"
    return match()[0]


def _send_stick(ros, pubs, msg):
    pubs["stick"].publish(msg)
    ros.spin_for(0.15)


def test_commands_follow_states_and_bad_input_is_released(graph):
    proc, ros, pubs, received = graph
    k = 1
    cmd = _exchange(ros, pubs, received, k)
    assert cmd.stick_released, "no inceptor yet must count as released"
    assert cmd.h_com_m == pytest.approx(50.0) and cmd.hat_funnel_eta == 1.0

    _send_stick(ros, pubs, _stick(0.55))
    for k in range(2, 6):
        # the same stick again: younger than stick.timeout_s (0.5 s wall) however slow the round
        # trips; the conditioner steps once per state, not per sample, so its value is unchanged
        pubs["stick"].publish(_stick(0.55))
        cmd = _exchange(ros, pubs, received, k)
    assert not cmd.stick_released
    assert cmd.stick_conditioned[0] == pytest.approx(0.5 * (1 - math.exp(-0.4)), rel=1e-6)

    _send_stick(ros, pubs, _stick(math.nan))
    cmd = _exchange(ros, pubs, received, 6)
    assert cmd.stick_released and np.all(np.array(cmd.stick_conditioned) == 0.0)
    _send_stick(ros, pubs, _stick(math.inf))
    assert _exchange(ros, pubs, received, 7).stick_released
    assert proc.wait_output("dx=nan counted as released (1 so far)", 5), proc.output()
    assert "(2 so far)" not in proc.output()  # the second warning falls in the throttle period

    _send_stick(ros, pubs, _stick(2.0))
    pubs["stick"].publish(_stick(2.0))  # fresh for state 8 (stick.timeout_s as above)
    cmd = _exchange(ros, pubs, received, 8)
    assert not cmd.stick_released
    assert cmd.stick_conditioned[0] == pytest.approx(1 - math.exp(-0.1), rel=1e-6)  # clipped to 1
    assert proc.wait_output("dx=2 outside [-1, 1]: clipped", 5), proc.output()

    t0 = time.monotonic()
    k = 9
    while time.monotonic() - t0 < 0.8:  # longer than stick.timeout_s = 0.5 s
        cmd = _exchange(ros, pubs, received, k)
        k += 1
        ros.spin_for(0.05)
    assert cmd.stick_released
    assert proc.wait_output("inceptor stale", 5), proc.output()
    assert proc.running()


def test_bad_parameter_file_is_refused_with_key_and_range(ros_proc, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("command_filter:\n  ros__parameters:\n    stick:\n      timeout_s: -1.0\n")
    proc = ros_proc("tiltwing_fcs", "command_filter", params=[bad])
    assert proc.wait_exit(30) == 2
    out = proc.output()
    assert "stick.timeout_s" in out and "[0.01, 10] s" in out, out
