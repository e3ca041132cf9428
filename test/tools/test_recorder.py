"""The recorder executable against a live graph: zero loss at a high rate, decoded values equal in
two independent readers, a complete rosbag2 bag folder after SIGINT/SIGTERM (rosbags' rosbag2
Reader opens it through its metadata.yaml), a repairable one after SIGKILL, late topics
discovered, run metadata stored."""

from __future__ import annotations

import signal
import time

import pytest
import yaml
from msg_samples import fill, message_class
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tools_readers import first_difference, flushed_counts, plain, read_mcap_ros2, read_rosbags

from tiltwing_tools.bag_info import BagError, read_summary
from tiltwing_tools.bag_repair import repair

pytestmark = pytest.mark.ros

RATE_HZ = 200.0
TOPICS = {"/rec_test/state": "AircraftState", "/rec_test/command": "FcsCommand", "/rec_test/stick": "Inceptor"}
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


def start_recorder(ros_proc, path, *args):
    return ros_proc("tiltwing_tools", "recorder", args=["-o", str(path), *args])


def make_publishers(ros_node, recorder):
    pubs = {t: ros_node.node.create_publisher(message_class(f"tiltwing_msgs/{n}"), t, QOS) for t, n in TOPICS.items()}
    for t, p in pubs.items():
        assert ros_node.wait_for_subscribers(p, 1, timeout_s=20), (
            f"recorder never subscribed to {t}:\n{recorder.output()}"
        )
    return pubs


def publish_paced(pubs, msgs, rate_hz, until=None):
    """Publish msgs[topic][i] for every topic at tick i of a rate_hz grid (catching up after a
    stall, never dropping a slot); returns the monotonic send time of each tick."""
    n = len(next(iter(msgs.values())))
    t0 = time.monotonic()
    sent_at = []
    for i in range(n):
        delay = t0 + i / rate_hz - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        if until is not None and time.monotonic() >= until:
            break
        for t, p in pubs.items():
            p.publish(msgs[t][i])
        sent_at.append(time.monotonic())
    return sent_at


def test_no_loss_at_full_rate_and_values_equal_in_both_readers(ros_proc, ros_node, tmp_path):
    n = int(3.0 * RATE_HZ)  # 3 topics x 200 Hz x 3 s = 1800 messages
    msgs = {t: [fill(message_class(f"tiltwing_msgs/{name}")(), seed=i) for i in range(n)] for t, name in TOPICS.items()}
    bag = tmp_path / "rate"  # the bag folder; its file rate/rate_0.mcap
    rec = start_recorder(ros_proc, bag, "/rec_test/*")
    pubs = make_publishers(ros_node, rec)
    publish_paced(pubs, msgs, RATE_HZ)
    # wait (not a timing assertion) until the recorder has flushed what was published
    want = {t: n for t in TOPICS}
    deadline = time.monotonic() + 30
    while flushed_counts(bag / "rate_0.mcap") != want and time.monotonic() < deadline:
        time.sleep(0.2)
    rec.signal(signal.SIGINT)
    assert rec.wait_exit(20) == 0, rec.output()

    summary = read_summary(bag)  # complete and indexed
    assert {t.topic: t.count for t in summary.topics} == want, rec.output()
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "rate_0.mcap"]
    _check_metadata_file(bag, want)
    # rosbags through the folder's metadata.yaml, mcap-ros2-support from the MCAP file
    by_rosbags, by_mcap = read_rosbags(bag), read_mcap_ros2(bag / "rate_0.mcap")
    for t in TOPICS:
        sent = [plain(m) for m in msgs[t]]
        assert len(by_rosbags[t]) == len(by_mcap[t]) == n
        for i, ((_, got_rb), (log, pub, got_m)) in enumerate(zip(by_rosbags[t], by_mcap[t])):
            assert first_difference(sent[i], got_rb) is None, (t, i, first_difference(sent[i], got_rb))
            assert first_difference(sent[i], got_m) is None, (t, i, first_difference(sent[i], got_m))
            assert log >= pub > 0  # received (log time) after it was sent (publish time)


def _check_metadata_file(bag, counts: dict) -> None:
    """metadata.yaml in rosbag2's version-9 layout, agreeing with what rosbags' rosbag2 Reader
    (which reads only metadata.yaml for these) and the MCAP file's own summary say."""
    from rosbags.rosbag2 import Reader

    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert list(info) == [
        "version",
        "storage_identifier",
        "duration",
        "starting_time",
        "message_count",
        "topics_with_message_count",
        "compression_format",
        "compression_mode",
        "relative_file_paths",
        "files",
        "custom_data",
        "ros_distro",
    ]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap" and info["ros_distro"] == "jazzy"
    name = bag.name + "_0.mcap"
    assert info["relative_file_paths"] == [name]
    summary = read_summary(bag / name)
    assert info["starting_time"]["nanoseconds_since_epoch"] == summary.start_ns
    assert info["duration"]["nanoseconds"] == summary.end_ns - summary.start_ns
    assert info["files"] == [
        {
            "path": name,
            "starting_time": info["starting_time"],
            "duration": info["duration"],
            "message_count": summary.message_count,
        }
    ]
    recorded = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    for topic, n in counts.items():
        meta = recorded[topic]["topic_metadata"]
        assert recorded[topic]["message_count"] == n
        assert meta["serialization_format"] == "cdr" and meta["type_description_hash"].startswith("RIHS01_")
        assert meta["offered_qos_profiles"][0]["reliability"] == "reliable"  # a YAML list in v9
    with Reader(bag) as reader:
        assert reader.message_count == info["message_count"] == summary.message_count
        assert {c.topic: c.msgcount for c in reader.connections if c.topic in counts} == counts
        assert reader.start_time == summary.start_ns and reader.end_time == summary.end_ns + 1


def test_sigkill_leaves_a_file_repair_recovers_all_but_the_last_fraction_of_a_second(ros_proc, ros_node, tmp_path):
    n = int(4.0 * RATE_HZ)
    msgs = {t: [message_class(f"tiltwing_msgs/{name}")() for _ in range(n)] for t, name in TOPICS.items()}
    for t in TOPICS:
        for i, m in enumerate(msgs[t]):
            m.header.frame_id = str(i)
    bag = tmp_path / "killed"
    rec = start_recorder(ros_proc, bag, "/rec_test/*")
    pubs = make_publishers(ros_node, rec)
    kill_at = time.monotonic() + 2.0
    sent_at = []

    import threading

    def killer():
        time.sleep(max(0.0, kill_at - time.monotonic()))
        rec.signal(signal.SIGKILL)

    threading.Thread(target=killer, daemon=True).start()
    sent_at = publish_paced(pubs, msgs, RATE_HZ, until=kill_at + 0.5)
    rec.proc.wait(timeout=10)
    assert rec.proc.returncode == -signal.SIGKILL

    assert not (bag / "metadata.yaml").exists()  # written only when the recording ends
    with pytest.raises(BagError, match="repair"):
        read_summary(bag)
    res = repair(bag, tmp_path / "repaired")
    assert res.output == str(tmp_path / "repaired") and res.mcap == str(tmp_path / "repaired" / "repaired_0.mcap")
    # Stated tolerance: the recorder flushes every 0.2 s; every message sent more than 0.75 s
    # before the kill (flush period + delivery + one machine stall) must be recovered.
    must = sum(1 for s in sent_at if s < kill_at - 0.75)
    got = read_mcap_ros2(res.mcap)
    for t in TOPICS:
        frames = [m["header"]["frame_id"] for _, _, m in got[t]]
        assert frames == [str(i) for i in range(len(frames))], t  # an unbroken prefix
        assert len(frames) >= must, (t, len(frames), must)
        assert len(frames) == res.counts[t]
    assert len(read_rosbags(tmp_path / "repaired")["/rec_test/state"]) == res.counts["/rec_test/state"]
    _check_metadata_file(tmp_path / "repaired", res.counts)


def test_sigterm_finishes_file_with_late_topics_and_run_metadata(ros_proc, ros_node, tmp_path):
    files = [tmp_path / "aircraft.yaml", tmp_path / "pilot.yaml"]
    files[0].write_text("fdm:\n  ros__parameters:\n    mass_kg: 750.0\n")
    files[1].write_text("pilot:\n  ros__parameters:\n    rate_hz: 100.0\n")
    bag = tmp_path / "run"
    bag.mkdir()
    rec = ros_proc("tiltwing_tools", "recorder", args=["-o", str(bag) + "/", "--params-files", *map(str, files)])
    assert rec.wait_output("writing", 20), rec.output()
    time.sleep(1.5)  # the topic below appears only after the recorder has started
    cls = message_class("tiltwing_msgs/Inceptor")
    pub = ros_node.node.create_publisher(cls, "/rec_test/late", QOS)
    assert ros_node.wait_for_subscribers(pub, 1, timeout_s=20), rec.output()
    for i in range(50):
        pub.publish(cls(dx=i / 100.0))
        time.sleep(0.005)
    deadline = time.monotonic() + 20
    while flushed_counts(bag / "run_0.mcap").get("/rec_test/late", 0) < 50 and time.monotonic() < deadline:
        time.sleep(0.2)
    rec.signal(signal.SIGTERM)
    assert rec.wait_exit(20) == 0, rec.output()
    summary = read_summary(bag)  # the folder "run" given as "run/": run/run_0.mcap
    late = [t for t in summary.topics if t.topic == "/rec_test/late"]
    assert late and late[0].count == 50 and late[0].type_name == "tiltwing_msgs/msg/Inceptor"
    assert late[0].metadata["topic_type_hash"].startswith("RIHS01_")
    qos = yaml.safe_load(late[0].metadata["offered_qos_profiles"])
    # what discovery tells about the publisher (DDS does not transmit its history depth)
    assert qos[0]["reliability"] == "reliable" and qos[0]["durability"] == "volatile"
    stored = summary.metadata["tiltwing_params"]
    assert {k.rsplit("/", 1)[-1]: v for k, v in stored.items()} == {f.name: f.read_text() for f in files}
    assert "tiltwing_tools" in summary.metadata["tiltwing_version"]
    assert [m["dx"] for _, _, m in read_mcap_ros2(bag / "run_0.mcap")["/rec_test/late"]] == [
        i / 100.0 for i in range(50)
    ]


def test_use_sim_time_logs_each_message_at_the_clock_sent_before_it(ros_proc, ros_node, tmp_path):
    """--use-sim-time: a graph that sends /clock t_k and then a message stamped t_k (the fdm's
    order) gives a bag whose log times are the stamps, whatever the recorder's receive order;
    what was sent before the first /clock (latched topics at start-up) is logged at the first
    /clock's time."""
    from rosgraph_msgs.msg import Clock

    bag = tmp_path / "sim"
    rec = ros_proc(
        "tiltwing_tools", "recorder", args=["-o", str(bag), "--use-sim-time", "--topics", "/clock", "/rec_sim/state"]
    )
    state_cls = message_class("tiltwing_msgs/AircraftState")
    pub_clock = ros_node.node.create_publisher(Clock, "/clock", QOS)
    pub_state = ros_node.node.create_publisher(state_cls, "/rec_sim/state", QOS)
    # /clock has two recorder subscriptions: its time source and its recording
    assert ros_node.wait_for_subscribers(pub_clock, 2, timeout_s=20), rec.output()
    assert ros_node.wait_for_subscribers(pub_state, 1, timeout_s=20), rec.output()
    t0_ns, n = 500 * 10**9, 200
    pub_state.publish(state_cls(seq=999_999))  # before any /clock: at the first /clock's time
    time.sleep(0.05)
    for k in range(n):
        t = t0_ns + k * 10_000_000
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = divmod(t, 10**9)
        pub_clock.publish(clock)
        m = state_cls(seq=k)
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(t, 10**9)
        pub_state.publish(m)
        time.sleep(0.002)
    deadline = time.monotonic() + 20
    while flushed_counts(bag / "sim_0.mcap").get("/rec_sim/state", 0) < n - 1 and time.monotonic() < deadline:
        time.sleep(0.2)
    rec.signal(signal.SIGINT)
    assert rec.wait_exit(20) == 0, rec.output()
    got = read_mcap_ros2(bag / "sim_0.mcap")
    states = got["/rec_sim/state"]
    assert [m["seq"] for _, _, m in states] == [999_999, *range(n)], rec.output()
    assert states[0][0] == t0_ns  # logged at the first /clock
    stamp = lambda m: m["header"]["stamp"]["sec"] * 10**9 + m["header"]["stamp"]["nanosec"]  # noqa: E731
    assert [log for log, _, _ in states[1:]] == [stamp(m) for _, _, m in states[1:]]
    clocks = got["/clock"]
    assert [log for log, _, _ in clocks] == [m["clock"]["sec"] * 10**9 + m["clock"]["nanosec"] for _, _, m in clocks]
    assert "not recorded" not in rec.output()
    summary = read_summary(bag)
    assert summary.start_ns == t0_ns and summary.end_ns == t0_ns + (n - 1) * 10_000_000
