"""The state publisher over DDS: states in on /fdm/state, a recorder process writing a rosbag2
bag, and the bag read back by rosbags (through metadata.yaml) and by mcap-ros2-support. The TF
tree, the URDF on robot_description, joint_states and fdm/imu carry the values the state implies
(hand-derived below)."""

from __future__ import annotations

import math
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

pytestmark = pytest.mark.ros

N_STATES = 20
TILT, ELEVON, AIRBRAKE = (0.4, 0.5), (0.1, -0.1, 0.2, -0.2), 0.3
R_N = (10.0, 20.0, -30.0)  # 10 m north, 20 m east, 30 m up
OMEGA_B = (0.1, 0.2, 0.3)
TOPICS = ["/tf", "/tf_static", "/robot_description", "/joint_states", "/fdm/imu"]
# the type hash of upstream tf2_msgs/msg/TFMessage (Jazzy), as `ros2 topic info -v /tf` reports it
# for robot_state_publisher and rosidl computes it from the definition
TF_HASH = "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087"
TOL = 1e-9  # values pass through CDR as float64 and a few products of sines: round-off only


def _state(k: int):
    from tiltwing_msgs.msg import AircraftState

    s = AircraftState()
    ns = 10_000_000 * (k + 1)
    s.header.stamp.sec, s.header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
    s.header.frame_id = "map_ned"
    s.seq = k
    s.r_n_m.x, s.r_n_m.y, s.r_n_m.z = R_N
    s.euler_rad.z = math.pi / 2  # level, heading east: ENU yaw 0, base_link x along map x
    s.omega_b_radps.x, s.omega_b_radps.y, s.omega_b_radps.z = OMEGA_B
    s.n_b.z = -1.0  # hover (eq:loadfactor)
    s.actuators.tilt_rad, s.actuators.elevon_rad, s.actuators.airbrake_rad = list(TILT), list(ELEVON), AIRBRAKE
    return s


def _frames(tf_msg) -> dict:
    return {(t["header"]["frame_id"], t["child_frame_id"]): t for t in tf_msg["transforms"]}


def plain(v):
    """A message of rosbags (dataclass) or mcap_ros2 (slots) as nested dicts/lists."""
    import dataclasses

    import numpy as np

    if dataclasses.is_dataclass(v):
        return {
            f.name: plain(getattr(v, f.name))
            for f in dataclasses.fields(v)
            if not f.name.startswith("__") and not f.name.isupper()
        }
    if hasattr(v, "__slots__") and hasattr(v, "__dict__"):
        return {k: plain(getattr(v, k)) for k in v.__slots__}
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    return v


@pytest.fixture(scope="module")
def bag(tmp_path_factory, _rclpy_session):
    """Record what the state publisher makes of N_STATES states; the finished bag folder."""
    import os

    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from tiltwing_msgs.msg import AircraftState
    from tiltwing_tools.processes import ManagedProcess, NodeSpec

    tmp = tmp_path_factory.mktemp("tf")
    out = tmp / "bag"
    env = dict(os.environ)
    # the recorder subscribes /fdm/state only once each of TOPICS has a publisher matched to it
    # (its hold, lockstep rule 6): the states are sent after that, so no message of the first
    # states is lost to discovery between the state publisher and the recorder
    hold = ["-p", "hold_topic:=/fdm/state", "-p", "hold_until:=[" + ",".join(f"'{t}'" for t in TOPICS) + "]"]
    rec = ManagedProcess(
        NodeSpec("recorder", "tiltwing_tools", "recorder", args=["-o", str(out), *TOPICS, "/fdm/state"], ros_args=hold),
        tmp / "recorder.log",
        env=env,
    )
    sp = ManagedProcess(
        NodeSpec("state_publisher", "tiltwing_description", "state_publisher", ros_args=["-p", "publish_rate_hz:=0.0"]),
        tmp / "state_publisher.log",
        env=env,
    )
    logs = lambda: f"recorder:\n{rec.tail(40)}\nstate_publisher:\n{sp.tail(40)}"  # noqa: E731
    node = _rclpy_session.create_node(f"test_tf_source_{os.getpid()}")
    ex = SingleThreadedExecutor()
    ex.add_node(node)

    def spin_until(pred, timeout_s):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end and not pred():
            ex.spin_once(timeout_sec=0.05)
        return pred()

    try:
        pub = node.create_publisher(
            AircraftState, "/fdm/state", QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        )

        def listens(name: str, topic: str) -> bool:
            return any(i.node_name == name for i in node.get_subscriptions_info_by_topic(topic))

        def ready() -> bool:  # both subscribe the states, the recorder only once its hold is over
            return (
                pub.get_subscription_count() >= 2
                and listens("recorder", "/fdm/state")
                and listens("state_publisher", "/fdm/state")
            )

        assert spin_until(ready, 60.0), logs()
        for k in range(N_STATES):
            pub.publish(_state(k))
            ex.spin_once(timeout_sec=0.02)
        # every state's messages reached the recorder's file: its flushes come every 0.2 s
        spin_until(lambda: False, 1.5)
        assert rec.stop(grace_s=10.0) in (0, -2, 130), logs()
    finally:
        for p in (sp, rec):
            p.stop()
        ex.remove_node(node)
        node.destroy_node()
        ex.shutdown()
    assert (out / "metadata.yaml").is_file(), logs()
    return out


@pytest.fixture(scope="module")
def by_rosbags(bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    got: dict[str, list] = {}
    with AnyReader([Path(bag)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for con, _, raw in reader.messages():
            got.setdefault(con.topic, []).append(plain(reader.deserialize(raw, con.msgtype)))
    return got


@pytest.fixture(scope="module")
def by_mcap_ros2(bag):
    from mcap_ros2.reader import read_ros2_messages

    got: dict[str, list] = {}
    for m in read_ros2_messages(str(next(Path(bag).glob("*.mcap")))):
        got.setdefault(m.channel.topic, []).append(plain(m.ros_msg))
    return got


def test_every_topic_is_in_the_bag_with_the_upstream_tf_type_hash(bag, by_rosbags):
    assert set(by_rosbags) == {*TOPICS, "/fdm/state"}  # the states too: the recorder's hold topic
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in meta["topics_with_message_count"]}
    assert topics["/tf"]["type"] == "tf2_msgs/msg/TFMessage"
    assert topics["/tf"]["type_description_hash"] == TF_HASH == topics["/tf_static"]["type_description_hash"]
    # latched as robot_state_publisher latches them: a viewer started later still gets them
    for name in ("/tf_static", "/robot_description"):
        assert [q["durability"] for q in topics[name]["offered_qos_profiles"]] == ["transient_local"], name
    assert [q["durability"] for q in topics["/tf"]["offered_qos_profiles"]] == ["volatile"]
    from rosbags.typesys import Stores, get_typestore

    assert get_typestore(Stores.ROS2_JAZZY).hash_rihs01("tf2_msgs/msg/TFMessage") == TF_HASH


@pytest.mark.parametrize("reader", ["by_rosbags", "by_mcap_ros2"])
def test_static_frames_world_ned_and_body_frd(reader, request):
    got = request.getfixturevalue(reader)
    assert len(got["/tf_static"]) == 1  # latched once
    f = _frames(got["/tf_static"][0])
    s = math.sqrt(0.5)
    assert f[("map", "odom")]["transform"]["rotation"] == pytest.approx({"x": 0, "y": 0, "z": 0, "w": 1.0})
    assert f[("map", "map_ned")]["transform"]["rotation"] == pytest.approx({"x": s, "y": s, "z": 0, "w": 0}, abs=TOL)
    assert f[("base_link", "base_link_frd")]["transform"]["rotation"] == pytest.approx(
        {"x": 1.0, "y": 0, "z": 0, "w": 0}, abs=1e-12
    )  # rpy (pi, 0, 0): cos(pi/2) ~ 6e-17
    assert ("front_wing", "prop_1") in f and ("rear_wing", "prop_8") in f


@pytest.mark.parametrize("reader", ["by_rosbags", "by_mcap_ros2"])
def test_odom_to_base_link_and_the_tilting_wing(reader, request):
    got = request.getfixturevalue(reader)
    assert len(got["/tf"]) == N_STATES  # publish_rate_hz 0: one per state
    for k, msg in enumerate(got["/tf"]):
        f = _frames(msg)
        t = f[("odom", "base_link")]
        assert t["header"]["stamp"] == {"sec": 0, "nanosec": 10_000_000 * (k + 1)}
        # ENU: east 20, north 10, up 30; heading east and level: no rotation
        assert t["transform"]["translation"] == pytest.approx({"x": 20.0, "y": 10.0, "z": 30.0}, abs=TOL)
        assert t["transform"]["rotation"] == pytest.approx({"x": 0, "y": 0, "z": 0, "w": 1.0}, abs=TOL)
        # the front wing tilted by 0.4 rad: a rotation about base_link -y (leading edge up)
        rot = f[("base_link", "front_wing")]["transform"]["rotation"]
        assert rot == pytest.approx({"x": 0, "y": -math.sin(0.2), "z": 0, "w": math.cos(0.2)}, abs=TOL)
        assert ("rear_wing", "elevon_4_surface") in f and ("base_link", "airbrake_panel_left") in f


def test_joint_states_match_the_urdf_joints_and_the_actuators(by_rosbags):
    (desc,) = by_rosbags["/robot_description"]
    root = ET.fromstring(desc["data"])
    moving = {j.get("name") for j in root.findall("joint") if j.get("type") != "fixed"}
    assert len(by_rosbags["/joint_states"]) == N_STATES
    for js in by_rosbags["/joint_states"]:
        assert set(js["name"]) == moving and len(js["name"]) == len(moving)
        pos = dict(zip(js["name"], js["position"]))
        assert [pos["front_wing_tilt"], pos["rear_wing_tilt"]] == pytest.approx(list(TILT), abs=TOL)
        assert [pos[f"elevon_{i}"] for i in range(1, 5)] == pytest.approx(list(ELEVON), abs=TOL)
        assert pos["airbrake_left"] == pos["airbrake_right"] == pytest.approx(AIRBRAKE, abs=TOL)


def test_imu_in_hover_reads_plus_g_up_and_rates_in_flu(by_mcap_ros2):
    assert len(by_mcap_ros2["/fdm/imu"]) == N_STATES
    imu = by_mcap_ros2["/fdm/imu"][-1]
    assert imu["header"]["frame_id"] == "base_link"
    assert imu["linear_acceleration"] == pytest.approx({"x": 0, "y": 0, "z": 9.81}, abs=TOL)
    p, q, r = OMEGA_B
    assert imu["angular_velocity"] == pytest.approx({"x": p, "y": -q, "z": -r}, abs=TOL)
    assert imu["orientation"] == pytest.approx({"x": 0, "y": 0, "z": 0, "w": 1.0}, abs=TOL)
