"""DrainingExecutor (tiltwing_common.drain): every queued message per wake-up, in receive order,
with message info for two-argument callbacks; timers run; executor choice honours the override."""

from __future__ import annotations

import time

import pytest

from tiltwing_common.ros import executor_kind

pytestmark = pytest.mark.ros


def test_env_override_never_gives_a_drain_node_the_events_executor(monkeypatch):
    monkeypatch.setenv("TILTWING_EXECUTOR", "events")
    assert executor_kind("drain") == "drain"  # its callbacks take (msg, info)
    assert executor_kind("events") == "events"
    monkeypatch.setenv("TILTWING_EXECUTOR", "single")
    assert executor_kind("drain") == "single"
    monkeypatch.delenv("TILTWING_EXECUTOR")
    assert executor_kind("drain") == "drain"


def test_one_wake_up_takes_every_queued_message_in_receive_order(ros_node):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import Float64, Int32

    from tiltwing_common.drain import DrainingExecutor

    node = ros_node.node
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    pub_a = node.create_publisher(Int32, "/drain_test/a", qos)
    pub_b = node.create_publisher(Float64, "/drain_test/b", qos)
    got = []
    other = node.context  # the sink node lives on the same context, spun only by the drainer
    sink = __import__("rclpy").create_node(f"drain_sink_{id(got)}", context=other, start_parameter_services=False)
    try:
        sink.create_subscription(Int32, "/drain_test/a", lambda m, info: got.append(("a", m, info)), qos, raw=True)
        sink.create_subscription(Float64, "/drain_test/b", lambda m, info: got.append(("b", m, info)), qos, raw=True)
        only_msg = []
        sink.create_subscription(Int32, "/drain_test/a", only_msg.append, qos)  # message only, decoded
        ticks = []
        sink.create_timer(0.01, lambda: ticks.append(time.monotonic()))
        ex = DrainingExecutor(context=other)
        ex.add_node(sink)
        assert ros_node.spin_until(lambda: pub_a.get_subscription_count() == 2 and pub_b.get_subscription_count())
        for i in range(20):  # interleaved: a0 b0 a1 b1 ...
            pub_a.publish(Int32(data=i))
            pub_b.publish(Float64(data=float(i)))
        time.sleep(0.3)  # all queued before the first wake-up
        ex.spin_once(timeout_sec=1.0)
        assert len(got) == 40 and len(only_msg) == 20, f"one wake-up took {len(got)} + {len(only_msg)} of 60"
        stamps = [info["received_timestamp"] for _, _, info in got]
        assert stamps == sorted(stamps), "not handed over in receive order"
        assert all(info["source_timestamp"] <= info["received_timestamp"] for _, _, info in got)
        a_vals = [deserialize_message(m, Int32).data for t, m, _ in got if t == "a"]
        b_vals = [deserialize_message(m, Float64).data for t, m, _ in got if t == "b"]
        assert a_vals == list(range(20)) and b_vals == [float(i) for i in range(20)]
        assert [m.data for m in only_msg] == list(range(20))
        for i in range(5):
            pub_a.publish(Int32(data=100 + i))
        time.sleep(0.3)
        assert ex.drain_pending() == 10  # 5 raw with info + 5 decoded, no waiting
        assert ex.drain_pending() == 0 and [m.data for m in only_msg[-5:]] == list(range(100, 105))
        end = time.monotonic() + 1.0
        while not ticks and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        assert ticks, "the 10 ms timer never ran"
    finally:
        sink.destroy_node()


def test_min_wake_period_batches_paced_messages_and_loses_none(ros_node):
    """Messages paced every 2 ms, drained with a 40 ms shortest wake-up period: every message is
    handed over, in order, in at most one wake-up per period (plus the first and the last)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import Int32

    from tiltwing_common.drain import DrainingExecutor

    node, period_s, n = ros_node.node, 0.04, 150
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(Int32, "/drain_test/paced", qos)
    sink = __import__("rclpy").create_node(
        f"drain_paced_{id(qos)}", context=node.context, start_parameter_services=False
    )
    got, wakes = [], []
    try:
        sink.create_subscription(Int32, "/drain_test/paced", lambda m, info: got.append(m), qos, raw=True)
        ex = DrainingExecutor(context=node.context, min_wake_period_s=period_s)
        ex.add_node(sink)
        assert ros_node.spin_until(lambda: pub.get_subscription_count() == 1)
        t0 = time.monotonic()
        for i in range(n):
            pub.publish(Int32(data=i))
            end = time.monotonic() + 0.002
            while time.monotonic() < end:
                if ex.spin_once(timeout_sec=0.0):
                    wakes.append(time.monotonic())
        span_s = time.monotonic() - t0
        deadline = time.monotonic() + 5.0
        while len(got) < n and time.monotonic() < deadline:
            if ex.spin_once(timeout_sec=0.1):
                wakes.append(time.monotonic())
        assert [deserialize_message(m, Int32).data for m in got] == list(range(n))
        assert len(wakes) <= span_s / period_s + 2, f"{len(wakes)} wake-ups in {span_s:.2f} s"
    finally:
        sink.destroy_node()
