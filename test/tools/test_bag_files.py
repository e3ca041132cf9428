"""MCAP files and rosbag2 bag folders written by tiltwing_tools.mcap_writer, read back by
independent readers (rosbags, its rosbag2 Reader through metadata.yaml, mcap-ros2-support);
truncation, repair and corrupt-file handling. No ROS graph needed."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import yaml
from msg_samples import TILTWING_TYPES, fill, message_class
from rclpy.serialization import serialize_message
from tools_readers import first_difference, plain, read_mcap_ros2, read_rosbags, rosbags_typestore

from tiltwing_tools.bag_info import BagError, read_summary
from tiltwing_tools.bag_repair import repair
from tiltwing_tools.mcap_writer import BagWriter
from tiltwing_tools.msg_definitions import SEPARATOR, full_definition, msg_text

QOS = [
    {
        "history": "keep_last",
        "depth": 10,
        "reliability": "reliable",
        "durability": "volatile",
        "deadline": {"sec": 0, "nsec": 0},
        "lifespan": {"sec": 0, "nsec": 0},
        "liveliness": "automatic",
        "liveliness_lease_duration": {"sec": 0, "nsec": 0},
        "avoid_ros_namespace_conventions": False,
    }
]


def test_full_definition_is_own_text_then_each_dependency_once_depth_first_sorted():
    text = full_definition("tiltwing_msgs/msg/AircraftState")
    parts = text.split("\n" + SEPARATOR + "\nMSG: ")
    assert parts[0] == msg_text("tiltwing_msgs/msg/AircraftState")
    names = [p.split("\n", 1)[0] for p in parts[1:]]
    # AircraftState uses Point, Vector3, Header (-> builtin_interfaces/Time) and ActuatorState
    # (whose Header is already listed): sorted per level, each dependency followed by its own.
    assert names == [
        "geometry_msgs/Point",
        "geometry_msgs/Vector3",
        "std_msgs/Header",
        "builtin_interfaces/Time",
        "tiltwing_msgs/ActuatorState",
    ]
    for p in parts[1:]:
        name, body = p.split("\n", 1)
        assert body == msg_text(name)


def _write_samples(path, n_per_type=3, folder=False, type_hash=lambda type_name: "RIHS01_" + "0" * 64):
    """Every tiltwing_msgs type on its own topic, filled with distinct values; returns what was
    written as {topic: [(log_ns, publish_ns, plain)]}. ``folder``: ``path`` names a bag folder."""
    written = {}
    with BagWriter.folder(path) if folder else BagWriter(path) as w:
        for k, name in enumerate(TILTWING_TYPES):
            topic = f"/samples/{name.lower()}"
            cid = w.add_topic(topic, f"tiltwing_msgs/msg/{name}", QOS, type_hash(f"tiltwing_msgs/msg/{name}"))
            for i in range(n_per_type):
                msg = fill(message_class(f"tiltwing_msgs/{name}")(), seed=10 * k + i)
                log = 1_700_000_000_000_000_000 + 1_000_000 * (k * n_per_type + i)
                w.write(cid, serialize_message(msg), log, log - 1234)
                written.setdefault(topic, []).append((log, log - 1234, plain(msg)))
    return written


def test_every_tiltwing_type_decodes_equal_in_rosbags_and_mcap_ros2(tmp_path):
    path = tmp_path / "samples.mcap"
    written = _write_samples(path)
    by_rosbags = read_rosbags(path)
    by_mcap = read_mcap_ros2(path)
    assert set(by_rosbags) == set(written) == set(by_mcap)
    for topic, msgs in written.items():
        assert [t for t, _ in by_rosbags[topic]] == [t for t, _, _ in msgs]
        assert [(t, p) for t, p, _ in by_mcap[topic]] == [(t, p) for t, p, _ in msgs]
        for (_, _, want), (_, got_rb), (_, _, got_m) in zip(msgs, by_rosbags[topic], by_mcap[topic]):
            assert first_difference(want, got_rb) is None, (topic, first_difference(want, got_rb))
            assert first_difference(want, got_m) is None, (topic, first_difference(want, got_m))


def test_bag_folder_is_what_rosbag2_readers_open(tmp_path):
    """A bag folder: rosbags' rosbag2 Reader (which goes by metadata.yaml alone for the file list,
    counts and times) decodes every message as written; mcap-ros2-support reads the file."""
    from rosbags.rosbag2 import Reader

    bag = tmp_path / "samples"
    # rosbags checks the type hashes of a folder's metadata.yaml against the definitions
    hashes = rosbags_typestore().hash_rihs01
    written = _write_samples(bag, folder=True, type_hash=hashes)
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "samples_0.mcap"]
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    logs = sorted(t for msgs in written.values() for t, _, _ in msgs)
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["relative_file_paths"] == ["samples_0.mcap"]
    assert info["starting_time"] == {"nanoseconds_since_epoch": logs[0]}
    assert info["duration"] == {"nanoseconds": logs[-1] - logs[0]}
    assert info["files"] == [
        {
            "path": "samples_0.mcap",
            "starting_time": info["starting_time"],
            "duration": info["duration"],
            "message_count": len(logs),
        }
    ]
    assert (info["compression_format"], info["compression_mode"], info["custom_data"]) == ("", "", {})
    for t in info["topics_with_message_count"]:
        assert t["topic_metadata"]["offered_qos_profiles"] == QOS  # a YAML list in v9
        assert t["topic_metadata"]["type_description_hash"] == hashes(t["topic_metadata"]["type"])
    with Reader(bag) as reader:
        assert reader.message_count == len(logs)
        assert (reader.start_time, reader.end_time) == (logs[0], logs[-1] + 1)
        assert {c.topic: c.msgcount for c in reader.connections} == {k: len(v) for k, v in written.items()}
        assert {c.topic: c.ext.offered_qos_profiles[0].depth for c in reader.connections} == {
            k: QOS[0]["depth"] for k in written
        }
    by_rosbags, by_mcap = read_rosbags(bag), read_mcap_ros2(bag / "samples_0.mcap")
    for topic, msgs in written.items():
        for (_, _, want), (_, got_rb), (_, _, got_m) in zip(msgs, by_rosbags[topic], by_mcap[topic]):
            assert first_difference(want, got_rb) is None, (topic, first_difference(want, got_rb))
            assert first_difference(want, got_m) is None, (topic, first_difference(want, got_m))
    with pytest.raises(FileExistsError):
        BagWriter.folder(bag)  # a recording is never replaced


def test_layout_and_metadata_are_rosbag2s(tmp_path):
    from mcap.reader import make_reader

    path = tmp_path / "layout.mcap"
    written = _write_samples(path, n_per_type=2)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    ch = next(c for c in summary.channels.values() if c.topic == "/samples/aircraftstate")
    assert yaml.safe_load(ch.metadata["offered_qos_profiles"]) == QOS
    assert ch.metadata["topic_type_hash"].startswith("RIHS01_")
    info = yaml.safe_load(meta["rosbag2"]["serialized_metadata"])["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap"
    assert info["message_count"] == sum(len(v) for v in written.values())
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert counts == {k: len(v) for k, v in written.items()}
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}


def _flushed_batches(path, batches=3, per_batch=10):
    """Write ``batches`` flushed batches of Inceptor messages; returns file size after each flush."""
    sizes = []
    w = BagWriter(path, flush_period_s=1e9)
    cid = w.add_topic("/pilot/stick", "tiltwing_msgs/msg/Inceptor", QOS)
    cls = message_class("tiltwing_msgs/Inceptor")
    for b in range(batches):
        for i in range(per_batch):
            msg = cls(dx=0.01 * (b * per_batch + i))
            w.write(cid, serialize_message(msg), 10**18 + 10**7 * (b * per_batch + i))
        w.flush()
        sizes.append(os.path.getsize(path))
    return w, sizes


def test_truncated_file_is_rejected_and_repair_recovers_every_flushed_message(tmp_path):
    path = tmp_path / "cut.mcap"
    w, sizes = _flushed_batches(path)  # never closed: like a recorder killed with SIGKILL
    with open(path, "rb") as fh:
        data = fh.read()
    cut = tmp_path / "cut_in_third_chunk.mcap"
    cut.write_bytes(data[: sizes[1] + (sizes[2] - sizes[1]) // 2])
    for bad in (path, cut):
        with pytest.raises(BagError, match="repair"):
            read_summary(bad)
    res = repair(cut, tmp_path / "fixed")
    assert res.messages == 20 and not res.complete
    assert res.mcap == str(tmp_path / "fixed" / "fixed_0.mcap")
    got = read_mcap_ros2(res.mcap)["/pilot/stick"]
    assert [m["dx"] for _, _, m in got] == [pytest.approx(0.01 * i, abs=0) for i in range(20)]
    assert [m["dx"] for _, m in read_rosbags(tmp_path / "fixed")["/pilot/stick"]] == [
        m["dx"] for _, _, m in got
    ]  # the folder, through its metadata.yaml
    assert read_summary(tmp_path / "fixed").message_count == 20
    # the metadata (file and record) describe the copy, not the source
    info = yaml.safe_load((tmp_path / "fixed" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["relative_file_paths"] == ["fixed_0.mcap"] and info["message_count"] == 20
    rec = yaml.safe_load(read_summary(res.mcap).metadata["rosbag2"]["serialized_metadata"])
    assert rec["rosbag2_bagfile_information"] == info
    res_full = repair(path, tmp_path / "fixed_all")
    assert res_full.messages == 30
    w._fh.close()


def test_bad_files_give_one_line_errors_without_traceback(tmp_path):
    good = tmp_path / "good.mcap"
    _write_samples(good, n_per_type=1)
    data = good.read_bytes()
    from mcap.reader import make_reader

    with open(good, "rb") as fh:
        chunk = make_reader(fh).get_summary().chunk_indexes[0]
    mid = chunk.chunk_start_offset + chunk.chunk_length // 2
    cases = {
        "empty.mcap": b"",
        "text.mcap": b"this is not an mcap file\n" * 20,
        "truncated.mcap": data[: len(data) // 2],
        "garbled.mcap": data[:mid] + bytes(64) + data[mid + 64 :],  # summary intact, chunk not
    }
    for name, content in cases.items():
        p = tmp_path / name
        p.write_bytes(content)
        cmds = [["play", str(p)]] + ([["info", str(p)]] if name != "garbled.mcap" else [])
        for cmd in cmds:
            res = subprocess.run(
                [sys.executable, "-m", "tiltwing_tools.cli", "bag", *cmd], capture_output=True, text=True, timeout=60
            )
            assert res.returncode != 0, (name, cmd, res.stdout)
            assert "Traceback" not in res.stderr, (name, cmd, res.stderr)
            lines = res.stderr.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("error:"), (name, cmd, res.stderr)
    missing = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "bag", "info", str(tmp_path / "nope.mcap")],
        capture_output=True,
        text=True,
    )
    assert missing.returncode == 1 and "cannot open" in missing.stderr
