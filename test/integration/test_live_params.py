"""Parameters of running nodes over DDS: a set outside the range is refused with the range in the
reason, a start-up value is refused as read-only, a live gain is accepted and reaches the core
(the node's next output follows the equation with the new gain), and a dump loads back into a
new node with the same values; list/get/set/dump through `tiltwing param`."""

import math
import os
import subprocess
import sys
import time

import pytest
import yaml

pytestmark = pytest.mark.ros


def _call(ros, future, timeout_s=10.0):
    assert ros.spin_until(future.done, timeout_s), "no answer from the node's parameter service"
    return future.result()


def _client(ros, name):
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(ros.node, name)
    assert client.wait_for_services(timeout_sec=30.0), f"{name}: no parameter services"
    return client


def _set(ros, client, name, value):
    from rclpy.parameter import Parameter

    return _call(ros, client.set_parameters([Parameter(name, value=value)])).results[0]


def tiltwing(*args, timeout_s=60.0):
    """`tiltwing ARGS` as a user runs it: (exit status, stdout, stderr)."""
    r = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout_s,
        env=dict(os.environ),
    )
    return r.returncode, r.stdout, r.stderr


def test_controller_refuses_out_of_range_and_read_only_and_takes_a_live_gain(ros_proc, ros_node, params_dir):
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import parameter_value_to_python

    proc = ros_proc("tiltwing_fcs", "controller", params=[params_dir / "controller.yaml"])
    client = _client(ros_node, "controller")

    res = _set(ros_node, client, "ndi.k_vy_roll_per_s", 1e9)
    assert not res.successful
    assert "ndi.k_vy_roll_per_s" in res.reason and "[0, 10] 1/s" in res.reason, res.reason
    res = _set(ros_node, client, "ndi.k_p_att_per_s2", [16.0, 16.0, 1e4])  # an array element
    assert not res.successful and "[0, 400]" in res.reason, res.reason
    res = _set(ros_node, client, "rate_hz", 50.0)
    assert not res.successful and "read-only" in res.reason and "-p rate_hz:=" in res.reason, res.reason
    res = _set(ros_node, client, "ndi.k_v_per_s", [2.0, 1.0, 1.5])
    assert res.successful, res.reason
    res = _set(ros_node, client, "ndi.k_vy_roll_per_s", 1)  # a whole number for a float
    assert res.successful, res.reason
    values = _call(ros_node, client.get_parameters(["ndi.k_v_per_s", "ndi.k_vy_roll_per_s", "rate_hz"])).values
    assert [parameter_value_to_python(v) for v in values][:2] == [[2.0, 1.0, 1.5], 1.0]
    assert proc.wait_output("set ndi.k_v_per_s = [2.0, 1.0, 1.5]", 10), proc.output()  # applied

    desc = {
        d.name: d
        for d in _call(
            ros_node, client.describe_parameters(["rate_hz", "ndi.k_vy_roll_per_s", "alloc.max_iter", "ndi.k_v_per_s"])
        ).descriptors
    }
    assert desc["rate_hz"].read_only and not desc["ndi.k_vy_roll_per_s"].read_only
    r = desc["ndi.k_vy_roll_per_s"].floating_point_range[0]
    assert (r.from_value, r.to_value) == (0.0, 10.0) and "1/s" in desc["ndi.k_vy_roll_per_s"].description
    assert desc["alloc.max_iter"].type == ParameterType.PARAMETER_INTEGER
    assert desc["alloc.max_iter"].integer_range[0].to_value == 100000
    assert desc["ndi.k_v_per_s"].type == ParameterType.PARAMETER_DOUBLE_ARRAY
    assert not any(d.dynamic_typing for d in desc.values())

    status, out, err = tiltwing("param", "set", "controller", "ndi.k_vy_roll_per_s", "1e9")
    assert status == 1 and "Setting parameter failed" in err and "[0, 10] 1/s" in err, (out, err)
    assert proc.running(), proc.output()


def test_controller_hedge_bound_set_live_bounds_its_next_hedges(ros_proc, ros_node, params_dir):
    """The hedge (the pseudo-control deficit as acceleration) is clipped per channel to hedge.max
    (tiltwing_fcs.controller step 5). The states here carry a load factor n^B = 0 (free fall, as
    the message's v_b_dot comes from eq:loadfactor) at hover-trim thrust: the incremental velocity
    loop measures no specific force, demands far more f_z than one step of thrust rate can add, and
    the v_z hedge sits on its bound; with the bound set lower while the node runs, the next hedges
    sit on the new bound."""
    from rclpy.parameter import parameter_value_to_python

    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.state_convert import outputs_to_state_msg
    from tiltwing_fcs.command_filter.convert import filter_output_to_msg
    from tiltwing_fcs.interfaces import FilterOutput
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import AircraftState, ControllerStatus, FcsCommand

    proc = ros_proc("tiltwing_fcs", "controller", "-p", "command_wait_s:=5.0", params=[params_dir / "controller.yaml"])
    n = ros_node.node
    pub_cmd = n.create_publisher(FcsCommand, "/fcs/command", 10)
    pub_state = n.create_publisher(AircraftState, "/fdm/state", 10)
    got = {}
    n.create_subscription(ControllerStatus, "/fcs/status", lambda m: got.setdefault(m.state_seq, m), 10)
    for pub in (pub_cmd, pub_state):
        assert ros_node.wait_for_subscribers(pub, 1, timeout_s=30), proc.output()
    assert ros_node.wait_for_publishers("/fcs/status", 1, 30), proc.output()
    u = trim_hover(load_vehicle()).u

    def exchange(k):
        o = AircraftOutputs(
            t_s=0.01 * k,
            seq=k,
            r_n_m=[0.0, 0.0, -50.0],
            euler_rad=[0.05 if k else 0.0, 0.0, 0.0],
            altitude_m=50.0,
            h_hat_m=50.0,
            on_ground=False,
            actuators=list(u),
        )
        state = outputs_to_state_msg(o, 0.01 * k)
        cmd = filter_output_to_msg(FilterOutput(t_s=0.01 * k))  # wings level commanded
        cmd.header.stamp = state.header.stamp
        pub_cmd.publish(cmd)
        ros_node.spin_for(0.05)
        pub_state.publish(state)
        assert ros_node.spin_until(lambda: k in got, 20), proc.output()[-1500:]
        return list(got[k].hedge)

    client = _client(ros_node, "controller")
    bound = parameter_value_to_python(_call(ros_node, client.get_parameters(["hedge.max"])).values[0])
    before = [exchange(k) for k in range(4)]
    assert max(abs(h[2]) for h in before) == bound[2]  # on its bound (a clip: exact)
    new = list(bound)
    new[2] = bound[2] / 3.0
    assert _set(ros_node, client, "hedge.max", new).successful
    after = [exchange(k) for k in range(4, 8)]
    assert max(abs(h[2]) for h in after) == new[2], after  # on the new bound
    assert all(abs(h[i]) <= new[i] for h in after for i in range(6))


def _state(k):
    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.state_convert import outputs_to_state_msg

    o = AircraftOutputs(t_s=0.01 * k, seq=k, altitude_m=50.0, h_hat_m=50.0, on_ground=False)
    o.actuators[8:10] = math.pi / 2
    return outputs_to_state_msg(o, 0.01 * k)


def test_command_filter_gain_set_live_reaches_the_core(ros_proc, ros_node, params_dir):
    """v^C_z,d = -K_h (h_com - h) (command_filter.altitude) in the published FcsCommand, with
    the file's K_h before the set and the new one after."""
    from tiltwing_msgs.msg import AircraftState, FcsCommand, Inceptor

    proc = ros_proc("tiltwing_fcs", "command_filter", params=[params_dir / "command_filter.yaml"])
    n = ros_node.node
    pub_stick = n.create_publisher(Inceptor, "/pilot/stick", 10)
    pub_state = n.create_publisher(AircraftState, "/fdm/state", 10)
    received = []
    n.create_subscription(FcsCommand, "/fcs/command", received.append, 50)
    for pub in (pub_stick, pub_state):
        assert ros_node.wait_for_subscribers(pub, 1, timeout_s=30), proc.output()
    assert ros_node.wait_for_publishers("/fcs/command", 1, timeout_s=30), proc.output()
    # one command per state, never resent, so it is lost if the filter's writer has not matched
    # our reader yet: state 0 (no stick yet: released, the climb starts at state 1) is resent until
    # answered, which proves that match before the first asserted command
    warm = _state(0)
    key = (warm.header.stamp.sec, warm.header.stamp.nanosec)
    answered = lambda: any((c.header.stamp.sec, c.header.stamp.nanosec) == key for c in received)
    end = time.monotonic() + 30  # as the discovery waits above
    while not answered() and time.monotonic() < end:
        pub_state.publish(warm)
        ros_node.spin_until(answered, timeout_s=0.5)  # the resend period, not a deadline
    assert answered(), proc.output()
    client = _client(ros_node, "command_filter")
    k_h = yaml.safe_load((params_dir / "command_filter.yaml").read_text())["command_filter"]["ros__parameters"][
        "altitude"
    ]["k_h"]

    def exchange(k):
        pub_stick.publish(Inceptor(dx=0.0, dy=0.0, dz=0.0, dh=0.8, hand_on=True))  # climb
        ros_node.spin_for(0.05)
        msg = _state(k)
        pub_state.publish(msg)
        want = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        match = lambda: [c for c in received if (c.header.stamp.sec, c.header.stamp.nanosec) == want]
        assert ros_node.spin_until(lambda: bool(match()), timeout_s=10), f"no command for state {k}"
        return match()[0]

    for k in range(1, 8):
        cmd = exchange(k)
    assert cmd.h_com_m > 50.0 and not cmd.stick_released
    # 1e-9 relative: one product of the same doubles in the node, carried exactly by CDR
    assert cmd.v_c_d_mps.z == pytest.approx(-k_h * (cmd.h_com_m - 50.0), rel=1e-9)
    assert _set(ros_node, client, "altitude.k_h", 4.0 * k_h).successful
    cmd = exchange(8)
    assert cmd.v_c_d_mps.z == pytest.approx(-4.0 * k_h * (cmd.h_com_m - 50.0), rel=1e-9)
    res = _set(ros_node, client, "altitude.k_h", 1e9)
    assert not res.successful and "[0.01, 10] 1/s" in res.reason, res.reason
    cmd = exchange(9)
    assert cmd.v_c_d_mps.z == pytest.approx(-4.0 * k_h * (cmd.h_com_m - 50.0), rel=1e-9)  # unchanged


def test_dump_passes_the_checker_and_loads_back_into_a_new_node(ros_proc, params_dir, tmp_path):
    """`tiltwing param dump` of a node with a live gain changed; `tiltwing params check` accepts
    the dump (rclpy's own parameters in it, the section /command_filter); a node started with it
    holds the same values, by `tiltwing param list/get/dump`."""
    from tiltwing_tools.param_check import check_file

    first = ros_proc("tiltwing_fcs", "command_filter", params=[params_dir / "command_filter.yaml"])
    status, out, err = tiltwing("param", "set", "command_filter", "lateral.trc_k_p", "0.45", timeout_s=90)
    assert status == 0 and "Set parameter successful" in out, (out, err, first.output())
    status, out, err = tiltwing("param", "list", "command_filter")
    names = [line.strip() for line in out.splitlines()]
    assert status == 0 and "altitude.k_h" in names and "use_sim_time" in names, (out, err)
    assert all(line.startswith("  ") for line in out.splitlines())
    status, out, err = tiltwing("param", "get", "command_filter", "lateral.trc_k_p")
    assert status == 0 and out.strip() == "Double value is: 0.45", (out, err)
    dump = tmp_path / "command_filter_dump.yaml"
    status, out, err = tiltwing("param", "dump", "command_filter", "-o", str(dump))
    assert status == 0, err
    doc = yaml.safe_load(dump.read_text())
    assert list(doc) == ["/command_filter"] and "use_sim_time" in doc["/command_filter"]["ros__parameters"]
    assert check_file(dump) == ["command_filter"]
    status, out, err = tiltwing("params", "check", str(dump))
    assert status == 0 and out.startswith("ok"), (out, err)
    first.stop()

    second = ros_proc("tiltwing_fcs", "command_filter", params=[dump])
    status, out2, err = tiltwing("param", "dump", "command_filter", timeout_s=90)
    assert status == 0, (err, second.output())
    assert yaml.safe_load(out2) == doc
    status, out, err = tiltwing("param", "get", "command_filter", "lateral.trc_k_p")
    assert out.strip() == "Double value is: 0.45", (out, err)


def test_param_cli_names_a_missing_node(tmp_path):
    status, out, err = tiltwing("param", "--timeout", "1", "list", "no_such_node")
    assert status == 2 and "/no_such_node not found" in err, (out, err)
