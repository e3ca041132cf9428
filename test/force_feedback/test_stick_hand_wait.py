"""The active_stick process waits for the pilot's hand of each state (tiltwing_common.lockstep,
rule 7: ``hand_wait_s``, trigger 'state'): the hand stamped t_k moves the stick sample of state k
even when it arrives after the state; a hand that does not come within the wait leaves the
latest hand, with a warning; with no /pilot/hand publisher the stick does not wait.

The heave switch identifies the hand a sample was made with: the stick passes the hand's dh
through unchanged (tiltwing_msgs/Inceptor.dh), and the hand is off (dh 0) until one arrives.
"""

import time

import pytest

pytestmark = pytest.mark.ros

# far above the launch's HAND_WAIT_S (0.3 s) and the machine's stalls (50-140 ms, a few in a row
# under load): a state is still waiting when this test sends its hand 0.1 s late, even if this
# process stalls meanwhile; the mechanism is the same at any wait
WAIT_S = 3.0


def test_the_stick_steps_on_a_state_with_the_hand_of_its_stamp(ros_proc, ros_node, params_dir):
    from builtin_interfaces.msg import Time

    from force_feedback.hand import HandInput
    from pilot_interface.messages import hand_to_msg
    from tiltwing_msgs.msg import AircraftState, Inceptor, PilotHand

    stick = ros_proc(
        "force_feedback",
        "active_stick",
        "-p",
        "use_sim_time:=true",
        "-p",
        "trigger:=state",
        "-p",
        f"hand_wait_s:={WAIT_S}",
        params=[params_dir / "force_feedback.yaml"],
    )
    node = ros_node.node
    hand_pub = node.create_publisher(PilotHand, "/pilot/hand", 10)
    state_pub = node.create_publisher(AircraftState, "/fdm/state", 10)
    samples = {}  # stamp ns -> (dh, wall s received)
    node.create_subscription(
        Inceptor,
        "/pilot/stick",
        lambda m: samples.setdefault(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, (m.dh, time.monotonic())),
        10,
    )
    ok = ros_node.wait_for_subscribers(hand_pub, 1, 30) and ros_node.wait_for_subscribers(state_pub, 1, 30)
    assert ok and ros_node.wait_for_publishers("/pilot/stick", 1, 30), stick.output()
    ros_node.spin_for(1.0)  # the stick's side of the discovery (it looks up the hand's publishers)

    def stamp(k):
        return Time(sec=0, nanosec=k * 10_000_000)

    def send_state(k):
        s = AircraftState()
        s.header.stamp, s.seq = stamp(k), k
        state_pub.publish(s)
        return time.monotonic()

    def send_hand(k, dh):
        hand_pub.publish(hand_to_msg(HandInput.holding(0.0, 0.0, 0.0, dh), stamp(k)))
        return time.monotonic()

    # state 0 sets the stick's time (no step: no dt yet); state 1 waits for the hand stamped 10 ms
    send_state(0)
    ros_node.spin_for(0.1)
    send_state(1)
    ros_node.spin_for(0.1)  # less than the wait: the state is still waiting
    assert 10_000_000 not in samples, (samples, stick.output())
    t_hand = send_hand(1, 1.0)
    assert ros_node.spin_until(lambda: 10_000_000 in samples, 10), stick.output()
    dh, t_got = samples[10_000_000]
    assert dh == 1.0 and t_got >= t_hand, (samples, stick.output())  # made with the late hand of its stamp

    # state 2 with no hand of its stamp: after the wait, the latest hand (dh 1), and a warning
    t_state = send_state(2)
    assert ros_node.spin_until(lambda: 20_000_000 in samples, WAIT_S + 10), stick.output()
    dh, t_got = samples[20_000_000]
    assert dh == 1.0 and t_got - t_state >= WAIT_S, (samples, t_state, stick.output())  # waited, then latest
    assert stick.wait_output("no /pilot/hand for the state at 0.02 s", 10), stick.output()

    # no publisher of /pilot/hand: the stick steps at once (waited 5 s: the stick's look-up
    # interval of 1 s and the warning's throttle of 2 s have run out, so a wait would warn again;
    # the rest is for the stick to learn of the removal, late if its message is resent or the
    # stick is starved, which this process cannot see in the stick's graph to wait on it)
    node.destroy_publisher(hand_pub)
    ros_node.spin_for(5.0)
    send_state(3)
    assert ros_node.spin_until(lambda: 30_000_000 in samples, 10), stick.output()
    ros_node.spin_for(WAIT_S + 0.2)
    assert "state at 0.03 s" not in stick.output(), stick.output()
    assert samples[30_000_000][0] == 1.0  # the latest hand still held (its timeout is simulation time)
