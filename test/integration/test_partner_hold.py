"""Lockstep rule 6 over DDS: a loop node subscribes its state only once it sees the partners of its
loop topics (``lockstep_partners``), or after ``lockstep_partner_timeout_s`` with a warning naming
the missing ones; a malformed entry stops the node with an error naming the parameter."""

import time

import pytest

pytestmark = pytest.mark.ros

PROBE_S = 2.0  # s: the held node is seen not subscribing for this long (discovery takes < 1 s here)
HOLD_S = 8.0  # s: the hold of the node whose partner never comes (the default, 30 s, is long for a test)


def _state_readers(ros_node) -> set[str]:
    return {i.node_name for i in ros_node.node.get_subscriptions_info_by_topic("/fdm/state")}


def test_a_loop_node_subscribes_its_state_once_its_partner_is_seen_or_after_the_hold(ros_proc, ros_node, params_dir):
    import rclpy

    from tiltwing_msgs.msg import Inceptor

    def start(name, partner):
        return ros_proc(
            "tiltwing_fcs",
            "command_filter",
            "-p",
            f"lockstep_partners:=['{partner}']",
            "-p",
            f"lockstep_partner_timeout_s:={HOLD_S}",
            params=[params_dir / "command_filter.yaml"],
            name=name,
        )

    t_start = time.monotonic()
    waits, never = start("filter_waits", "pilot/stick<active_stick"), start("filter_never", "pilot/stick<nobody")
    up = lambda: (
        {"filter_waits", "filter_never"}
        <= {i.node_name for i in ros_node.node.get_publishers_info_by_topic("/fcs/command")}
    )
    assert ros_node.spin_until(up, timeout_s=30), waits.output() + never.output()
    ros_node.spin_for(PROBE_S)
    assert not _state_readers(ros_node) & {"filter_waits", "filter_never"}, "subscribed before its partner"

    # a node named as the partner publishes /pilot/stick: the first filter subscribes its state
    stick = rclpy.create_node("active_stick")
    try:
        stick.create_publisher(Inceptor, "/pilot/stick", 10)
        assert ros_node.spin_until(lambda: "filter_waits" in _state_readers(ros_node), timeout_s=30), waits.output()
        # the other one waits for a node that never comes: it subscribes once its hold is over
        assert ros_node.spin_until(lambda: "filter_never" in _state_readers(ros_node), timeout_s=60), never.output()
        assert time.monotonic() - t_start >= HOLD_S  # not before its hold ran out
        assert "still not seen: pilot/stick<nobody" in never.output()
        assert "still not seen" not in waits.output()
    finally:
        stick.destroy_node()


def test_a_malformed_partner_entry_stops_the_node_naming_the_parameter(ros_proc, params_dir):
    proc = ros_proc(
        "tiltwing_fcs",
        "command_filter",
        "-p",
        "lockstep_partners:=['pilot/stick']",
        params=[params_dir / "command_filter.yaml"],
    )
    assert proc.wait_exit(30) == 2
    assert "lockstep_partners" in proc.output() and "'pilot/stick'" in proc.output()
