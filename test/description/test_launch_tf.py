"""`tiltwing launch` as a user runs it: the bag holds one TF tree rooted at map (every frame named
in the issue, AircraftState's frame_id among them), and the joint states, odom -> base_link and
the IMU agree with the recorded AircraftState of the same stamp."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from tiltwing_description.frames import position_enu, specific_force_flu_mps2

pytestmark = pytest.mark.ros

MISSION = Path(__file__).resolve().parents[1] / "graph" / "short_mission.yaml"
SIM_S = 16.0  # past the hover climb, into the forward acceleration: the wings tilt forward
EXACT = 1e-12  # the state publisher copies float64 values (sign changes, one product with g)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("launch_tf")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "tiltwing_tools.cli",
            "launch",
            "--mission",
            str(MISSION),
            "--duration",
            f"{SIM_S:g}",
            "--out",
            str(tmp / "run"),
            "--quiet",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        timeout=600,
        text=True,
    )
    assert out.returncode == 0, out.stdout[-4000:]
    from mcap_ros2.reader import read_ros2_messages

    got: dict[str, list] = {}
    topics = ["/fdm/state", "/tf", "/tf_static", "/joint_states", "/fdm/imu", "/robot_description"]
    for m in read_ros2_messages(str(tmp / "run" / "bag" / "bag_0.mcap"), topics=topics):
        got.setdefault(m.channel.topic, []).append(m.ros_msg)
    return tmp / "run" / "bag", got


def _key(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def test_one_tree_rooted_at_map_with_every_frame(run):
    bag, got = run
    parent = {}
    for topic in ("/tf_static", "/tf"):
        for msg in got[topic]:
            for t in msg.transforms:
                assert parent.setdefault(t.child_frame_id, t.header.frame_id) == t.header.frame_id, (
                    f"{t.child_frame_id} has two parents"
                )
    frames = set(parent) | set(parent.values())
    for f in frames:
        seen = [f]
        while seen[-1] != "map":
            assert seen[-1] in parent, f"{f} does not reach map: {' -> '.join(seen)}"
            seen.append(parent[seen[-1]])
            assert len(seen) < 20, seen
    assert {"map", "odom", "base_link", "map_ned", "base_link_frd", "front_wing", "rear_wing"} <= frames
    assert {f"prop_{i}" for i in range(1, 9)} <= frames
    assert parent["odom"] == "map" and parent["base_link"] == "odom" and parent["map_ned"] == "map"
    # AircraftState's frame is in the tree
    assert {s.header.frame_id for s in got["/fdm/state"]} == {"map_ned"}
    # the rosbag2 reader of rosbags opens the folder and finds the same TF topics
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts["/tf"] == len(got["/tf"]) and counts["/tf_static"] == 1 and counts["/robot_description"] == 1


def test_joint_states_odom_and_imu_follow_the_recorded_state(run):
    _, got = run
    states = {_key(s.header.stamp): s for s in got["/fdm/state"]}
    assert len(got["/joint_states"]) > 10
    tilts = []
    for js in got["/joint_states"]:
        s = states[_key(js.header.stamp)]
        a = s.actuators
        want = [*a.tilt_rad, *a.elevon_rad, a.airbrake_rad, a.airbrake_rad]
        assert list(js.position) == pytest.approx(want, abs=EXACT)
        tilts.append(a.tilt_rad[0])
    for msg in got["/tf"]:
        (t,) = [t for t in msg.transforms if t.child_frame_id == "base_link"]
        s = states[_key(t.header.stamp)]
        p = t.transform.translation
        want = position_enu((s.r_n_m.x, s.r_n_m.y, s.r_n_m.z))
        assert [p.x, p.y, p.z] == pytest.approx(want.tolist(), abs=EXACT)
    for imu in got["/fdm/imu"]:
        s = states[_key(imu.header.stamp)]
        f = imu.linear_acceleration
        assert [f.x, f.y, f.z] == pytest.approx(
            specific_force_flu_mps2((s.n_b.x, s.n_b.y, s.n_b.z)).tolist(), abs=EXACT
        )
    # the wings tilt: hover (near pi/2) on the ground, forward in the acceleration
    on_ground = [js for js in got["/joint_states"] if states[_key(js.header.stamp)].on_ground]
    assert on_ground and on_ground[0].position[0] > 1.3
    assert max(tilts) - min(tilts) > 0.05, (min(tilts), max(tilts))
