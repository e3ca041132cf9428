"""rosbag2 bags (storage plugin ``mcap``), written the way rosbag2 writes them, with no rclpy import.

A bag is a folder (:func:`bag_folder`): ``<name>/metadata.yaml`` (rosbag2's BagMetadata, version
9, the layout of rosbag2_storage's yaml.hpp: version, storage_identifier, duration, starting_time,
message_count, topics_with_message_count, compression_format/mode, relative_file_paths, files,
custom_data, ros_distro) and one MCAP file ``<name>/<name>_0.mcap``. The metadata file is written
when the bag is closed (``ros2 bag`` does the same); a bag whose recorder was killed has none
until ``tiltwing bag repair`` writes a complete copy.

Layout: profile ``ros2``; one schema per message type, named ``pkg/msg/Name``, encoding
``ros2msg``, data = the full concatenated definition (:mod:`tiltwing_tools.msg_definitions`); one
channel per topic, message encoding ``cdr``, channel metadata ``offered_qos_profiles`` (YAML list)
and ``topic_type_hash`` (``RIHS01_...``) where known; messages carry log time = receive time and
publish time = send time, both in ns since the Unix epoch; on close a Metadata record ``rosbag2``
holds the bag's ``serialized_metadata`` (rosbag2's metadata.yaml, version 9) so ``ros2 bag info``
and ``ros2 bag play`` accept the file. Chunks are compressed with zstd (or lz4, or none).

Crash safety: :meth:`BagWriter.maybe_flush` closes the chunk in progress, flushes and fsyncs every
``flush_period_s`` (default 0.2 s), so after SIGKILL everything up to the last flush is on disk and
``tiltwing bag repair`` (:mod:`tiltwing_tools.bag_repair`) can rewrite it into a complete file.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml
from mcap.writer import CompressionType, Writer

from .msg_definitions import full_definition

__all__ = [
    "BagWriter",
    "TopicStats",
    "COMPRESSIONS",
    "rosbag2_metadata_yaml",
    "LIBRARY",
    "bag_folder",
    "METADATA_FILE",
    "write_metadata_file",
]

COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
ROSBAG2_METADATA_VERSION = 9
METADATA_FILE = "metadata.yaml"


def bag_folder(output: str | os.PathLike) -> tuple[str, str]:
    """(folder, MCAP file) of the bag named ``output``, as ``ros2 bag record -o`` lays it out:
    ``name`` (a trailing ``/`` or ``.mcap`` dropped) is the folder and ``name/name_0.mcap`` the
    file; ``runs/x/bag`` -> ``runs/x/bag/bag_0.mcap``."""
    folder = os.fspath(output).rstrip(os.sep) or os.sep
    if folder.endswith(".mcap"):
        folder = folder[:-5]
    name = os.path.basename(os.path.abspath(folder))
    return folder, os.path.join(folder, f"{name}_0.mcap")


def write_metadata_file(folder: str | os.PathLike, text: str) -> str:
    """Write ``folder/metadata.yaml`` (atomically: a reader never sees half of it); its path."""
    path = os.path.join(os.fspath(folder), METADATA_FILE)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


def _library() -> str:
    try:
        from importlib.metadata import version

        return f"tiltwing_tools {version('tiltwing_tools')}; mcap python"
    except Exception:  # noqa: BLE001 - metadata is best effort
        return "tiltwing_tools; mcap python"


LIBRARY = _library()


@dataclass
class TopicStats:
    """What was written for one topic (channel)."""

    topic: str
    type_name: str
    channel_id: int
    qos_profiles: list = field(default_factory=list)
    type_hash: str = ""
    count: int = 0


def rosbag2_metadata_yaml(topics: Sequence[TopicStats], start_ns: int, end_ns: int, file_name: str) -> str:
    """rosbag2's ``metadata.yaml`` content (BagMetadata, version 9) for one MCAP file."""
    total = sum(t.count for t in topics)
    duration = max(0, end_ns - start_ns) if total else 0
    start = start_ns if total else 0
    info = {
        "version": ROSBAG2_METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": total,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.topic,
                    "type": t.type_name,
                    "serialization_format": "cdr",
                    "offered_qos_profiles": t.qos_profiles,
                    "type_description_hash": t.type_hash,
                },
                "message_count": t.count,
            }
            for t in topics
        ],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [
            {
                "path": file_name,
                "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": duration},
                "message_count": total,
            }
        ],
        "custom_data": {},
        "ros_distro": os.environ.get("ROS_DISTRO", "jazzy"),
    }
    return yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False)


class BagWriter:
    """Write one rosbag2-style MCAP file; see the module docstring for the layout.

    ``path`` must not exist unless ``overwrite`` (a recording is never silently replaced). With
    ``metadata_dir`` (the bag folder) :meth:`close` also writes ``metadata_dir/metadata.yaml``;
    :meth:`folder` opens a whole bag folder. Not thread safe: call it from one thread (the
    recorder's executor).
    """

    @classmethod
    def folder(cls, output: str | os.PathLike, **kwargs) -> BagWriter:
        """A writer of the bag folder ``output`` (:func:`bag_folder`); the folder must not exist
        or be empty."""
        folder, path = bag_folder(output)
        if os.path.isdir(folder) and os.listdir(folder):
            raise FileExistsError(f"{folder}: the bag folder exists and is not empty")
        return cls(path, metadata_dir=folder, **kwargs)

    def __init__(
        self,
        path: str | os.PathLike,
        compression: str = "zstd",
        chunk_size: int = 1 << 20,
        flush_period_s: float = 0.2,
        overwrite: bool = False,
        metadata_dir: str | os.PathLike | None = None,
    ):
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression {compression!r}: allowed {', '.join(COMPRESSIONS)}")
        self.path = os.fspath(path)
        self.metadata_dir = None if metadata_dir is None else os.fspath(metadata_dir)
        parent = os.path.dirname(os.path.abspath(self.path))
        os.makedirs(parent, exist_ok=True)
        self._fh = open(self.path, "wb" if overwrite else "xb")  # noqa: SIM115 - closed in close()
        self._writer = Writer(self._fh, chunk_size=chunk_size, compression=COMPRESSIONS[compression])
        self._writer.start(profile="ros2", library=LIBRARY)
        self.compression = compression
        self.flush_period_s = flush_period_s
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, TopicStats] = {}
        self._by_channel: dict[int, TopicStats] = {}
        self.start_ns: int | None = None
        self.end_ns: int | None = None
        self._last_flush = time.monotonic()
        self._dirty = False
        self.closed = False
        self.flush()

    # ---------------------------------------------------------------- structure
    def add_topic(
        self,
        topic: str,
        type_name: str,
        qos_profiles: Sequence[Mapping[str, Any]] = (),
        type_hash: str = "",
        definition: str | None = None,
    ) -> int:
        """Register ``topic`` of ``type_name`` (``pkg/msg/Name``); returns its channel id.

        ``definition`` defaults to the installed full ros2msg definition of the type.
        """
        if topic in self.topics:
            return self.topics[topic].channel_id
        schema_id = self._schemas.get(type_name)
        if schema_id is None:
            text = full_definition(type_name) if definition is None else definition
            schema_id = self._writer.register_schema(type_name, "ros2msg", text.encode("utf-8"))
            self._schemas[type_name] = schema_id
        metadata = {"offered_qos_profiles": yaml.safe_dump(list(qos_profiles), sort_keys=False) if qos_profiles else ""}
        if type_hash:
            metadata["topic_type_hash"] = type_hash
        channel_id = self._writer.register_channel(topic, "cdr", schema_id, metadata)
        stats = TopicStats(topic, type_name, channel_id, [dict(q) for q in qos_profiles], type_hash)
        self.topics[topic] = stats
        self._by_channel[channel_id] = stats
        self._dirty = True
        return channel_id

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        """An MCAP Metadata record (string keys and values)."""
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})
        self._dirty = True

    # ---------------------------------------------------------------- data
    def write(
        self,
        channel_id: int,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
        sequence: int | None = None,
    ) -> None:
        """One serialized (CDR) message; times in ns since the epoch."""
        stats = self._by_channel[channel_id]
        stats.count += 1
        seq = stats.count if sequence is None else sequence
        self._writer.add_message(
            channel_id, log_time_ns, data, log_time_ns if publish_time_ns is None else publish_time_ns, seq & 0xFFFFFFFF
        )
        if self.start_ns is None or log_time_ns < self.start_ns:
            self.start_ns = log_time_ns
        if self.end_ns is None or log_time_ns > self.end_ns:
            self.end_ns = log_time_ns
        self._dirty = True

    def maybe_flush(self, now: float | None = None) -> bool:
        """Flush and fsync if ``flush_period_s`` has passed since the last flush (monotonic s)."""
        now = time.monotonic() if now is None else now
        if self._dirty and now - self._last_flush >= self.flush_period_s:
            self.flush()
            return True
        return False

    def flush(self) -> None:
        """Close the chunk in progress, write it out and fsync: what is written survives SIGKILL."""
        self._writer.flush()
        os.fsync(self._fh.fileno())
        self._last_flush = time.monotonic()
        self._dirty = False

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    def close(self) -> None:
        """Write the ``rosbag2`` metadata record, the summary and index, fsync and close; then
        the folder's metadata.yaml (if it has a folder)."""
        if self.closed:
            return
        self.closed = True
        meta = rosbag2_metadata_yaml(
            list(self.topics.values()), self.start_ns or 0, self.end_ns or 0, os.path.basename(self.path)
        )
        self._writer.add_metadata(
            "rosbag2", {"serialized_metadata": meta, "ROS_DISTRO": os.environ.get("ROS_DISTRO", "jazzy")}
        )
        self._writer.finish()
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        if self.metadata_dir is not None:
            write_metadata_file(self.metadata_dir, meta)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def software_version(root: str | None = None) -> dict[str, str]:
    """What software wrote a bag: ``git describe`` of the workspace (if it is a git checkout),
    versions of tiltwing_tools, rclpy and Python, and the ROS distribution."""
    import subprocess
    import sys
    from importlib.metadata import PackageNotFoundError, version

    root = root or os.environ.get("TILTWING_ROOT") or os.path.dirname(os.path.abspath(__file__))
    out = {"python": sys.version.split()[0], "ros_distro": os.environ.get("ROS_DISTRO", "jazzy")}
    try:
        res = subprocess.run(
            ["git", "-C", root, "describe", "--always", "--dirty", "--tags"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
        if res.returncode == 0:
            out["git_describe"] = res.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    for dist in ("tiltwing_tools", "rclpy"):
        try:
            out[dist] = version(dist)
        except PackageNotFoundError:
            pass
    return out


def file_contents(paths: Sequence[str]) -> dict[str, str]:
    """``{absolute path: text}`` of each file (a note instead of the text if it cannot be read)."""
    out = {}
    for p in paths:
        try:
            with open(p, encoding="utf-8") as fh:
                out[os.path.abspath(p)] = fh.read()
        except OSError as exc:
            out[os.path.abspath(p)] = f"# cannot read: {exc.strerror}"
    return out
