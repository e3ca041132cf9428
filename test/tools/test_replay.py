"""Replay of a bag into fresh subscribers: message sequence, recorded timing scaled by the rate
factor, start offset, loop, and /clock from the log time driving a use_sim_time node."""

from __future__ import annotations

import signal
import time

import numpy as np
import pytest
from msg_samples import message_class
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from tools_readers import flushed_counts

from tiltwing_tools.mcap_writer import BagWriter

pytestmark = pytest.mark.ros

T0_NS = 1_000 * 10**9  # bag time starts at 1000 s: far from wall time, so sim time is visible
QOS = QoSProfile(depth=1000)
QOS_META = [{"history": "keep_last", "depth": 1000, "reliability": "reliable", "durability": "volatile"}]


def gaps_ms(i: int) -> float:
    """Irregular recorded spacing: 5, 20, 45 ms repeating."""
    return (5.0, 20.0, 45.0)[i % 3]


def write_bag(path, n=60):
    """Topic /replay_test/a (Inceptor, dx = index) with irregular gaps and /replay_test/b
    (AircraftState, seq = index) every 3rd message; returns the log times of /replay_test/a."""
    inc, state = message_class("tiltwing_msgs/Inceptor"), message_class("tiltwing_msgs/AircraftState")
    times = []
    with BagWriter(path) as w:
        a = w.add_topic("/replay_test/a", "tiltwing_msgs/msg/Inceptor", QOS_META)
        b = w.add_topic("/replay_test/b", "tiltwing_msgs/msg/AircraftState", QOS_META)
        t = T0_NS
        for i in range(n):
            w.write(a, serialize_message(inc(dx=float(i))), t)
            times.append(t)
            if i % 3 == 0:
                w.write(b, serialize_message(state(seq=i)), t + 1000)
            t += int(gaps_ms(i) * 1e6)
    return times


def collect(ros_node, topic, cls, store):
    def on_msg(data, info):
        store.append((deserialize_message(data, cls), info["received_timestamp"]))

    return ros_node.node.create_subscription(cls, topic, on_msg, QOS, raw=True)


def test_replay_reproduces_sequence_and_timing_scaled_by_rate(ros_proc, ros_node, tmp_path):
    bag = tmp_path / "timed.mcap"
    log_a = write_bag(bag)
    inc, state = message_class("tiltwing_msgs/Inceptor"), message_class("tiltwing_msgs/AircraftState")
    got_a, got_b = [], []
    collect(ros_node, "/replay_test/a", inc, got_a)
    collect(ros_node, "/replay_test/b", state, got_b)
    rate = 2.0
    proc = ros_proc("tiltwing_tools", "replay", args=[str(bag), "--rate", str(rate), "--wait-for-subscribers", "20"])
    ok = ros_node.spin_until(lambda: len(got_a) == 60 and len(got_b) == 20, timeout_s=30)
    assert ok, (len(got_a), len(got_b), proc.output())
    assert [m.dx for m, _ in got_a] == [float(i) for i in range(60)]
    assert [m.seq for m, _ in got_b] == list(range(0, 60, 3))
    # Timing: arrival times against the recorded log times / rate. Anchored on the median offset,
    # not on message 0 (whose delivery may be late on a loaded machine, shifting every other
    # error by as much). The rate is judged by the slope of arrival against schedule over this
    # 0.7 s span: a rate factor off by 1.5x or more leaves it outside [0.67, 1.5], while jitter
    # and machine stalls (up to ~200 ms seen at a load of 4-5 on 2 cores) move it by less; and 90 %
    # of the messages arrive within 200 ms of the schedule.
    rec_s = np.array([(t - log_a[0]) * 1e-9 / rate for t in log_a])
    got_s = np.array([(r - got_a[0][1]) * 1e-9 for _, r in got_a])
    resid_ms = (got_s - rec_s - np.median(got_s - rec_s)) * 1e3
    slope = np.polyfit(rec_s, got_s, 1)[0]
    assert 1 / 1.5 <= slope <= 1.5, (slope, resid_ms.round(1).tolist())
    assert np.sort(np.abs(resid_ms))[int(0.9 * resid_ms.size)] <= 200.0, resid_ms.round(1).tolist()
    assert proc.wait_exit(20) == 0, proc.output()


def test_start_offset_and_loop(ros_proc, ros_node, tmp_path):
    bag = tmp_path / "loop.mcap"
    log_a = write_bag(bag, n=30)
    inc = message_class("tiltwing_msgs/Inceptor")
    got = []
    collect(ros_node, "/replay_test/a", inc, got)
    offset_s = (log_a[21] - log_a[0]) * 1e-9  # exactly the log time of message 21
    ros_proc(
        "tiltwing_tools",
        "replay",
        args=[
            str(bag),
            "--topics",
            "/replay_test/a",
            "--start-offset",
            f"{offset_s:.9f}",
            "--loop",
            "--rate",
            "4",
            "--wait-for-subscribers",
            "20",
        ],
    )
    assert ros_node.spin_until(lambda: len(got) >= 18, timeout_s=30)
    assert [m.dx for m, _ in got[:18]] == [float(i) for i in range(21, 30)] * 2


def test_clock_from_replay_drives_a_sim_time_node(ros_proc, ros_node, tmp_path, _rclpy_session):
    bag = tmp_path / "clock.mcap"
    log_a = write_bag(bag, n=30)
    follower = _rclpy_session.create_node(
        "replay_test_sim_time_follower", parameter_overrides=[Parameter("use_sim_time", value=True)]
    )
    ros_node.executor.add_node(follower)
    inc = message_class("tiltwing_msgs/Inceptor")
    seen = []  # (index, follower's clock at arrival, ns)
    follower.create_subscription(
        inc, "/replay_test/a", lambda m: seen.append((int(m.dx), follower.get_clock().now().nanoseconds)), QOS
    )
    try:
        proc = ros_proc(
            "tiltwing_tools",
            "replay",
            args=[
                str(bag),
                "--topics",
                "/replay_test/a",
                "--clock",
                "50",
                "--wait-for-subscribers",
                "20",
                "--delay",
                "1.0",
            ],
        )
        assert ros_node.spin_until(lambda: len(seen) == 30, timeout_s=30), proc.output()
        ros_node.spin_until(lambda: follower.get_clock().now().nanoseconds == log_a[-1], 5)
        clock = [c for _, c in seen]
        assert clock == sorted(clock)  # sim time never runs backwards
        assert T0_NS - 10**9 <= clock[0] and clock[-1] <= log_a[-1]  # the bag's time, not wall
        # /clock carries each message's log time just before the message itself; at arrival the
        # follower's clock is at most one clock period (20 ms) plus delivery behind that time.
        behind_ms = [(log_a[i] - c) * 1e-6 for i, c in seen]
        assert abs(float(np.median(behind_ms))) <= 25.0, behind_ms
        assert follower.get_clock().now().nanoseconds == log_a[-1]  # ends at the last log time
    finally:
        ros_node.executor.remove_node(follower)
        follower.destroy_node()


def test_start_paused_then_resume_with_remap_and_exclude(ros_proc, ros_node, tmp_path):
    """-p: nothing is published until /replay/resume is called; --remap moves a topic;
    --exclude-topics leaves one out."""
    from std_srvs.srv import Trigger

    bag = tmp_path / "paused.mcap"
    write_bag(bag, n=30)
    inc, state = message_class("tiltwing_msgs/Inceptor"), message_class("tiltwing_msgs/AircraftState")
    moved, original, excluded = [], [], []
    collect(ros_node, "/replay_test/moved", inc, moved)
    collect(ros_node, "/replay_test/a", inc, original)
    collect(ros_node, "/replay_test/b", state, excluded)
    proc = ros_proc(
        "tiltwing_tools",
        "replay",
        args=[
            str(bag),
            "-p",
            "--remap",
            "/replay_test/a:=/replay_test/moved",
            "--exclude-topics",
            "/replay_test/b",
            "--wait-for-subscribers",
            "20",
        ],
    )
    assert proc.wait_output("paused: call /replay/resume", 30), proc.output()
    ros_node.spin_for(1.0)  # the whole bag lasts 0.6 s: it would be over
    assert moved == [] and original == [] and excluded == []
    client = ros_node.node.create_client(Trigger, "/replay/resume")
    assert client.wait_for_service(timeout_sec=20), proc.output()
    future = client.call_async(Trigger.Request())
    assert ros_node.spin_until(future.done, timeout_s=20) and future.result().success
    assert ros_node.spin_until(lambda: len(moved) == 30, timeout_s=30), proc.output()
    assert [m.dx for m, _ in moved] == [float(i) for i in range(30)]
    assert proc.wait_exit(20) == 0, proc.output()
    ros_node.spin_for(0.3)
    assert original == [] and excluded == []


def test_a_sim_time_bag_replayed_with_clock_drives_a_sim_time_node(ros_proc, ros_node, tmp_path, _rclpy_session):
    """Recorded with --use-sim-time from a graph that sends /clock then its state, replayed with
    --clock (40 Hz when no value is given): a use_sim_time node is at each state's stamp when
    the state arrives, in simulation time (seconds from 0, not the wall clock's epoch)."""
    from rosgraph_msgs.msg import Clock

    bag = tmp_path / "simbag"
    rec = ros_proc(
        "tiltwing_tools", "recorder", args=["-o", str(bag), "--use-sim-time", "--topics", "/clock", "/replay_sim/state"]
    )
    state = message_class("tiltwing_msgs/AircraftState")
    pub_clock = ros_node.node.create_publisher(Clock, "/clock", QOS)
    pub_state = ros_node.node.create_publisher(state, "/replay_sim/state", QOS)
    assert ros_node.wait_for_subscribers(pub_clock, 2, timeout_s=20), rec.output()
    assert ros_node.wait_for_subscribers(pub_state, 1, timeout_s=20), rec.output()
    n, dt_ns = 100, 20_000_000  # 2 s of simulation time, sent 5x faster
    for k in range(n):
        c = Clock()
        c.clock.sec, c.clock.nanosec = divmod(k * dt_ns, 10**9)
        pub_clock.publish(c)
        m = state(seq=k)
        m.header.stamp = c.clock
        pub_state.publish(m)
        time.sleep(dt_ns * 1e-9 / 5)
    # wait (not a timing assertion) until the recorder has flushed what was sent: the stop drains
    # only what its queues already hold. n - 1: the last state, sent after the last /clock, may
    # still wait for a newer one (the recorder's sim-time hold), and the stop writes it
    deadline = time.monotonic() + 20
    while flushed_counts(bag / "simbag_0.mcap").get("/replay_sim/state", 0) < n - 1 and time.monotonic() < deadline:
        time.sleep(0.2)
    rec.signal(signal.SIGINT)
    assert rec.wait_exit(20) == 0, rec.output()

    follower = _rclpy_session.create_node(
        "replay_test_sim_bag_follower", parameter_overrides=[Parameter("use_sim_time", value=True)]
    )
    ros_node.executor.add_node(follower)
    seen = []  # (stamp ns, follower's clock at arrival ns)
    follower.create_subscription(
        state,
        "/replay_sim/state",
        lambda m: seen.append(
            (m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, follower.get_clock().now().nanoseconds)
        ),
        QOS,
    )
    try:
        proc = ros_proc(
            "tiltwing_tools",
            "replay",
            args=[
                str(bag),
                "--clock",
                "--topics",
                "/replay_sim/state",
                "--wait-for-subscribers",
                "20",
                "--delay",
                "1.0",
            ],
        )
        assert ros_node.spin_until(lambda: len(seen) == n, timeout_s=30), (len(seen), proc.output())
        assert [s for s, _ in seen] == [k * dt_ns for k in range(n)]
        # the replay sends /clock = the log time (here the stamp) just before each message; the
        # two topics may be taken in either order, so the follower is at the stamp or within one
        # 40 Hz period (25 ms) and the delivery behind it
        behind_ms = [(s - c) * 1e-6 for s, c in seen]
        assert abs(float(np.median(behind_ms))) <= 25.0, behind_ms
        assert all(0 <= c <= (n - 1) * dt_ns for _, c in seen)  # simulation time, not wall
        assert "40 Hz" in subprocess_help()
    finally:
        ros_node.executor.remove_node(follower)
        follower.destroy_node()


def subprocess_help() -> str:
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "bag", "play", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    ).stdout
