"""``tiltwing topic list|echo|hz|info``: look at a live ROS 2 graph, like ``ros2 topic``.

Also the graph helpers the recorder and replay share: message class from a type string, QoS as
rosbag2's ``offered_qos_profiles`` dicts, the QoS a subscriber adapts to its publishers, and
type hashes as ``RIHS01_...`` strings. The pure parts (:func:`period_stats`, :func:`resolve_field`,
:func:`to_plain`) take no ROS context; rclpy is imported only by the functions that need it.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import sys
import time
from collections.abc import Iterable, Sequence
from typing import Any

__all__ = [
    "import_message_class",
    "qos_to_dict",
    "qos_from_dict",
    "adapted_qos",
    "type_hash_str",
    "period_stats",
    "resolve_field",
    "to_plain",
    "cmd_list",
    "cmd_echo",
    "cmd_hz",
    "cmd_info",
    "add_subcommands",
]


# ------------------------------------------------------------------ pure helpers
def clock_cdr_ns(data: bytes) -> int:
    """Time (ns) of a serialized rosgraph_msgs/Clock: after the 4-byte encapsulation header,
    sec (int32) and nanosec (uint32) in the byte order the header names."""
    import struct

    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec * 1_000_000_000 + nanosec


def period_stats(times_s: Sequence[float]) -> dict | None:
    """Rate and period statistics of arrival times (s): rate (Hz) = 1 / mean period;
    min, max and population standard deviation of the periods (s); None for fewer than 2 times."""
    if len(times_s) < 2:
        return None
    periods = [b - a for a, b in zip(times_s[:-1], times_s[1:])]
    n = len(periods)
    mean = sum(periods) / n
    std = math.sqrt(sum((p - mean) ** 2 for p in periods) / n)
    return {
        "rate_hz": (1.0 / mean) if mean > 0 else math.inf,
        "mean_s": mean,
        "min_s": min(periods),
        "max_s": max(periods),
        "std_s": std,
        "window": n + 1,
    }


def _field_tokens(path: str) -> list:
    toks: list = []
    for part in path.replace("]", "").replace("[", ".").split("."):
        if part == "":
            continue
        toks.append(int(part) if part.lstrip("-").isdigit() else part)
    return toks


def resolve_field(msg: Any, path: str) -> Any:
    """The value at a field path such as ``v_c_mps.x`` or ``actuators.thrust_n[2]``.

    Raises KeyError naming the first part that does not exist (and the fields there are)."""
    value = msg
    done = []
    for tok in _field_tokens(path):
        try:
            if isinstance(tok, int):
                value = value[tok]
            else:
                if not hasattr(value, "get_fields_and_field_types"):
                    raise AttributeError
                if tok not in value.get_fields_and_field_types():
                    raise AttributeError
                value = getattr(value, tok)
        except (AttributeError, IndexError, TypeError):
            where = ".".join(str(t) for t in done) or "the message"
            fields = (
                ", ".join(value.get_fields_and_field_types())
                if hasattr(value, "get_fields_and_field_types")
                else "no fields"
            )
            raise KeyError(f"no field {tok!r} in {where} (fields: {fields})") from None
        done.append(tok)
    return value


def to_plain(value: Any) -> Any:
    """A ROS message (or value inside one) as plain dicts, lists and scalars, in field order."""
    if hasattr(value, "get_fields_and_field_types"):
        return {name: to_plain(getattr(value, name)) for name in value.get_fields_and_field_types()}
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    return value


def format_value(value: Any) -> str:
    """YAML text of a message or field value, lists of scalars in flow style."""
    import yaml

    class Dumper(yaml.SafeDumper):
        pass

    def list_repr(dumper, data):
        flow = all(not isinstance(v, (dict, list)) for v in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    Dumper.add_representer(list, list_repr)
    plain = to_plain(value)
    text = yaml.dump(plain, Dumper=Dumper, sort_keys=False, default_flow_style=False, width=120)
    return text.replace("\n...\n", "").rstrip()


def echo_type_and_field(positional: str | None, type_opt: str | None, field_opt: str | None):
    """``(type, field)`` of ``topic echo TOPIC [TYPE] [--field F]``. The second positional is a
    type as in ros2cli; a type always holds a ``/`` (``pkg/msg/Name``) and a field path never
    does, so the older form ``echo TOPIC FIELD`` is still read as a field. Raises ValueError
    when the two ways of giving one thing disagree."""
    type_name, field = type_opt, field_opt
    if positional:
        if "/" in positional:
            if type_opt and type_opt != positional:
                raise ValueError(f"two message types given: {positional} and --type {type_opt}")
            type_name = positional
        else:
            if field_opt and field_opt != positional:
                raise ValueError(f"two fields given: {positional} and --field {field_opt}")
            field = positional
    return type_name, field


# ------------------------------------------------------------------ ROS graph helpers
def import_message_class(type_name: str):
    """``pkg/msg/Name`` (or ``pkg/Name``) -> the Python message class; raises LookupError."""
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3:
        raise LookupError(f"not a message type: {type_name!r}")
    try:
        module = importlib.import_module(f"{parts[0]}.{parts[1]}")
        return getattr(module, parts[2])
    except (ImportError, AttributeError) as exc:
        raise LookupError(f"message type {type_name} is not installed here ({exc})") from None


_INFINITE_NS = 9223372036854775807


def _duration_dict(d) -> dict:
    ns = int(getattr(d, "nanoseconds", 0))
    if ns <= 0 or ns >= _INFINITE_NS:
        ns = _INFINITE_NS if ns >= _INFINITE_NS else 0
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def qos_to_dict(qos) -> dict:
    """An rclpy QoSProfile as one entry of rosbag2's ``offered_qos_profiles`` (metadata v9)."""
    return {
        "history": qos.history.name.lower(),
        "depth": int(qos.depth),
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": _duration_dict(qos.deadline),
        "lifespan": _duration_dict(qos.lifespan),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": _duration_dict(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def qos_from_dict(d: dict | None, depth: int = 1000):
    """A keep-last QoSProfile of ``depth`` with the reliability and durability of a recorded
    ``offered_qos_profiles`` entry (reliable, volatile when unknown)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    d = d or {}
    rel = str(d.get("reliability", "reliable")).lower()
    dur = str(d.get("durability", "volatile")).lower()
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=(ReliabilityPolicy.BEST_EFFORT if rel in ("best_effort", "2") else ReliabilityPolicy.RELIABLE),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if dur in ("transient_local", "1") else DurabilityPolicy.VOLATILE),
    )


def adapted_qos(publishers: Iterable, depth: int = 1000):
    """Subscriber QoS that matches every publisher (as rosbag2 chooses it): reliable unless a
    publisher is best effort, transient-local only if all publishers are; keep last ``depth``."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    pubs = list(publishers)
    best_effort = any(p.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for p in pubs)
    latched = bool(pubs) and all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def type_hash_str(type_hash) -> str:
    """An rclpy TypeHash as ``RIHS01_<hex>``; '' when unset."""
    version = getattr(type_hash, "version", -1)
    if version is None or version < 0:
        return ""
    return f"RIHS{version:02d}_{bytes(type_hash.value).hex()}"


# ------------------------------------------------------------------ commands
def _ros_node(name: str):
    import rclpy

    from tiltwing_common.ros import apply_ros_env_defaults

    apply_ros_env_defaults()
    rclpy.init(args=["--ros-args", "--disable-rosout-logs"])
    return rclpy.create_node(f"{name}_{os.getpid()}", enable_rosout=False, start_parameter_services=False)


def _shutdown(node) -> None:
    import rclpy

    try:
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def _others(node, infos) -> list:
    """Endpoints that are not this command's own node."""
    return [i for i in infos if not (i.node_name == node.get_name() and i.node_namespace == node.get_namespace())]


def _spin_for(node, seconds: float, settle_s: float = 1.0) -> None:
    """Spin at least ``seconds`` for discovery, and on (up to 3x as long) until the graph's
    endpoints have not changed for ``settle_s``: discovery on a loaded machine takes seconds."""
    import rclpy

    def snapshot():
        return tuple(
            (t, node.count_publishers(t), node.count_subscribers(t))
            for t, _ in sorted(node.get_topic_names_and_types())
        )

    start = time.monotonic()
    last, changed = snapshot(), start
    while True:
        now = time.monotonic()
        if now - start >= 3.0 * seconds or (now - start >= seconds and now - changed >= settle_s):
            return
        rclpy.spin_once(node, timeout_sec=0.1)
        snap = snapshot()
        if snap != last:
            last, changed = snap, time.monotonic()


def _wait_for_type(node, topic: str, timeout: float | None) -> str | None:
    """The topic's type once a publisher appears (polling the graph), None on timeout."""
    import rclpy

    start = time.monotonic()
    warned = False
    while timeout is None or time.monotonic() - start < timeout:
        types = dict(node.get_topic_names_and_types())
        if types.get(topic):
            return types[topic][0]
        if not warned and time.monotonic() - start > 1.0:
            print(f"waiting for {topic} to be published ...", file=sys.stderr, flush=True)
            warned = True
        rclpy.spin_once(node, timeout_sec=0.1)
    return None


def _guard(fn):
    """Run a command body: Ctrl-C ends it quietly with status 0."""

    def wrapper(args) -> int:
        from rclpy.executors import ExternalShutdownException

        try:
            return fn(args)
        except (KeyboardInterrupt, ExternalShutdownException):
            return 0

    wrapper.__doc__ = fn.__doc__
    return wrapper


@_guard
def cmd_list(args) -> int:
    """Print every topic with its type(s) and publisher/subscriber counts."""
    node = _ros_node("tiltwing_topic_list")
    try:
        _spin_for(node, args.spin_time)
        rows = []
        for topic, types in sorted(node.get_topic_names_and_types()):
            pubs = _others(node, node.get_publishers_info_by_topic(topic))
            subs = _others(node, node.get_subscriptions_info_by_topic(topic))
            if not pubs and not subs:
                continue
            rows.append((topic, ", ".join(types), len(pubs), len(subs)))
    finally:
        _shutdown(node)
    if args.show_types:  # ros2cli's form: one "topic [type]" a line
        for r in rows:
            print(f"{r[0]} [{r[1]}]")
        return 0
    if args.names:
        for r in rows:
            print(r[0])
        return 0
    wt = max((len(r[0]) for r in rows), default=5)
    wy = max((len(r[1]) for r in rows), default=4)
    print(f"{'topic':<{wt}}  {'type':<{wy}}  pubs  subs")
    for t, ty, p, s in rows:
        print(f"{t:<{wt}}  {ty:<{wy}}  {p:>4}  {s:>4}")
    return 0


@_guard
def cmd_info(args) -> int:
    """Type, publishers and subscribers (with node names and QoS when verbose) of one topic."""
    node = _ros_node("tiltwing_topic_info")
    try:
        _spin_for(node, args.spin_time)
        types = dict(node.get_topic_names_and_types()).get(args.topic)
        pubs = _others(node, node.get_publishers_info_by_topic(args.topic))
        subs = _others(node, node.get_subscriptions_info_by_topic(args.topic))
    finally:
        _shutdown(node)
    if not types and not pubs and not subs:
        print(f"error: unknown topic {args.topic} (no publisher or subscriber seen)", file=sys.stderr)
        return 1
    print(f"Type: {', '.join(types or ['?'])}")
    for label, eps in (("Publisher", pubs), ("Subscription", subs)):
        print(f"{label} count: {len(eps)}")
        if args.verbose:
            for e in eps:
                q = qos_to_dict(e.qos_profile)
                ns = e.node_namespace.rstrip("/")
                print(
                    f"  node {ns}/{e.node_name}: {q['reliability']}, {q['durability']}, "
                    f"{q['history']} depth {q['depth']}; type hash "
                    f"{type_hash_str(e.topic_type_hash) or '?'}"
                )
    return 0


@_guard
def cmd_echo(args) -> int:
    """Print messages of a topic (all fields as YAML, or one field), then '---' after each."""
    import rclpy

    try:
        type_arg, field = echo_type_and_field(args.type_or_field, args.type, args.field)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    args.field = field
    node = _ros_node("tiltwing_topic_echo")
    try:
        type_name = type_arg or _wait_for_type(node, args.topic, args.timeout)
        if type_name is None:
            print(f"error: no publisher on {args.topic} within {args.timeout:g} s", file=sys.stderr)
            return 1
        try:
            cls = import_message_class(type_name)
        except LookupError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        if args.field:  # check the path once on a default message, before waiting for data
            try:
                resolve_field(cls(), args.field)
            except KeyError as exc:
                print(f"error: {args.topic} ({type_name}): {exc.args[0]}", file=sys.stderr)
                return 1
        count = 0

        def on_msg(msg) -> None:
            nonlocal count
            if args.n and count >= args.n:
                return
            value = resolve_field(msg, args.field) if args.field else msg
            print(format_value(value) + "\n---", flush=True)
            count += 1

        qos = adapted_qos(node.get_publishers_info_by_topic(args.topic), depth=100)
        node.create_subscription(cls, args.topic, on_msg, qos)
        start = time.monotonic()
        while not (args.n and count >= args.n):
            if args.timeout is not None and time.monotonic() - start > args.timeout:
                print(
                    f"error: {count} of {args.n or 'any'} messages on {args.topic} within {args.timeout:g} s",
                    file=sys.stderr,
                )
                return 1
            rclpy.spin_once(node, timeout_sec=0.1)
        return 0
    finally:
        _shutdown(node)


@_guard
def cmd_hz(args) -> int:
    """Print the receive rate of a topic and the min/max/std of its period over a sliding window."""
    import collections

    import rclpy

    node = _ros_node("tiltwing_topic_hz")
    try:
        type_name = _wait_for_type(node, args.topic, args.timeout)
        if type_name is None:
            print(f"error: no publisher on {args.topic} within {args.timeout:g} s", file=sys.stderr)
            return 1
        cls = import_message_class(type_name)
        times: collections.deque = collections.deque(maxlen=args.window)
        if args.use_sim_time:
            # each message at the simulation time of /clock when it was sent (sim_time_log)
            from rclpy.qos import QoSProfile, ReliabilityPolicy
            from rosgraph_msgs.msg import Clock

            from .sim_time_log import SimTimeLog

            sim_log = SimTimeLog(hold_s=1.0)

            def take(resolved) -> None:
                times.extend(log_ns * 1e-9 for _, log_ns in resolved)

            def on_msg(_data, info) -> None:
                take(sim_log.on_message(info["source_timestamp"], None, time.monotonic()))

            def on_clock(data, info) -> None:
                take(sim_log.on_clock(info["source_timestamp"], clock_cdr_ns(data)))

            node.create_subscription(
                Clock, "/clock", on_clock, QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE), raw=True
            )
        else:

            def on_msg(_data, info) -> None:
                times.append(info["received_timestamp"] * 1e-9)

        qos = adapted_qos(node.get_publishers_info_by_topic(args.topic), depth=1000)
        node.create_subscription(cls, args.topic, on_msg, qos, raw=True)
        reports = 0
        next_report = time.monotonic() + args.period
        while not (args.count and reports >= args.count):
            rclpy.spin_once(node, timeout_sec=0.05)
            if time.monotonic() < next_report:
                continue
            next_report += args.period
            if args.use_sim_time:
                take(sim_log.due(time.monotonic()))
            st = period_stats(list(times))
            if st is None:
                print("no new messages", flush=True)
            else:
                print(
                    f"average rate: {st['rate_hz']:.3f}\n\tmin: {st['min_s']:.6f}s "
                    f"max: {st['max_s']:.6f}s std dev: {st['std_s']:.6f}s window: {st['window']}",
                    flush=True,
                )
            reports += 1
        return 0
    finally:
        _shutdown(node)


def add_subcommands(sub) -> None:
    """Add list/echo/hz/info to an argparse subparsers object (used by ``tiltwing topic``)."""
    p = sub.add_parser("list", help="topics with types and publisher/subscriber counts")
    p.add_argument("-t", "--show-types", action="store_true", help="one 'topic [type]' a line, as ros2 topic list -t")
    p.add_argument("--names", "-n", action="store_true", help="print topic names only")
    p.add_argument("--spin-time", type=float, default=2.0, help="seconds to discover the graph first (default 2)")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("info", help="type, publishers and subscribers of one topic")
    p.add_argument("topic")
    p.add_argument("--verbose", "-v", action="store_true", help="endpoints with node and QoS")
    p.add_argument("--spin-time", type=float, default=2.0)
    p.set_defaults(func=cmd_info)

    p = sub.add_parser(
        "echo",
        help="print messages (or one field) of a topic",
        description="Print messages of TOPIC as YAML, '---' after each (ros2 topic echo "
        "TOPIC [TYPE] --field F). A second positional without '/' is read as a field "
        "path (the older form echo TOPIC FIELD).",
    )
    p.add_argument("topic")
    p.add_argument(
        "type_or_field",
        nargs="?",
        metavar="TYPE",
        help="message type, e.g. tiltwing_msgs/msg/AircraftState (default: taken from the graph)",
    )
    p.add_argument("--field", help="print only this field path, e.g. v_c_mps.x or actuators.thrust_n[2]")
    p.add_argument("--n", "-n", type=int, default=0, help="stop after N messages (default: never)")
    p.add_argument("--once", dest="n", action="store_const", const=1, help="same as --n 1")
    p.add_argument("--type", help="message type, as the positional TYPE")
    p.add_argument("--timeout", type=float, default=None, help="give up (exit 1) after this many seconds")
    p.set_defaults(func=cmd_echo)

    p = sub.add_parser("hz", help="receive rate and min/max/std of the period")
    p.add_argument("topic")
    p.add_argument("--window", "-w", type=int, default=10000, help="messages in the window")
    p.add_argument("--period", type=float, default=1.0, help="seconds between reports")
    p.add_argument("--count", type=int, default=0, help="stop after this many reports")
    p.add_argument(
        "--use-sim-time",
        action="store_true",
        help="periods in simulation time: each message at the /clock time it was sent",
    )
    p.add_argument(
        "--timeout", type=float, default=None, help="give up (exit 1) if nothing is published within this many seconds"
    )
    p.set_defaults(func=cmd_hz)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tiltwing topic", description="Inspect live topics.")
    add_subcommands(parser.add_subparsers(dest="command", required=True, metavar="COMMAND"))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
