"""Two processes over DDS: the fdm node in lockstep, a test node answering every state with the
hover-trim command. The aircraft must hold hover; a NaN command and a truncated serialized command
in between are rejected."""

import math
import struct

import numpy as np
import pytest
from fdm_process import HOVER_50M_ARGS, start_hover_fdm

pytestmark = pytest.mark.ros

N_STEPS = 300


def test_fdm_node_holds_hover_in_lockstep_with_constant_trim_commands(ros_proc, ros_node, params_dir):
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from tiltwing_common.state_convert import state_msg_to_outputs, u_to_actuator_msg
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState

    u_trim = trim_hover(load_vehicle(params_dir / "aircraft.yaml")).u
    fdm = start_hover_fdm(ros_proc, [params_dir / "aircraft.yaml"])
    node = ros_node.node
    pub = node.create_publisher(ActuatorCommand, "/fcs/actuator_command", 10)
    states, clocks = {}, []

    def on_state(msg):
        k = msg.seq
        if k in states and k != 0:
            return
        states[k] = state_msg_to_outputs(msg)
        if k == 100 and "nan_sent" not in states:
            states["nan_sent"] = True
            bad = u_trim.copy()
            bad[2] = math.nan
            pub.publish(u_to_actuator_msg(bad, msg.header.stamp, k))
        if k == 150 and "cut_sent" not in states:
            states["cut_sent"] = True
            whole = serialize_message(u_to_actuator_msg(u_trim * 0.5, msg.header.stamp, k))
            pub.publish(whole[:60])  # raw bytes cut mid-array: not a command at all
        pub.publish(u_to_actuator_msg(u_trim, msg.header.stamp, k))

    node.create_subscription(AircraftState, "/fdm/state", on_state, 10)
    node.create_subscription(Clock, "/clock", lambda m: clocks.append(m.clock.sec + 1e-9 * m.clock.nanosec), 10)
    # send times of each /clock value and each state stamp (raw: the message info)
    sent = {"clock": {}, "state": {}}

    def sent_at(kind):
        def on_raw(data, info):
            sec, nanosec = struct.unpack_from("<iI", data, 4)
            sent[kind].setdefault(sec * 10**9 + nanosec, info["source_timestamp"])

        return on_raw

    node.create_subscription(Clock, "/clock", sent_at("clock"), 1000, raw=True)
    node.create_subscription(AircraftState, "/fdm/state", sent_at("state"), 1000, raw=True)
    ok = ros_node.spin_until(
        lambda: (
            max((k for k in states if isinstance(k, int)), default=-1) >= N_STEPS
            and max(clocks, default=0.0) >= N_STEPS * 0.01 - 1e-9
        ),
        timeout_s=90.0,
    )
    log = fdm.output()
    assert ok, f"lockstep stalled at {len(states)} states\n{log[-3000:]}"
    seqs = sorted(k for k in states if isinstance(k, int))
    assert seqs[: N_STEPS + 1] == list(range(N_STEPS + 1))  # every step, in order, none skipped
    last = states[N_STEPS]
    assert last.t_s == pytest.approx(N_STEPS * 0.01, abs=1e-9)
    assert max(clocks) >= last.t_s - 1e-9
    assert last.altitude_m == pytest.approx(50.0, abs=0.05)
    assert np.all(np.abs(last.euler_rad[:2]) < 1e-3) and np.linalg.norm(last.v_n_mps) < 0.05
    assert not last.on_ground
    assert np.allclose(last.actuators, u_trim, atol=1e-6)  # the NaN command was not applied
    assert fdm.wait_output("rejected actuator command", timeout_s=5.0), log[-3000:]
    assert fdm.wait_output("truncated", timeout_s=5.0), log[-3000:]  # the cut bytes, named
    # the time first, then the state of that time (tiltwing_common.lockstep, rule 1)
    both = sorted(set(sent["clock"]) & set(sent["state"]))
    assert len(both) >= N_STEPS
    late = [t for t in both if sent["clock"][t] > sent["state"][t]]
    assert not late, f"{len(late)} states sent before their /clock, first at {late[0] * 1e-9} s"


def test_fdm_node_lockstep_timeout_steps_with_last_command(ros_proc, ros_node, params_dir):
    """One command for state 0, then silence: the node warns and keeps stepping with it."""
    from tiltwing_model.limits import idle_actuators

    from tiltwing_common.state_convert import u_to_actuator_msg
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState

    idle = idle_actuators(load_vehicle(params_dir / "aircraft.yaml"))
    fdm = ros_proc(
        "tiltwing_fdm",
        "fdm",
        "-p",
        "mode:=lockstep",
        "-p",
        "lockstep_timeout_s:=0.1",
        params=[params_dir / "aircraft.yaml"],
    )
    node = ros_node.node
    pub = node.create_publisher(ActuatorCommand, "/fcs/actuator_command", 10)
    seqs = []

    def on_state(msg):
        seqs.append(msg.seq)
        if msg.seq == 0:
            pub.publish(u_to_actuator_msg(idle, msg.header.stamp, 0))

    node.create_subscription(AircraftState, "/fdm/state", on_state, 10)
    assert ros_node.spin_until(lambda: max(seqs, default=0) >= 5, timeout_s=60.0), fdm.output()[-3000:]
    assert fdm.wait_output("stepping with the last valid command", timeout_s=5.0)


def test_fdm_node_realtime_publishes_without_commands(ros_proc, ros_node, params_dir):
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock

    from tiltwing_msgs.msg import AircraftState

    fdm = ros_proc("tiltwing_fdm", "fdm", "-p", "mode:=realtime", params=[params_dir / "aircraft.yaml"])
    node = ros_node.node
    got = {"state": [], "clock": [], "odom": []}
    node.create_subscription(AircraftState, "/fdm/state", lambda m: got["state"].append(m), 10)
    node.create_subscription(Clock, "/clock", lambda m: got["clock"].append(m), 10)
    node.create_subscription(Odometry, "/fdm/odom", lambda m: got["odom"].append(m), 10)
    assert ros_node.spin_until(lambda: all(len(v) >= 20 for v in got.values()), timeout_s=60.0), fdm.output()[-3000:]
    s = got["state"]
    assert all(b.seq > a.seq for a, b in zip(s, s[1:]))
    assert s[-1].on_ground and s[-1].altitude_m > 0.5  # resting on the gear
    assert got["odom"][-1].header.frame_id == "odom" and got["odom"][-1].child_frame_id == "base_link"


def test_fdm_node_bad_parameter_exits_with_message(ros_proc, params_dir):
    fdm = ros_proc("tiltwing_fdm", "fdm", "-p", "mass_kg:=-5.0", params=[params_dir / "aircraft.yaml"])
    assert fdm.wait_exit(60.0) == 2
    out = fdm.output()
    assert "mass_kg" in out and "allowed" in out


def test_fdm_node_reads_environment_file(ros_proc, ros_node, params_dir, tmp_path):
    """The fdm node given environment.yaml after aircraft.yaml (as the launch passes them) flies in
    that air: a 5 m/s wind from the east is the state's wind_n_mps (air moving west) and, hovering
    still, its true airspeed: exactly at state 0, within 0.01 m/s over the first 20 steps (the
    wind's drag accelerates the aircraft downwind by a few cm/s^2: about 1e-3 m/s in 0.2 s)."""
    from tiltwing_common.state_convert import state_msg_to_outputs, u_to_actuator_msg
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState

    env = tmp_path / "environment.yaml"
    env.write_text("fdm:\n  ros__parameters:\n    wind:\n      speed_mps: 5.0\n      from_deg: 90.0\n")
    u_trim = trim_hover(load_vehicle(params_dir / "aircraft.yaml")).u
    fdm = start_hover_fdm(ros_proc, [params_dir / "aircraft.yaml", env])
    node = ros_node.node
    pub = node.create_publisher(ActuatorCommand, "/fcs/actuator_command", 10)
    states = {}

    def on_state(msg):
        states.setdefault(msg.seq, state_msg_to_outputs(msg))
        pub.publish(u_to_actuator_msg(u_trim, msg.header.stamp, msg.seq))

    node.create_subscription(AircraftState, "/fdm/state", on_state, 10)
    assert ros_node.spin_until(lambda: max(states, default=-1) >= 20, timeout_s=60.0), fdm.output()[-3000:]
    for k in range(21):
        assert np.allclose(states[k].wind_n_mps, [0.0, -5.0, 0.0], atol=1e-9)
        assert states[k].v_tas_mps == pytest.approx(5.0, abs=0.0 if k == 0 else 0.01)


END_SEQ = 20  # the state of end_s = 0.2 s at 100 Hz


def test_fdm_node_steps_no_further_than_end_s(ros_proc, ros_node, params_dir):
    """end_s (tiltwing launch --duration): the state at end_s is the last one, however many
    commands answer it and however long the fdm then waits."""
    from tiltwing_common.state_convert import u_to_actuator_msg
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState

    u_trim = trim_hover(load_vehicle(params_dir / "aircraft.yaml")).u
    fdm = ros_proc(
        "tiltwing_fdm", "fdm", *HOVER_50M_ARGS, "-p", f"end_s:={END_SEQ * 0.01}", params=[params_dir / "aircraft.yaml"]
    )
    pub = ros_node.node.create_publisher(ActuatorCommand, "/fcs/actuator_command", 10)
    seqs = []

    def on_state(msg):
        seqs.append(msg.seq)
        pub.publish(u_to_actuator_msg(u_trim, msg.header.stamp, msg.seq))  # answer each, the last too

    ros_node.node.create_subscription(AircraftState, "/fdm/state", on_state, 100)
    assert ros_node.spin_until(lambda: END_SEQ in seqs, timeout_s=60.0), fdm.output()[-3000:]
    # 3 s: past the fdm's 1 s lockstep timeout (it would step on with the last command) and its
    # 0.5 s republish of state 0, both of which would show here as a later state
    ros_node.spin_for(3.0)
    assert max(seqs) == END_SEQ and sorted(set(seqs)) == list(range(END_SEQ + 1)), seqs
    assert "end_s reached (state 20)" in fdm.output() and "stepping with the last valid command" not in fdm.output()
