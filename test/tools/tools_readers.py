"""Independent readers for the bags the tools write: ``rosbags`` (with the tiltwing_msgs types
registered from their installed .msg text) and ``mcap-ros2-support`` (decoding from the schema the
bag carries). Both yield plain nested dicts/lists so that values compare across libraries."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import numpy as np
from msg_samples import first_difference  # noqa: F401 - re-exported: one comparison for all tests


def plain(v):
    """A message from rclpy, rosbags or mcap_ros2 as nested dicts/lists of Python scalars."""
    if hasattr(v, "get_fields_and_field_types"):  # rclpy
        return {f: plain(getattr(v, f)) for f in v.get_fields_and_field_types()}
    if dataclasses.is_dataclass(v):  # rosbags
        return {
            f.name: plain(getattr(v, f.name))
            for f in dataclasses.fields(v)
            if not f.name.startswith("__") and not f.name.isupper()
        }  # constants
    if hasattr(v, "__slots__") and hasattr(v, "__dict__"):  # mcap_ros2 (SimpleNamespace + slots)
        return {s: plain(getattr(v, s)) for s in v.__slots__}
    if isinstance(v, (bytes, bytearray)):
        return list(v)
    if isinstance(v, np.ndarray):
        return [plain(x) for x in v.tolist()]
    if isinstance(v, (list, tuple)) or type(v).__name__ == "array":
        return [plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def rosbags_typestore():
    """Jazzy's standard types plus every tiltwing_msgs type, parsed from its own .msg file."""
    from ament_index_python.packages import get_package_share_directory
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    msg_dir = Path(get_package_share_directory("tiltwing_msgs")) / "msg"
    types = {}
    for f in sorted(msg_dir.glob("*.msg")):
        types.update(get_types_from_msg(f.read_text(), f"tiltwing_msgs/msg/{f.stem}"))
    store.register(types)
    return store


def read_rosbags(path) -> dict[str, list]:
    """{topic: [(log_time_ns, plain message), ...]} read with rosbags' AnyReader."""
    from rosbags.highlevel import AnyReader

    out: dict[str, list] = {}
    with AnyReader([Path(path)], default_typestore=rosbags_typestore()) as reader:
        for con, t, raw in reader.messages():
            out.setdefault(con.topic, []).append((t, plain(reader.deserialize(raw, con.msgtype))))
    return out


def read_mcap_ros2(path) -> dict[str, list]:
    """{topic: [(log_time_ns, publish_time_ns, plain message), ...]} read with mcap-ros2-support."""
    from mcap_ros2.reader import read_ros2_messages

    out: dict[str, list] = {}
    for m in read_ros2_messages(os.fspath(path)):
        out.setdefault(m.channel.topic, []).append((m.log_time_ns, m.publish_time_ns, plain(m.ros_msg)))
    return out


def flushed_counts(path) -> dict[str, int]:
    """Messages per topic readable so far from a file the recorder is still writing."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    topics, counts = {}, {}
    try:
        with open(path, "rb") as fh:
            for rec in StreamReader(fh).records:
                if isinstance(rec, Channel):
                    topics[rec.id] = rec.topic
                elif isinstance(rec, Message):
                    t = topics.get(rec.channel_id)
                    counts[t] = counts.get(t, 0) + 1
    except Exception:  # noqa: BLE001 - the unfinished end of the file
        pass
    return counts
