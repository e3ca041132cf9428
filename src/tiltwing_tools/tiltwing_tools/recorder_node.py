"""Recorder node: every graph topic (or a chosen set) to a rosbag2 bag folder (MCAP storage).

The bag is a folder as ``ros2 bag record -o NAME`` writes it: ``NAME/NAME_0.mcap`` and, once the
recording is finished, ``NAME/metadata.yaml`` (tiltwing_tools.mcap_writer.bag_folder).

Subscribes raw (serialized CDR, no decoding) with keep-last ``qos_depth`` (1000) and the
reliability/durability its publishers offer, polls the graph every ``discovery_period_s`` for new
topics, and hands each message with its receive (log) and send (publish) time in ns to
:class:`~tiltwing_tools.mcap_writer.BagWriter`, which flushes and fsyncs every ``flush_period_s``.
Ctrl-C/SIGTERM/SIGHUP finish a complete indexed file and write metadata.yaml. Metadata records: ``tiltwing_version`` (git
describe, package versions), ``tiltwing_params`` (text of every ``--params-file``) and
``tiltwing_recorder`` (its own parameters and command line).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import fnmatch
import os
import re
import sys
import time

import yaml
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from tiltwing_common.lockstep import RECORDER_HOLD_TIMEOUT_S
from tiltwing_common.params import Param, ParamError, Schema
from tiltwing_common.ros import declare_and_validate, params_files_from_argv, run_node

from .mcap_writer import BagWriter, bag_folder, file_contents, software_version
from .msg_definitions import DefinitionError
from .sim_time_log import SimTimeLog
from .topic_tools import adapted_qos, import_message_class, qos_to_dict, type_hash_str

SCHEMA = Schema(
    "recorder",
    [
        Param("output", "", doc="bag folder to write (a trailing .mcap is dropped); '' = runs/<UTC time>/bag"),
        Param("topics", ["*"], doc="topics to record (names or fnmatch patterns); ['*'] = every topic"),
        Param(
            "regex",
            "",
            doc="also record every topic this regular expression matches anywhere in its "
            "name (Python re.search, as rosbag2's --regex); '' = none",
        ),
        Param("exclude", ["/parameter_events"], doc="topics never recorded (names or fnmatch patterns)"),
        Param(
            "exclude_regex",
            "",
            doc="topics never recorded: a regular expression matched anywhere in "
            "the name (re.search, as rosbag2's --exclude-regex); '' = none",
        ),
        Param("storage", "mcap", choices=["mcap"], doc="storage plugin (rosbag2's -s): MCAP only"),
        Param("compression", "zstd", choices=["zstd", "lz4", "none"], doc="chunk compression"),
        Param("chunk_size", 1 << 20, 4096, 1 << 30, "B", "largest chunk before it is written"),
        Param("flush_period_s", 0.2, 0.01, 60.0, "s", "flush+fsync period (data safe after SIGKILL)"),
        Param("discovery_period_s", 0.5, 0.05, 60.0, "s", "how often the graph is polled for topics"),
        Param("qos_depth", 1000, 1, 1_000_000, "", "keep-last depth of every subscription"),
        Param(
            "wake_period_s",
            0.005,
            0.0,
            1.0,
            "s",
            "shortest wall time between two wake-ups: what "
            "arrives in between is taken together (a wake-up costs about as much CPU as a message); "
            "0 = wake for every message. The queues (qos_depth) must hold a period's worth",
        ),
        Param(
            "hold_topic",
            "",
            doc="a topic subscribed only once every topic of hold_until is recorded "
            "with a publisher matched, or hold_timeout_s has passed ('' = none). tiltwing launch holds "
            "/fdm/state, for which the lockstep fdm waits before its first step: every topic of the "
            "loop is then in the bag from step 0",
        ),
        Param("hold_until", [""], doc="topics the hold_topic waits for (see hold_topic)"),
        Param(
            "hold_timeout_s",
            RECORDER_HOLD_TIMEOUT_S,
            0.0,
            600.0,
            "s",
            "longest wait of the hold_topic; then it is "
            "recorded anyway and the topics still missing are named in a warning",
        ),
        Param(
            "nice",
            0,
            0,
            19,
            "",
            "niceness added to the recorder's process at start: with a higher "
            "value the graph's nodes get the CPU first and the recorder catches up from its queues "
            "(tiltwing launch uses 10)",
        ),
    ],
)


def resolve_output(output: str) -> str:
    """The bag folder to write: ``output`` (a trailing ``/`` or ``.mcap`` dropped), or by default
    ``$TILTWING_ROOT/runs/<UTC yyyymmdd-hhmmss>/bag``. Raises ParamError if the folder exists and
    is not empty, or a file has its name."""
    if not output:
        root = os.environ.get("TILTWING_ROOT") or os.getcwd()
        stamp = _dt.datetime.now(_dt.UTC).strftime("%Y%m%d-%H%M%S")
        output = os.path.join(root, "runs", stamp, "bag")
    folder, _ = bag_folder(output)
    if os.path.exists(folder) and not (os.path.isdir(folder) and not os.listdir(folder)):
        raise ParamError(f"recorder output {folder} exists already; choose another bag name")
    return folder


def topic_wanted(topic: str, p: dict) -> bool:
    """Whether ``topic`` is recorded under the selection parameters ``p`` (SCHEMA): it matches
    a ``topics`` pattern or the ``regex``, and neither an ``exclude`` pattern nor the
    ``exclude_regex``. A regex matches anywhere in the name (re.search), as in rosbag2."""
    match = lambda pats: any(fnmatch.fnmatchcase(topic, q) for q in pats if q)  # noqa: E731
    wanted = match(p["topics"]) or bool(p.get("regex") and re.search(p["regex"], topic))
    excluded = match(p["exclude"]) or bool(p.get("exclude_regex") and re.search(p["exclude_regex"], topic))
    return wanted and not excluded


class RecorderNode(Node):
    """Subscribes to the selected topics as they appear and writes them to one MCAP file."""

    def __init__(self, argv: list[str] | None = None, overrides: dict | None = None, extra_files: list[str] = ()):
        # spun by the DrainingExecutor, which serves no services: no parameter services
        super().__init__("recorder", start_parameter_services=False)
        argv = sys.argv if argv is None else argv
        self.p = declare_and_validate(self, SCHEMA, argv)
        self.p.update(overrides or {})
        for name in ("regex", "exclude_regex"):
            try:
                re.compile(self.p[name])
            except re.error as exc:
                raise ParamError(
                    f"recorder parameter {name} = {self.p[name]!r}: not a regular expression ({exc})"
                ) from None
        if self.p["nice"]:
            os.nice(int(self.p["nice"]))
        path = resolve_output(self.p["output"])
        try:
            self.writer = BagWriter.folder(
                path,
                compression=self.p["compression"],
                chunk_size=self.p["chunk_size"],
                flush_period_s=self.p["flush_period_s"],
            )
        except OSError as exc:
            raise ParamError(f"recorder output {path}: cannot write: {exc.strerror or exc}") from None
        self.writer.add_metadata("tiltwing_version", software_version())
        self.writer.add_metadata("tiltwing_params", file_contents([*params_files_from_argv(argv), *extra_files]))
        self.writer.add_metadata(
            "tiltwing_recorder",
            {
                "parameters": yaml.safe_dump(self.p, sort_keys=False),
                "argv": " ".join(argv),
                "started_utc": _dt.datetime.now(_dt.UTC).isoformat(),
            },
        )
        self._subs: dict[str, object] = {}
        self._skipped: set[str] = set()
        self._hold_deadline = time.monotonic() + self.p["hold_timeout_s"]
        sim = bool(self.p.get("use_sim_time")) or bool(self.get_parameter("use_sim_time").value)
        self.sim_log = SimTimeLog() if sim else None
        if sim:
            from rclpy.qos import QoSProfile, ReliabilityPolicy
            from rosgraph_msgs.msg import Clock as ClockMsg

            self._clock_sub = self.create_subscription(
                ClockMsg,
                "/clock",
                self._on_clock,
                QoSProfile(depth=self.p["qos_depth"], reliability=ReliabilityPolicy.RELIABLE),
                raw=True,
            )
        print(
            f"recorder: writing bag {path} ({self.writer.path})" + (", log times from /clock" if sim else ""),
            flush=True,
        )
        self._discover()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self.p["discovery_period_s"], self._discover, clock=steady)
        self.create_timer(self.p["flush_period_s"], self._on_flush_timer, clock=steady)

    def _wanted(self, topic: str) -> bool:
        return topic_wanted(topic, self.p)

    def _held(self, topic: str) -> bool:
        """True while ``topic`` is the hold_topic and a topic of hold_until has no matched publisher."""
        if topic != self.p["hold_topic"]:
            return False
        missing = [
            t for t in self.p["hold_until"] if t and not (t in self._subs and self._subs[t].get_publisher_count() > 0)
        ]
        if missing and time.monotonic() > self._hold_deadline:
            self.get_logger().warning(
                f"recording {topic} although {', '.join(missing)} did not appear within {self.p['hold_timeout_s']:g} s"
            )
            return False
        return bool(missing)

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self._skipped or not self._wanted(topic) or self._held(topic):
                continue
            pubs = self.get_publishers_info_by_topic(topic)
            if not pubs:  # wait for a publisher: its QoS decides ours
                continue
            try:
                cls = import_message_class(types[0])
                cid = self.writer.add_topic(
                    topic, types[0], [qos_to_dict(i.qos_profile) for i in pubs], type_hash_str(pubs[0].topic_type_hash)
                )
            except (LookupError, DefinitionError) as exc:
                self.get_logger().warning(f"not recording {topic}: {exc}")
                self._skipped.add(topic)
                continue
            self._subs[topic] = self.create_subscription(
                cls, topic, self._writer_for(cid), adapted_qos(pubs, self.p["qos_depth"]), raw=True
            )
            self.get_logger().info(f"recording {topic} ({types[0]})")

    def _writer_for(self, channel_id: int):
        write = self.writer.write
        if self.sim_log is None:

            def on_message(data: bytes, info: dict) -> None:
                write(channel_id, data, info["received_timestamp"], info["source_timestamp"])

            return on_message
        sim_log = self.sim_log

        def on_sim_message(data: bytes, info: dict) -> None:
            src = info["source_timestamp"]
            self._write_resolved(sim_log.on_message(src, (channel_id, data, src), time.monotonic()))

        return on_sim_message

    def _write_resolved(self, resolved) -> None:
        for (channel_id, data, src), log_ns in resolved:
            self.writer.write(channel_id, data, log_ns, src)

    def _on_clock(self, data: bytes, info: dict) -> None:
        """A serialized rosgraph_msgs/Clock: after the 4-byte encapsulation, sec (int32) and
        nanosec (uint32) in the byte order the encapsulation names."""
        import struct

        if len(data) < 12:
            return
        sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
        self._write_resolved(self.sim_log.on_clock(info["source_timestamp"], sec * 1_000_000_000 + nanosec))

    def _on_flush_timer(self) -> None:
        if self.sim_log is not None:
            self._write_resolved(self.sim_log.due(time.monotonic()))
        self.writer.maybe_flush()

    def close(self) -> None:
        """Finish the file (summary, index, rosbag2 metadata); called once on shutdown."""
        if not self.writer.closed:
            if self.sim_log is not None:
                self._write_resolved(self.sim_log.flush())
                if self.sim_log.dropped:
                    n = self.sim_log.dropped
                    print(
                        f"recorder: {n} message{'s' if n != 1 else ''} not recorded: no /clock arrived (use_sim_time)",
                        flush=True,
                    )
            self.writer.close()
            print(
                f"recorder: wrote bag {self.writer.metadata_dir}: {self.writer.message_count} messages on "
                f"{len(self.writer.topics)} topics",
                flush=True,
            )


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    """Command-line options (before ``--ros-args``) as ``ros2 bag record`` has them, plus the
    project's own; each overrides the parameter of its name."""
    p = parser or argparse.ArgumentParser(prog="recorder")
    p.description = (
        "Record ROS 2 topics to a rosbag2 bag folder, MCAP storage (every topic by default). "
        "Ctrl-C or SIGTERM finishes the file. Options override the node's parameters "
        "(" + ", ".join(SCHEMA.names()) + "), which also work as -p name:=value."
    )
    p.add_argument("topics", nargs="*", help="topics to record (names; fnmatch patterns also work)")
    p.add_argument(
        "--topics", dest="topics_opt", nargs="+", metavar="TOPIC", help="topics to record (as the positional form)"
    )
    p.add_argument(
        "-a",
        "--all",
        "--all-topics",
        dest="all",
        action="store_true",
        help="record every topic (also the default when no topic is named)",
    )
    p.add_argument(
        "-e",
        "--regex",
        metavar="REGEX",
        help="also record every topic whose name this regular expression matches (anywhere)",
    )
    p.add_argument(
        "-x",
        "--exclude-regex",
        metavar="REGEX",
        help="do not record topics whose name this regular expression matches (anywhere), e.g. '/fdm/.*|/clock'",
    )
    p.add_argument(
        "--exclude-topics",
        nargs="+",
        metavar="TOPIC",
        help="do not record these topics (names; fnmatch patterns also work), besides /parameter_events",
    )
    p.add_argument(
        "-o",
        "--output",
        help="bag folder NAME: writes NAME/NAME_0.mcap and NAME/metadata.yaml (default runs/<UTC time>/bag)",
    )
    p.add_argument("-s", "--storage", choices=["mcap"], help="storage plugin (only mcap)")
    p.add_argument(
        "--use-sim-time",
        action="store_true",
        help="log times from /clock (simulation time) instead of the receive time; "
        "messages sent before the first /clock (latched ones) are logged at its time",
    )
    p.add_argument("--compression", choices=["zstd", "lz4", "none"], help="chunk compression (default zstd)")
    p.add_argument(
        "--params-files",
        nargs="+",
        default=[],
        metavar="FILE",
        help="parameter files of the run, stored in the bag as metadata",
    )
    return p


def overrides_from(opts: argparse.Namespace) -> dict:
    """Checked parameter values given as command-line options."""
    topics = [*(opts.topics or []), *(opts.topics_opt or [])]
    if opts.all:
        topics = ["*"]
    for name, rx in (("--regex", opts.regex), ("--exclude-regex", opts.exclude_regex)):
        if rx:
            try:
                re.compile(rx)
            except re.error as exc:
                raise ParamError(f"recorder option {name} {rx!r}: not a regular expression ({exc})") from None
    if opts.regex and not topics:
        topics = [""]  # --regex alone: only what it matches
    exclude = None if not opts.exclude_topics else [*SCHEMA.get("exclude").default, *opts.exclude_topics]
    given = {
        "output": opts.output,
        "topics": topics or None,
        "regex": opts.regex,
        "exclude": exclude,
        "exclude_regex": opts.exclude_regex,
        "storage": opts.storage,
        "compression": opts.compression,
    }
    out = {
        k: SCHEMA.get(k).check(v, f"recorder option --{k.replace('_', '-')}") for k, v in given.items() if v is not None
    }
    if opts.use_sim_time:
        out["use_sim_time"] = True
    return out


def main(argv: list[str] | None = None) -> int:
    from rclpy.utilities import remove_ros_args

    argv = list(sys.argv if argv is None else argv)
    prog = os.path.basename(argv[0]) if argv else "recorder"
    opts = build_parser(argparse.ArgumentParser(prog=prog)).parse_args(remove_ros_args(argv)[1:])
    try:
        overrides = overrides_from(opts)
    except ParamError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    made = []

    def make() -> RecorderNode:
        made.append(RecorderNode(argv, overrides, opts.params_files))
        return made[-1]

    def executor():
        from tiltwing_common.drain import DrainingExecutor

        return DrainingExecutor(min_wake_period_s=made[-1].p["wake_period_s"])

    return run_node(make, argv, executor_factory=executor, executor="drain")


if __name__ == "__main__":
    sys.exit(main())
