"""Replay a bag (rosbag2 folder or MCAP file): republish the recorded raw (CDR) bytes at the recorded timing.

Message i of the selection is published at wall time ``t0 + (log_i - log_start) / rate``
(monotonic clock, absolute targets, so a stall delays messages but never accumulates drift; a
pause shifts t0 by its length). Options as ``ros2 bag play`` has them: ``-r/--rate``,
``-l/--loop``, ``-p/--start-paused``, ``--clock [HZ]`` (rosgraph_msgs/Clock from the log time,
at each message and at HZ in between, 40 Hz when no value is given, so nodes with use_sim_time
follow the bag's time; a recorded /clock topic is then left out; in a bag recorded with
``--use-sim-time`` the log time is the simulation time), ``-m/--remap FROM:=TO``, ``--topics``,
``-e/--regex``, ``--exclude-topics`` and ``-x/--exclude-regex``; and the project's ``--start-offset``,
``--delay``, ``--wait-for-subscribers`` and ``--qos-depth``. Paused (``-p``, or later), the
replay waits, /clock holding the paused time, until the service ``/replay/resume`` (or
``/replay/toggle_paused``; ``/replay/pause`` pauses again; std_srvs/srv/Trigger) is called.
Each topic is published with the reliability and durability it was recorded with, keep-last
``--qos-depth``. A missing, truncated or corrupt bag gives a one-line error (exit 1) that
suggests ``tiltwing bag repair``.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import time

import yaml

from .bag_info import BagError, read_summary, repair_hint

__all__ = ["build_parser", "main", "bag_time_at", "Pacer", "parse_remaps", "select_topics"]

CLOCK_HZ = 40.0  # --clock without a value: rosbag2's default


def bag_time_at(wall_s: float, wall0_s: float, start_ns: int, rate: float) -> int:
    """Bag time (ns) that corresponds to monotonic wall time ``wall_s`` when replay started at
    ``wall0_s`` from bag time ``start_ns`` with rate factor ``rate``."""
    return start_ns + int((wall_s - wall0_s) * rate * 1e9)


class Pacer:
    """Bag time against wall time, with pauses: running, bag time moves ``rate`` times as fast
    as wall time from the anchor (wall, bag ns); paused, it stands at the anchor's bag time."""

    def __init__(self, start_ns: int, rate: float, wall_s: float, paused: bool = False) -> None:
        self.rate = float(rate)
        self.anchor_wall, self.anchor_ns, self.paused = wall_s, int(start_ns), bool(paused)

    def bag_now(self, wall_s: float) -> int:
        if self.paused:
            return self.anchor_ns
        return bag_time_at(wall_s, self.anchor_wall, self.anchor_ns, self.rate)

    def wall_of(self, bag_ns: int) -> float:
        """Wall time at which bag time ``bag_ns`` comes (inf while paused)."""
        if self.paused:
            return float("inf")
        return self.anchor_wall + (bag_ns - self.anchor_ns) * 1e-9 / self.rate

    def pause(self, wall_s: float) -> bool:
        if self.paused:
            return False
        self.anchor_ns, self.paused = self.bag_now(wall_s), True
        return True

    def resume(self, wall_s: float) -> bool:
        if not self.paused:
            return False
        self.anchor_wall, self.paused = wall_s, False
        return True


def parse_remaps(items) -> dict[str, str]:
    """``FROM:=TO`` pairs (rosbag2's --remap) as {from: to}; raises ValueError on another form."""
    out = {}
    for item in items or []:
        src, sep, dst = item.partition(":=")
        if not sep or not src or not dst:
            raise ValueError(f"--remap {item!r}: expected FROM:=TO, e.g. /fdm/state:=/old/state")
        out[src] = dst
    return out


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    p = parser or argparse.ArgumentParser(prog="replay")
    p.description = (
        "Republish the messages of a bag at their recorded timing "
        "(the options of ros2 bag play, then the project's own)."
    )
    p.add_argument("bag", help="bag folder (metadata.yaml + MCAP file) or MCAP file")
    p.add_argument("--topics", nargs="+", metavar="TOPIC", help="replay only these topics")
    p.add_argument(
        "-e",
        "--regex",
        metavar="REGEX",
        help="also replay every topic whose name this regular expression matches (anywhere)",
    )
    p.add_argument("--exclude-topics", nargs="+", metavar="TOPIC", help="do not replay these topics")
    p.add_argument(
        "-x",
        "--exclude-regex",
        metavar="REGEX",
        help="do not replay topics whose name this regular expression matches (anywhere)",
    )
    p.add_argument("-r", "--rate", type=float, default=1.0, help="rate factor (2 = twice as fast)")
    p.add_argument("-l", "--loop", action="store_true", help="start again at the end")
    p.add_argument(
        "-p",
        "--start-paused",
        action="store_true",
        help="start paused; the service /replay/resume (std_srvs/Trigger) starts playing",
    )
    p.add_argument(
        "--clock",
        type=float,
        nargs="?",
        const=CLOCK_HZ,
        default=0.0,
        metavar="HZ",
        help=f"publish /clock from the bag's log time at HZ (default {CLOCK_HZ:g} Hz when given without a value)",
    )
    p.add_argument(
        "-m", "--remap", nargs="+", default=[], metavar="FROM:=TO", help="publish topic FROM of the bag on TO"
    )
    p.add_argument("--start-offset", type=float, default=0.0, metavar="S", help="skip the first S seconds of the bag")
    p.add_argument(
        "--delay", type=float, default=0.0, metavar="S", help="wait S seconds after creating the publishers (discovery)"
    )
    p.add_argument(
        "--wait-for-subscribers",
        type=float,
        nargs="?",
        const=15.0,
        default=0.0,
        metavar="TIMEOUT",
        help="wait until every topic has a subscriber (up to TIMEOUT s)",
    )
    p.add_argument("--qos-depth", type=int, default=1000, help="keep-last depth of the publishers")
    return p


def _fail(msg: str, code: int = 1) -> int:
    print(f"error: {msg}", file=sys.stderr, flush=True)
    return code


def select_topics(names, topics=None, exclude_topics=None, exclude_regex=None, regex=None) -> list[str]:
    """The bag's topic names to replay: ``topics`` and those ``regex`` matches (all if neither
    is given), less ``exclude_topics`` and those ``exclude_regex`` matches. Regular expressions
    match anywhere in the name (re.search, as rosbag2). Raises BagError naming a requested
    topic the bag does not have."""
    names = list(names)
    if topics or regex:
        unknown = [t for t in topics or [] if t not in names]
        if unknown:
            raise BagError(f"no topic {', '.join(unknown)} in the bag; it has " + ", ".join(sorted(names)))
        inc = re.compile(regex) if regex else None
        names = [t for t in names if t in (topics or []) or (inc and inc.search(t))]
    rx = re.compile(exclude_regex) if exclude_regex else None
    return [t for t in names if t not in (exclude_topics or []) and not (rx and rx.search(t))]


def _select(summary, opts) -> tuple[list, list[str]]:
    """The bag's channels to replay, and notes for the user."""
    notes = []
    by_topic = {t.topic: t for t in summary.topics}
    try:
        names = select_topics(by_topic, opts.topics, opts.exclude_topics, opts.exclude_regex, opts.regex)
    except BagError as exc:
        raise BagError(f"{summary.path}: {exc}") from None
    chosen = [by_topic[t] for t in names]
    if opts.clock and "/clock" in names:
        chosen = [t for t in chosen if t.topic != "/clock"]
        notes.append("the recorded /clock is left out (--clock publishes it from the log time)")
    return chosen, notes


class _Control:
    """Pause and resume services of the replay node (std_srvs/srv/Trigger)."""

    def __init__(self, node, pacer_ref) -> None:
        from std_srvs.srv import Trigger

        self.node, self.pacer_ref = node, pacer_ref
        for name, fn in (("pause", self._pause), ("resume", self._resume), ("toggle_paused", self._toggle)):
            node.create_service(Trigger, f"~/{name}", fn)

    def _answer(self, response, changed: bool, what: str):
        response.success = changed
        response.message = what if changed else f"already {what}"
        print(f"replay: {response.message}", flush=True)
        return response

    def _pause(self, _req, response):
        return self._answer(response, self.pacer_ref[0].pause(time.monotonic()), "paused")

    def _resume(self, _req, response):
        return self._answer(response, self.pacer_ref[0].resume(time.monotonic()), "playing")

    def _toggle(self, req, response):
        return (self._resume if self.pacer_ref[0].paused else self._pause)(req, response)


def _idle(node, seconds: float) -> None:
    """Wait up to ``seconds``, serving the pause/resume services meanwhile."""
    import rclpy

    rclpy.spin_once(node, timeout_sec=max(0.0, seconds))


def _play(opts, summary, node, pubs, clock_pub, clock_cls, pacer_ref, paused: bool) -> int:
    """One pass over the selection; returns the number of messages published."""
    from mcap.reader import make_reader

    start_ns = summary.start_ns + int(opts.start_offset * 1e9)
    clock_period = 1.0 / opts.clock if opts.clock else None
    sent = 0

    def publish_clock(ns: int) -> None:
        _publish_clock(clock_pub, clock_cls, ns)

    with open(summary.path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        pacer = pacer_ref[0] = Pacer(start_ns, opts.rate, time.monotonic(), paused)
        next_tick = time.monotonic()
        try:
            for _schema, channel, message in reader.iter_messages(
                topics=list(pubs), start_time=start_ns, log_time_order=True
            ):
                while True:
                    now = time.monotonic()
                    if clock_period and now >= next_tick:
                        publish_clock(min(pacer.bag_now(now), message.log_time))
                        next_tick += clock_period * max(1, int((now - next_tick) / clock_period))
                    target = pacer.wall_of(message.log_time)
                    if now >= target:
                        break
                    wake = min(target, next_tick) if clock_period else target
                    _idle(node, min(wake - now, 0.05))
                if clock_period:
                    publish_clock(message.log_time)
                data = message.data
                pubs[channel.topic].publish(data if isinstance(data, bytes) else bytes(data))
                sent += 1
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # noqa: BLE001 - damaged data inside the file
            detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise BagError(
                f"{summary.path}: damaged data after {sent} messages ({detail}); " + repair_hint(summary.path)
            ) from None
    return sent


def _publish_clock(pub, cls, ns: int) -> None:
    msg = cls()
    msg.clock.sec, msg.clock.nanosec = divmod(ns, 1_000_000_000)
    pub.publish(msg)


def _wait_before_start(opts, summary, node, pubs, clock_pub, clock_cls) -> None:
    """Wait for subscribers (up to --wait-for-subscribers s), then --delay s; meanwhile /clock
    (if on) holds the start time so sim-time nodes are at the bag's time before any data."""
    start_ns = summary.start_ns + int(opts.start_offset * 1e9)
    period = 1.0 / opts.clock if opts.clock else 0.05
    waiting_until = time.monotonic() + opts.wait_for_subscribers
    while time.monotonic() < waiting_until and any(p.get_subscription_count() == 0 for p in pubs.values()):
        if clock_pub is not None:
            _publish_clock(clock_pub, clock_cls, start_ns)
        _idle(node, period)
    delay_until = time.monotonic() + opts.delay
    while True:
        if clock_pub is not None:
            _publish_clock(clock_pub, clock_cls, start_ns)
        left = delay_until - time.monotonic()
        if left <= 0:
            break
        _idle(node, min(period, left))


def _graceful_sigterm(*_):
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from tiltwing_common.ros import apply_ros_env_defaults

    from .topic_tools import import_message_class, qos_from_dict

    argv = list(sys.argv if argv is None else argv)
    prog = os.path.basename(argv[0]) if argv else "replay"
    # the ROS arguments start at --ros-args; rclpy's remove_ros_args would also take the
    # FROM:=TO of --remap for (deprecated) rcl remap rules
    cut = argv.index("--ros-args") if "--ros-args" in argv else len(argv)
    opts = build_parser(argparse.ArgumentParser(prog=prog)).parse_args(argv[1:cut])
    if not opts.rate > 0:
        return _fail(f"--rate must be > 0 (got {opts.rate:g})", 2)
    if opts.clock < 0:
        return _fail(f"--clock must be > 0 Hz (got {opts.clock:g})", 2)
    try:
        remaps = parse_remaps(opts.remap)
        for rx in (opts.regex, opts.exclude_regex):
            if rx:
                re.compile(rx)
    except ValueError as exc:  # re.error is a ValueError
        return _fail(str(exc), 2)
    try:
        summary = read_summary(opts.bag, with_metadata=False)
        chosen, notes = _select(summary, opts)
    except BagError as exc:
        return _fail(str(exc))
    if opts.start_offset < 0 or opts.start_offset * 1e9 > summary.end_ns - summary.start_ns:
        return _fail(f"--start-offset {opts.start_offset:g} s is outside the bag's {summary.duration_s:.3f} s", 2)
    classes = {}
    for t in chosen:
        try:
            classes[t.topic] = import_message_class(t.type_name)
        except LookupError as exc:
            notes.append(f"skipping {t.topic}: {exc}")
    if not classes:
        return _fail(f"{summary.path}: nothing to replay (no topic with an installed type)")

    apply_ros_env_defaults()
    # only the ROS arguments to rcl: a FROM:=TO outside --ros-args is a (deprecated) rcl remap
    rclpy.init(args=[prog, *argv[cut:]], signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGTERM, _graceful_sigterm)
    signal.signal(signal.SIGINT, signal.default_int_handler)  # even when started with SIGINT ignored
    node = rclpy.create_node("replay", start_parameter_services=False)
    status = 0
    try:
        from rclpy.duration import Duration
        from rosgraph_msgs.msg import Clock

        pubs = {}
        for t in chosen:
            if t.topic in classes:
                profiles = yaml.safe_load(t.metadata.get("offered_qos_profiles") or "[]") or [{}]
                pubs[t.topic] = node.create_publisher(
                    classes[t.topic], remaps.get(t.topic, t.topic), qos_from_dict(profiles[0], opts.qos_depth)
                )
        clock_pub = node.create_publisher(Clock, "/clock", 10) if opts.clock else None
        for n in notes:
            print(f"replay: {n}", file=sys.stderr, flush=True)
        pacer_ref = [None]
        _Control(node, pacer_ref)
        _wait_before_start(opts, summary, node, pubs, clock_pub, Clock)
        print(
            f"replay: {summary.path}: {len(pubs)} topics, {summary.duration_s:.3f} s "
            f"at rate {opts.rate:g}{' (loop)' if opts.loop else ''}"
            + (" (paused: call /replay/resume)" if opts.start_paused else ""),
            flush=True,
        )
        paused = opts.start_paused
        while True:
            sent = _play(opts, summary, node, pubs, clock_pub, Clock, pacer_ref, paused)
            paused = False
            for pub in pubs.values():  # reliable subscribers get the last messages too
                pub.wait_for_all_acked(Duration(seconds=2.0))
            print(f"replay: published {sent} messages", flush=True)
            if not opts.loop:
                break
    except KeyboardInterrupt:
        pass
    except BagError as exc:
        status = _fail(str(exc))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())
