"""sensor_msgs/Joy from this process -> joy_pilot process -> active_stick process -> Inceptor.

Simulation time comes from /clock published here. Expected deflections follow the stick model:
a hand holding p through the grip k_g against the spring k(R) settles at (k delta_0 + k_g p)/(k + k_g).
"""

import pytest
import yaml

pytestmark = pytest.mark.ros


def _params(path, node):
    from tiltwing_common.params import flatten

    return flatten(yaml.safe_load(open(path))[node]["ros__parameters"])


def test_joy_arrives_as_the_right_inceptor_and_release_returns_to_zero_point(ros_proc, ros_node, params_dir):
    PARAMS_DIR = params_dir
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Joy

    from tiltwing_msgs.msg import AircraftState, FcsCommand, ForceFeedbackCue, Inceptor

    ff = _params(PARAMS_DIR / "force_feedback.yaml", "active_stick")
    joy_p = _params(PARAMS_DIR / "pilot.yaml", "joy_pilot")
    sim = ("-p", "use_sim_time:=true")
    procs = [
        ros_proc(
            "pilot_interface", "joy_pilot", *sim, "-p", "joy.button_release:=0", params=[PARAMS_DIR / "pilot.yaml"]
        ),
        ros_proc("force_feedback", "active_stick", *sim, params=[PARAMS_DIR / "force_feedback.yaml"]),
    ]
    node = ros_node.node
    clock_pub = node.create_publisher(Clock, "/clock", 10)
    joy_pub = node.create_publisher(Joy, "/joy", 10)
    state_pub = node.create_publisher(AircraftState, "/fdm/state", 10)
    cmd_pub = node.create_publisher(FcsCommand, "/fcs/command", 10)
    got = {"stick": None, "cue": None}
    node.create_subscription(Inceptor, "/pilot/stick", lambda m: got.__setitem__("stick", m), 10)
    node.create_subscription(ForceFeedbackCue, "/force_feedback/cue", lambda m: got.__setitem__("cue", m), 10)
    sim_ns = [0]
    joy = Joy(axes=[0.5, 0.8, -0.3], buttons=[0, 0, 0, 0, 1])  # x fwd 0.8, y left 0.5, twist right, climb
    state, cmd = [None], [None]

    def tick():  # 10 ms of simulation time per 10 ms of wall time, plus the inputs
        sim_ns[0] += 10_000_000
        stamp = Time(sec=sim_ns[0] // 10**9, nanosec=sim_ns[0] % 10**9)
        clock_pub.publish(Clock(clock=stamp))
        joy.header.stamp = stamp
        joy_pub.publish(joy)
        if state[0] is not None:
            state[0].header.stamp = stamp
            state_pub.publish(state[0])
            cmd_pub.publish(cmd[0])

    node.create_timer(0.01, tick)
    assert ros_node.wait_for_publishers("/pilot/stick", 1, timeout_s=30), [p.output() for p in procs]

    k = ff["stick.stiffness_max_n"] * ff["cue.base_resistance"]  # R = 0 at rest in hover
    k_g = ff["stick.grip_stiffness_n"]
    held = [joy_p["joy.scale_x"] * 0.8, joy_p["joy.scale_y"] * 0.5, joy_p["joy.scale_z"] * -0.3]
    expect = [k_g * p / (k + k_g) for p in held]

    def settled(target, hand_on):
        m = got["stick"]
        return (
            m is not None
            and m.hand_on == hand_on
            and m.dh == 1.0
            and max(abs(a - b) for a, b in zip((m.dx, m.dy, m.dz), target)) < 1e-6
        )

    ok = ros_node.spin_until(lambda: settled(expect, True), timeout_s=30)
    m = got["stick"]
    assert ok, (m, [p.output()[-2000:] for p in procs])
    assert list(got["cue"].zero_point) == [0.0, 0.0, 0.0]
    assert got["cue"].base_resistance == ff["cue.base_resistance"]

    # accelerating through the transition band (v^C_x = 20 m/s, commanded vdot_x > 0): zero point
    # pushed to +1 on x; release the hand (button 0) and the stick runs to its zero point by itself
    s = AircraftState()
    s.v_c_mps.x = 20.0
    c = FcsCommand()
    c.v_c_dot_d_mps2.x = 1.0
    state[0], cmd[0] = s, c
    joy.buttons = [1, 0, 0, 0, 1]
    ok = ros_node.spin_until(lambda: settled([1.0, 0.0, 0.0], False), timeout_s=30)
    assert ok, (got["stick"], got["cue"], [p.output()[-2000:] for p in procs])
    assert list(got["cue"].zero_point) == [1.0, 0.0, 0.0] and got["cue"].resistance[0] == 1.0
