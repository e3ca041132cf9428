"""Pilot executables as processes: scripted pilot exit status on completion and on a timed-out
segment (on simulation time from /clock published here), and clear refusals of the keyboard and
joystick pilots where no terminal or joystick exists."""

import pytest

from pilot_interface.pilot_schema import JOY_SCHEMA, JOYSTICK_SCHEMA, KEYBOARD_SCHEMA, RECORDED_SCHEMA, SCRIPTED_SCHEMA
from tiltwing_common.params import ParamError, load_params_file, read_params_section

pytestmark = pytest.mark.ros


def test_pilot_parameter_file_matches_schemas(params_dir, tmp_path):
    """Every pilot node has its section in params/pilot.yaml, every key of it is one of the node's
    schema and reaches the loaded values as written; a misspelt key is refused naming file and key."""
    path = params_dir / "pilot.yaml"
    for schema in (SCRIPTED_SCHEMA, RECORDED_SCHEMA, JOY_SCHEMA, JOYSTICK_SCHEMA, KEYBOARD_SCHEMA):
        raw = read_params_section(path, schema.node)
        assert raw, f"{path} has no section for {schema.node}"
        values = load_params_file(path, schema)
        assert set(raw) - {"use_sim_time"} <= set(schema.names()), (schema.node, set(raw) - set(schema.names()))
        for key, value in raw.items():
            if key != "use_sim_time":
                assert values[key] == pytest.approx(value) if isinstance(value, float) else values[key] == value, key
        bad = tmp_path / f"{schema.node}.yaml"
        bad.write_text(f"{schema.node}:\n  ros__parameters:\n    no_such_key_x: 1\n")
        with pytest.raises(ParamError, match=rf"{bad.name}.*no_such_key_x"):
            load_params_file(bad, schema)


def _fly(ros_proc, ros_node, script_text, tmp_path, climb_rate_mps):
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock

    from tiltwing_msgs.msg import AircraftState, PilotHand

    script = tmp_path / "m.yaml"
    script.write_text(script_text)
    proc = ros_proc(
        "pilot_interface",
        "scripted_pilot",
        "-p",
        "use_sim_time:=true",
        "-p",
        f"script_path:={script}",
        "-p",
        "exit_when_done:=true",
    )
    node = ros_node.node
    clock_pub = node.create_publisher(Clock, "/clock", 10)
    state_pub = node.create_publisher(AircraftState, "/fdm/state", 10)
    hands = []
    node.create_subscription(PilotHand, "/pilot/hand", hands.append, 50)
    sim_ns = [0]

    def tick():  # 50 ms of simulation time per 10 ms of wall time
        sim_ns[0] += 50_000_000
        stamp = Time(sec=sim_ns[0] // 10**9, nanosec=sim_ns[0] % 10**9)
        clock_pub.publish(Clock(clock=stamp))
        s = AircraftState()
        s.header.stamp = stamp
        s.altitude_m = climb_rate_mps * sim_ns[0] * 1e-9
        state_pub.publish(s)

    # start simulation time once the pilot sees our state and we see its hand
    assert ros_node.wait_for_subscribers(state_pub, 1, timeout_s=30), proc.output()
    assert ros_node.wait_for_publishers("/pilot/hand", 1, timeout_s=30), proc.output()
    node.create_timer(0.01, tick)
    ros_node.spin_until(lambda: not proc.running(), timeout_s=60)
    return proc, hands


SCRIPT = """
segments:
  - {name: climb, heave: 1, hand: {x: 0.3}, until: "h > 5 m", timeout_s: 20}
  - {name: level, heave: 0, duration_s: 1.0}
"""


def test_scripted_pilot_exits_zero_when_the_script_completes(ros_proc, ros_node, tmp_path):
    proc, hands = _fly(ros_proc, ros_node, SCRIPT, tmp_path, climb_rate_mps=2.0)
    assert proc.wait_exit(10) == 0, proc.output()
    out = proc.output()
    assert "segment 1 'climb' reached" in out and "segment 2 'level' reached" in out and "complete" in out
    assert any(h.dh == 1.0 and h.position[0] == pytest.approx(0.3) for h in hands)


def test_scripted_pilot_exits_nonzero_naming_the_timed_out_segment(ros_proc, ros_node, tmp_path):
    proc, _ = _fly(ros_proc, ros_node, SCRIPT.replace("timeout_s: 20", "timeout_s: 3"), tmp_path, climb_rate_mps=0.0)
    assert proc.wait_exit(10) == 1, proc.output()
    assert "error: segment 1 'climb' timed out" in proc.output()
    assert "'h > 5 m' not met (h = 0.00 m)" in proc.output()


def test_keyboard_pilot_refuses_without_a_terminal(ros_proc):
    proc = ros_proc("pilot_interface", "keyboard_pilot")  # stdin is /dev/null here
    assert proc.wait_exit(30) == 2
    assert "stdin is not a TTY" in proc.output()


def test_joystick_pilot_without_joystick_exits_with_clear_message(ros_proc):
    proc = ros_proc("pilot_interface", "joystick_pilot", "-p", "evdev.device_path:=/nonexistent/event7")
    assert proc.wait_exit(30) == 1
    assert "no joystick" in proc.output() and "/nonexistent/event7" in proc.output()
