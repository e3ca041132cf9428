"""``tiltwing topic list|info|echo|hz`` against a live publisher, plus their pure helpers."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import threading
import time

import pytest
from msg_samples import message_class
from rclpy.qos import QoSProfile

from tiltwing_tools.topic_tools import format_value, period_stats, resolve_field

RATE_HZ = 50.0


def test_period_stats_hand_derived():
    st = period_stats([0.0, 0.1, 0.3, 0.6])  # periods 0.1, 0.2, 0.3
    assert st["rate_hz"] == pytest.approx(5.0)
    assert (st["min_s"], st["max_s"]) == pytest.approx((0.1, 0.3))
    assert st["std_s"] == pytest.approx(math.sqrt(0.02 / 3))
    assert st["window"] == 4
    assert period_stats([1.0]) is None


def test_resolve_field_paths_and_errors():
    m = message_class("tiltwing_msgs/AircraftState")()
    m.v_c_mps.x = 12.5
    m.actuators.thrust_n[2] = 900.0
    assert resolve_field(m, "v_c_mps.x") == 12.5
    assert resolve_field(m, "actuators.thrust_n[2]") == 900.0
    assert format_value(resolve_field(m, "v_c_mps")) == "x: 12.5\ny: 0.0\nz: 0.0"
    with pytest.raises(KeyError, match="no field 'w' in v_c_mps .*fields: x, y, z"):
        resolve_field(m, "v_c_mps.w")


@pytest.fixture
def live_state(ros_node):
    """AircraftState on /topic_test/state at 50 Hz from a thread, v_c_mps.x = message index."""
    cls = message_class("tiltwing_msgs/AircraftState")
    pub = ros_node.node.create_publisher(cls, "/topic_test/state", QoSProfile(depth=100))
    stop = threading.Event()

    def run():
        t0 = time.monotonic()
        i = 0
        while not stop.is_set():
            m = cls(seq=i)
            m.v_c_mps.x = float(i)
            pub.publish(m)
            i += 1
            time.sleep(max(0.0, t0 + i / RATE_HZ - time.monotonic()))

    th = threading.Thread(target=run, daemon=True)
    th.start()
    yield pub
    stop.set()
    th.join(2)


def tiltwing(*args, timeout=60):
    return subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", *args], capture_output=True, text=True, timeout=timeout
    )


@pytest.mark.ros
def test_echo_prints_n_consecutive_values_of_one_field(live_state):
    res = tiltwing("topic", "echo", "/topic_test/state", "v_c_mps.x", "--n", "3", "--timeout", "30")
    assert res.returncode == 0, res.stderr
    values = [float(v) for v in res.stdout.split("---") if v.strip()]
    assert len(values) == 3
    assert values[1] - values[0] == 1.0 and values[2] - values[1] == 1.0  # no gap, in order


@pytest.mark.ros
def test_echo_whole_message_and_bad_field(live_state):
    res = tiltwing("topic", "echo", "/topic_test/state", "--once", "--timeout", "30")
    assert res.returncode == 0, res.stderr
    assert re.search(r"^v_c_mps:\n  x: \d+\.0\n  y: 0\.0", res.stdout, re.M), res.stdout
    bad = tiltwing("topic", "echo", "/topic_test/state", "v_c_mps.q", "--timeout", "30")
    assert bad.returncode == 1 and "no field 'q'" in bad.stderr and "Traceback" not in bad.stderr


@pytest.mark.ros
def test_hz_reports_the_publish_rate(live_state):
    res = tiltwing("topic", "hz", "/topic_test/state", "--count", "2", "--period", "1.5", "--timeout", "30")
    assert res.returncode == 0, res.stderr
    rates = [float(r) for r in re.findall(r"average rate: ([\d.]+)", res.stdout)]
    stats = re.findall(r"min: ([\d.]+)s max: ([\d.]+)s std dev: ([\d.]+)s", res.stdout)
    assert len(rates) == 2 and stats, res.stdout
    # 50 Hz published from a paced thread; a factor-of-2 band catches a wrong formula, not jitter
    assert 25.0 < rates[-1] < 100.0, res.stdout
    lo, hi, _ = map(float, stats[-1])
    assert lo <= 1.0 / rates[-1] <= hi


@pytest.mark.ros
def test_list_and_info_show_type_and_endpoint_counts(live_state):
    res = tiltwing("topic", "list", "--spin-time", "5")  # a loaded machine discovers slowly
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stdout.splitlines() if ln.startswith("/topic_test/state ")]
    assert lines, res.stdout + res.stderr
    line = lines[0]
    assert line.split()[1:] == ["tiltwing_msgs/msg/AircraftState", "1", "0"]
    info = tiltwing("topic", "info", "/topic_test/state", "-v", "--spin-time", "5")
    assert info.returncode == 0, info.stderr
    assert "Type: tiltwing_msgs/msg/AircraftState" in info.stdout
    assert "Publisher count: 1" in info.stdout and "Subscription count: 0" in info.stdout
    assert "reliable" in info.stdout and "RIHS01_" in info.stdout
    missing = tiltwing("topic", "info", "/topic_test/none", "--spin-time", "0.5")
    assert missing.returncode == 1 and "unknown topic" in missing.stderr


@pytest.mark.ros
def test_echo_takes_a_type_and_field_as_ros2cli_does(live_state):
    res = tiltwing(
        "topic",
        "echo",
        "/topic_test/state",
        "tiltwing_msgs/msg/AircraftState",
        "--field",
        "v_c_mps.x",
        "-n",
        "3",
        "--timeout",
        "30",
    )
    assert res.returncode == 0, res.stderr
    values = [float(v) for v in res.stdout.split("---") if v.strip()]
    assert len(values) == 3 and values[2] - values[0] == 2.0  # -n 3: three in a row
    wrong = tiltwing("topic", "echo", "/topic_test/state", "std_msgs/msg/Nope", "--timeout", "5")
    assert wrong.returncode == 1 and "not installed" in wrong.stderr


@pytest.fixture
def live_sim_state(ros_node):
    """/clock then /topic_sim/state (stamped like the clock) at 50 Hz wall, simulation time
    advancing 40 ms per message: 25 Hz in simulation time."""
    from rosgraph_msgs.msg import Clock

    cls = message_class("tiltwing_msgs/AircraftState")
    pub = ros_node.node.create_publisher(cls, "/topic_sim/state", QoSProfile(depth=100))
    pub_clock = ros_node.node.create_publisher(Clock, "/clock", QoSProfile(depth=100))
    stop = threading.Event()

    def run():
        t0 = time.monotonic()
        i = 0
        while not stop.is_set():
            c = Clock()
            c.clock.sec, c.clock.nanosec = divmod(i * 40_000_000, 10**9)
            pub_clock.publish(c)
            m = cls(seq=i)
            m.header.stamp = c.clock
            pub.publish(m)
            i += 1
            time.sleep(max(0.0, t0 + i / RATE_HZ - time.monotonic()))

    th = threading.Thread(target=run, daemon=True)
    th.start()
    yield pub
    stop.set()
    th.join(2)


@pytest.mark.ros
def test_hz_use_sim_time_measures_periods_in_simulation_time(live_sim_state):
    res = tiltwing(
        "topic", "hz", "/topic_sim/state", "--use-sim-time", "--count", "2", "--period", "2", "--timeout", "30"
    )
    assert res.returncode == 0, res.stderr
    rates = [float(r) for r in re.findall(r"average rate: ([\d.]+)", res.stdout)]
    stds = [float(s) for s in re.findall(r"std dev: ([\d.]+)s", res.stdout)]
    # each message at the /clock value sent before it: exactly 40 ms apart whatever the wall
    # jitter (the printed 3 decimals of the rate, 6 of the std)
    assert rates and rates[-1] == pytest.approx(25.0, abs=1e-3), res.stdout
    assert stds[-1] == 0.0, res.stdout


@pytest.mark.ros
def test_list_show_types_prints_ros2cli_lines(live_state):
    res = tiltwing("topic", "list", "-t", "--spin-time", "5")
    assert res.returncode == 0, res.stderr
    assert "/topic_test/state [tiltwing_msgs/msg/AircraftState]" in res.stdout.splitlines(), res.stdout
