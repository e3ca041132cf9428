"""``tiltwing launch``: start the whole graph, each node its own process, and stop it cleanly.

Starts the recorder first (so it misses nothing), then fdm, controller, command_filter,
active_stick and the chosen pilot, each with its parameter file from ``params/``; waits until
every graph topic has its publisher; prints where logs and the bag go; reports progress; and on
Ctrl-C, SIGTERM or SIGHUP (the terminal closed; later messages go to ``logs/launch.log``), or when
the scripted mission ends, stops the nodes in order, the fdm first (time stops), then the pilot, the recorder last so its bag is
finished, leaving no process behind. Exits 0 after such a stop and non-zero, naming the node, when
a node dies. With ``--single-process`` every node but the recorder runs in one process and one
executor (tiltwing_tools.graph_process), with the same parameters.

The bag is a rosbag2 bag folder, ``<run>/bag/`` (``metadata.yaml`` and ``bag_0.mcap``).

The nodes, their parameter files and parameters come from tiltwing_tools.graph_description, which
``ros2 launch tiltwing_tools tiltwing.launch.py`` builds from too. The launch arguments of that
file are accepted here as well, ``name:=value`` beside the options: ``pilot:=``, ``mode:=``,
``record:=true|false``, ``rate_hz:=``, ``namespace:=``, ``mission:=``, ``out:=``
(``tiltwing launch pilot:=keyboard mode:=realtime``).

No orphans: every node process gets the launcher's pid (``TILTWING_LAUNCHER_PID``) and asks the
kernel for a SIGTERM when its parent dies (tiltwing_common.ros.follow_launcher), so a launcher
that is killed in any way, SIGKILL included, takes its nodes with it within moments (the recorder
still finishes its bag).

No cross-talk: before it starts a node the launcher looks at its DDS domain for
:data:`DISCOVERY_WAIT_S` and refuses to start (exit status 3) if it finds another graph there:
a node in the launch's namespace with one of the graph's node names, or any node publishing
one of :data:`GRAPH_TOPICS` in that namespace. A graph under another namespace
(``--namespace``) is no cross-talk: its topics, /clock and /tf included, are its own.
The message names them and says how to run beside them (another ``ROS_DOMAIN_ID``). The launcher
does not move to a free domain by itself: the user's ``tiltwing topic`` and ``bag`` commands in
other terminals would then look at a different graph than the one they think of.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import struct
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from tiltwing_common.params import find_params_dir, installed_params_view, workspace_params_dir
from tiltwing_common.ros import apply_ros_env_defaults

from .graph_description import (
    PILOT_PACKAGES,  # noqa: F401  (re-exported: the graph's pilots are named here too)
    PILOTS,
    NodeDescription,
    default_run_dir,
    describe_graph,
    graph_topic,
    is_launch_argument,
    launch_argv,
    namespace_prefix,
    options_from_args,
    ros_arguments,
)
from .processes import ManagedProcess, NodeSpec

GRAPH_TOPICS = [
    "/fdm/state",
    "/fcs/command",
    "/fcs/actuator_command",
    "/pilot/stick",
    "/pilot/hand",
    "/force_feedback/cue",
    "/fcs/status",
    "/clock",
]
# the node names of a graph (a node of another graph with one of these names is cross-talk)
GRAPH_NODE_NAMES = {
    *PILOTS.values(),
    "active_stick",
    "command_filter",
    "controller",
    "state_publisher",
    "recorder",
    "tiltwing_launch",
}
# s: how long the launcher listens to its domain before it starts anything; DDS participants on
# one machine announce themselves at once, so an existing graph is seen within a fraction of this
DISCOVERY_WAIT_S = 1.5
DISCOVERY_SETTLE_S = 0.5
REFUSED = 3  # exit status: another graph on the domain
# stop order: the fdm first (simulation time ends: in lockstep, a loop that stepped on while its
# pilot, stick or filter stopped fell back to the latest input on every state, and every run's log
# ended in such warnings), then the source of inputs, the recorder last
STOP_ORDER = [
    "fdm",
    "pilot",
    "station",
    "active_stick",
    "command_filter",
    "controller",
    "state_publisher",
    "graph",
    "recorder",
]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--pilot",
        choices=sorted(PILOTS),
        default="scripted",
        help="pilot source (default: scripted, the paper mission; recorded: the hand "
        "recording given with --hand, see tiltwing refly)",
    )
    p.add_argument(
        "--hand",
        type=Path,
        default=None,
        metavar="CSV",
        help="hand recording for --pilot recorded (pilot_interface.recorded_pilot; the run "
        "ends when it has been flown to its end)",
    )
    p.add_argument(
        "--mission",
        type=Path,
        default=None,
        help="mission script for the scripted pilot (default: params/missions/paper_mission.yaml)",
    )
    p.add_argument(
        "--stick",
        choices=["virtual", "evdev"],
        default="virtual",
        help="active-stick backend (default: virtual stick model)",
    )
    p.add_argument(
        "--mode",
        choices=["lockstep", "realtime"],
        default="lockstep",
        help="lockstep: as fast as the graph allows, deterministic; realtime: wall-clock paced",
    )
    p.add_argument("--rate-hz", type=float, default=100.0, help="integration and control rate, Hz (default 100)")
    p.add_argument(
        "--keep-running",
        action="store_true",
        help="scripted pilot: after the last segment keep the graph running, the pilot holding "
        "that segment's input (the paper mission: landed), until --duration or Ctrl-C, "
        "instead of ending the run",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="stop after S seconds of simulation time: the fdm steps no further (its end_s), so "
        "the bag ends on the state at S (default: until the mission ends or Ctrl-C)",
    )
    p.add_argument("--out", type=Path, default=None, help="run folder for logs and bag (default: runs/<date-time>)")
    p.add_argument("--no-record", action="store_true", help="do not start the recorder")
    p.add_argument(
        "--namespace",
        default="",
        metavar="NS",
        help="run the whole graph under namespace NS (-r __ns:=/NS; /tf, /tf_static and /clock "
        "remapped into it; the bag holds /NS topics only), so graphs of other namespaces can "
        "run beside it in one ROS_DOMAIN_ID (the pilot station of --live or --pilot browser "
        "serves /NS; give each graph's station its own ports in params/station.yaml)",
    )
    p.add_argument("--params-dir", type=Path, default=None, help="folder of the parameter files (default: params/)")
    p.add_argument(
        "--startup-timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="wall seconds to wait for every node's topics (default 60)",
    )
    p.add_argument(
        "--single-process",
        action="store_true",
        help="run pilot, active_stick, command_filter, controller and fdm in one process "
        "with one executor (faster); the recorder keeps its own process",
    )
    p.add_argument(
        "--live",
        action="store_true",
        help="also start the pilot station (tiltwing_station): the graph over the Foxglove "
        "WebSocket protocol on ws://127.0.0.1:8765 and the PFD on http://127.0.0.1:8080 "
        "(params/station.yaml); --pilot browser starts it anyway, as the pilot",
    )
    p.add_argument(
        "--realtime-priority",
        type=int,
        default=REALTIME_PRIORITY,
        metavar="P",
        help=f"--mode realtime: run the loop's nodes ({', '.join(LOOP_NODES)}) at SCHED_FIFO priority P "
        f"where the OS permits it (root, CAP_SYS_NICE or RLIMIT_RTPRIO); 0 = time-shared (default {REALTIME_PRIORITY})",
    )
    p.add_argument(
        "--quiet",
        action="store_true",
        help="no progress lines (with --pilot keyboard the pilot's own status line replaces them)",
    )


@dataclass
class LaunchResult:
    status: int  # 0 on success
    run_dir: Path
    bag: Path | None
    reason: str
    sim_time_s: float
    wall_time_s: float


def node_spec(n: NodeDescription) -> NodeSpec:
    """The NodeSpec (process) of one node of the graph description."""
    return NodeSpec(
        n.name, n.package, n.executable, list(n.param_files), ros_arguments(n), list(n.arguments), ends_run=n.ends_run
    )


def graph_specs(opts, params_dir: Path, run_dir: Path) -> list[NodeSpec]:
    """The node processes of one run, in start order, from the shared graph description
    (tiltwing_tools.graph_description, which launch/tiltwing.launch.py builds from too)."""
    try:
        nodes = describe_graph(options_from_args(opts), params_dir, run_dir)
    except ValueError as err:
        raise SystemExit(f"error: {err}") from None
    return [node_spec(n) for n in nodes]


def cdr_header_stamp_s(data: bytes) -> float:
    """header.stamp (s) of a serialized message whose first field is a std_msgs/Header: after
    the 4-byte CDR encapsulation header come stamp.sec (int32) and stamp.nanosec (uint32), in the
    byte order the encapsulation names (second byte 1: little endian)."""
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec + 1e-9 * nanosec


@dataclass
class GraphProcessSpec(NodeSpec):
    """The nodes of ``nodes`` (NodeSpecs) in one process (tiltwing_tools.graph_process)."""

    nodes: list = None

    def argv(self) -> list[str]:
        listing = [{"name": n.name, **graph_process_entry(n.ros_args)} for n in self.nodes]
        argv = [sys.executable, "-m", "tiltwing_tools.graph_process", json.dumps(listing), "--ros-args"]
        for n in self.nodes:
            for p in n.params:
                argv += ["--params-file", str(p)]
        return argv


def graph_process_entry(ros_args: list[str]) -> dict:
    """A node's ROS arguments as tiltwing_tools.graph_process takes them: ``params`` {name: value}
    of its ``-p name:=value`` pairs (YAML values, as rcl reads them) and ``remaps`` [[from, to]]
    of its ``-r from:=to`` pairs. ValueError for any other argument (a namespace, ``__ns``, is
    refused before: the graph process takes none)."""
    import yaml

    params, remaps = {}, []
    for flag, arg in zip(ros_args[::2], ros_args[1::2]):
        src, _, value = arg.partition(":=")
        if flag in ("-p", "--param"):
            params[src] = yaml.safe_load(value)
        elif flag in ("-r", "--remap") and not src.startswith("__"):
            remaps.append([src, value])
        else:
            raise ValueError(f"graph process: unsupported ROS argument {flag} {arg}")
    return {"params": params, "remaps": remaps}


def single_process_specs(specs: list[NodeSpec]) -> list[NodeSpec]:
    """The recorder and the station (if any) as they are, every other node in one graph process."""
    rec = [s for s in specs if s.name in ("recorder", "station")]
    nodes = [s for s in specs if s.name not in ("recorder", "station")]
    return rec + [
        GraphProcessSpec(
            "graph", "tiltwing_tools", "graph_process", nodes=nodes, ends_run=any(n.ends_run for n in nodes)
        )
    ]


class _Stop(Exception):
    pass


class _Refused(_Stop):
    pass


def other_graph_nodes(node, wait_s: float = DISCOVERY_WAIT_S, namespace: str = "") -> list[str]:
    """The nodes of another graph on this node's DDS domain, each as ``/name`` with what gives it
    away: nodes named like ours (GRAPH_NODE_NAMES) and nodes that publish one of GRAPH_TOPICS.
    Listens ``wait_s`` (wall s); once something is found, on until the list has not grown for
    :data:`DISCOVERY_SETTLE_S` (DDS reports a graph's nodes one by one), at most ``wait_s``
    more. ``node`` itself is left out. Only the graph names under ``namespace`` count."""
    import rclpy

    own = (node.get_name(), node.get_namespace())

    def look() -> dict[str, list[str]]:
        found: dict[str, list[str]] = {}
        for name, ns in node.get_node_names_and_namespaces():
            if (name, ns) != own and name in GRAPH_NODE_NAMES and ns == (namespace_prefix(namespace) or "/"):
                found.setdefault(ns.rstrip("/") + "/" + name, []).append("a graph node name")
        for topic in (graph_topic(t, namespace) for t in GRAPH_TOPICS):
            for info in node.get_publishers_info_by_topic(topic):
                if (info.node_name, info.node_namespace) != own:
                    key = (
                        info.node_namespace.rstrip("/") + "/" + info.node_name
                        if info.node_name != "_NODE_NAME_UNKNOWN_"  # its name not yet known
                        else "a node DDS has not named yet"
                    )
                    found.setdefault(key, []).append(f"publishes {topic}")
        return found

    t0 = time.monotonic()
    found: dict[str, list[str]] = {}
    grew_at = t0
    while True:
        rclpy.spin_once(node, timeout_sec=0.05)
        now = time.monotonic()
        latest = look()
        if len(latest) > len(found):
            found, grew_at = latest, now
        if now - t0 >= wait_s and (not found or now - grew_at >= DISCOVERY_SETTLE_S or now - t0 >= 2 * wait_s):
            break
    return [f"{k} ({', '.join(v)})" for k, v in sorted(found.items())]


def _hang_up_output(log_path: Path) -> None:
    """After a hang-up the terminal is gone: send this process's stdout and stderr to a log."""
    try:
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    except OSError:
        fd = os.open(os.devnull, os.O_WRONLY)
    for std in (1, 2):
        os.dup2(fd, std)
    os.close(fd)


REALTIME_PRIORITY = 10
# the nodes each state passes through in real time (and the single-process graph that holds them)
LOOP_NODES = ("fdm", "active_stick", "command_filter", "controller", "graph")


def realtime_loop(procs: dict, specs: list[NodeSpec], priority: int) -> str:
    """Put every thread of the loop's node processes (:data:`LOOP_NODES`) under SCHED_FIFO at
    ``priority`` (threads they start later inherit it); a line saying what was done.

    Why: in real time the fdm's late ticks were waits on the run queue: runnable, with the CPU
    given to other time-shared processes, among them the nodes each of its states wakes
    (docs/performance.md). A plant alone at real-time priority would run on with a starved
    controller, so the whole loop gets it; the recorder, station, pilot and state publisher stay
    time-shared (they are not waited for)."""
    done, refused = [], ""
    for spec in specs:
        if spec.name not in LOOP_NODES or _role(spec) not in procs:
            continue
        pid = procs[_role(spec)].proc.pid
        try:
            tids = [int(t) for t in os.listdir(f"/proc/{pid}/task")]
            for tid in tids:
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
        except (OSError, AttributeError) as exc:
            refused = f"{type(exc).__name__}: {exc}"
            break
        done.append(spec.name)
    if refused:
        return f"[launch] the loop stays time-shared (SCHED_FIFO not permitted here: {refused})"
    return f"[launch] SCHED_FIFO priority {priority} for {', '.join(done)}"


def _role(spec: NodeSpec) -> str:
    return (
        "pilot"
        if spec.pkg == "pilot_interface" or (spec.exe == "station" and "pilot:=true" in spec.ros_args)
        else spec.name
    )


def run(opts, progress=None) -> LaunchResult:
    """Launch, supervise and stop the graph; ``progress(state_msg)`` is called on new states."""
    apply_ros_env_defaults()
    run_dir = Path(opts.out or default_run_dir())
    if opts.params_dir:
        params_dir = Path(opts.params_dir)
    elif workspace_params_dir() is not None:
        params_dir = Path(find_params_dir())
    else:  # an installed workspace without its sources: each file from its package's share/<pkg>/config
        try:
            params_dir = Path(installed_params_view(run_dir / "params"))
        except FileNotFoundError as exc:
            raise SystemExit(f"error: {exc}; give the parameter files with --params-dir") from None
    specs = graph_specs(opts, params_dir, run_dir)
    for spec in specs:
        for p in spec.params:
            if not Path(p).is_file():
                raise SystemExit(f"error: parameter file {p} not found")
    if getattr(opts, "single_process", False):
        if getattr(opts, "namespace", ""):
            raise SystemExit("error: --namespace is not supported with --single-process (the graph process takes none)")
        specs = single_process_specs(specs)
    bag = None if opts.no_record else run_dir / "bag"
    if bag is not None and bag.exists():
        raise SystemExit(f"error: {bag} exists already; choose another run folder (--out)")

    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message

    from tiltwing_msgs.msg import AircraftState

    def on_signal(signum, frame):
        if signum == signal.SIGHUP:
            _hang_up_output(run_dir / "logs" / "launch.log")
        raise _Stop({signal.SIGINT: "interrupted", signal.SIGHUP: "hung up"}.get(signum, "terminated"))

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    procs: dict[str, ManagedProcess] = {}
    rclpy.init(args=[], signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    namespace = getattr(opts, "namespace", "") or ""
    node = rclpy.create_node("tiltwing_launch", namespace=namespace_prefix(namespace) or None)
    last = {"t": 0.0, "raw": None}

    def on_state(data: bytes):
        # raw CDR: only the stamp is read here; the message is decoded for a progress line
        last["t"], last["raw"] = cdr_header_stamp_s(data), data

    node.create_subscription(
        AircraftState,
        graph_topic("/fdm/state", namespace),
        on_state,
        QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT),
        raw=True,
    )
    t_wall0 = time.monotonic()
    status, reason = 0, "stopped"
    try:
        others = other_graph_nodes(node, namespace=namespace)
        if others:
            domain = os.environ.get("ROS_DOMAIN_ID", "") or "0"
            raise _Refused(
                f"ROS_DOMAIN_ID {domain} already holds another graph: {'; '.join(others)}. "
                "Stop that graph first, or run this one beside it under another namespace "
                "(tiltwing launch --namespace <ns> ...) or in another domain (ROS_DOMAIN_ID=<n> tiltwing launch ...)"
            )
        (run_dir / "logs").mkdir(parents=True, exist_ok=True)
        print(
            f"[launch] run folder {run_dir}\n[launch] logs in {run_dir / 'logs'}"
            + (f"\n[launch] bag {bag}/ (rosbag2 bag folder: metadata.yaml, bag_0.mcap)" if bag else ""),
            flush=True,
        )
        child_env = dict(os.environ, TILTWING_LAUNCHER_PID=str(os.getpid()))
        for spec in specs:
            keyboard = (spec.pkg == "pilot_interface" or spec.name == "graph") and opts.pilot == "keyboard"
            procs[_role(spec)] = ManagedProcess(
                spec, run_dir / "logs" / f"{spec.name}.log", env=child_env, stdin_tty=keyboard
            )
            if spec.name == "recorder":
                time.sleep(0.5)
        _wait_up(node, procs, specs, opts.startup_timeout, namespace)
        if any(s.exe == "station" for s in specs):
            from tiltwing_common.params import read_params_section

            st = {
                "ws_host": "127.0.0.1",
                "ws_port": 8765,
                "http_host": "127.0.0.1",
                "http_port": 8080,
                **read_params_section(params_dir / "station.yaml", "station"),
            }
            print(
                f"[launch] pilot station: PFD http://{st['http_host']}:{st['http_port']}/ (open it in a "
                f"browser), Foxglove ws://{st['ws_host']}:{st['ws_port']}",
                flush=True,
            )
        if opts.mode == "realtime" and getattr(opts, "realtime_priority", 0) > 0:
            print(realtime_loop(procs, specs, opts.realtime_priority), flush=True)
        os.nice(10)  # this process only watches progress: the loop's nodes get the CPU first
        print(
            f"[launch] graph up after {time.monotonic() - t_wall0:.1f} s: "
            + ", ".join(f"{s.name} (pid {procs[_role(s)].proc.pid})" for s in specs),
            flush=True,
        )
        next_report = 0.0
        while True:
            # sample the newest state 20 times a second (depth 1 keeps only the newest), rather
            # than waking for each of the fdm's states
            time.sleep(0.05)
            rclpy.spin_once(node, timeout_sec=0.0)
            for spec in specs:
                rc = procs[_role(spec)].returncode
                if rc is None:
                    continue
                if spec.ends_run and rc == 0:
                    raise _Stop(f"{spec.name} finished")
                raise _Stop(f"node {spec.name} died with exit status {rc}:\n" + procs[_role(spec)].tail())
            # 1e-6 s: the fdm's last state (end_s) is the first at or after the duration, to 1e-6 of a step
            if opts.duration is not None and last["t"] >= opts.duration - 1e-6:
                raise _Stop(f"reached {opts.duration:g} s of simulation time")
            if last["raw"] is not None and last["t"] >= next_report:
                if progress:
                    progress(deserialize_message(last["raw"], AircraftState))
                next_report = last["t"] + 10.0
    except _Refused as refused:
        status, reason, bag = REFUSED, str(refused), None
    except _Stop as stop:
        reason = str(stop)
        if reason.startswith("node "):
            status = 1  # Ctrl-C and SIGTERM are the normal way to end a run: status 0
    finally:
        for s in old:
            signal.signal(s, signal.SIG_IGN)
        if procs:
            # a new line first: the keyboard pilot's status line may stand unfinished on the terminal
            _say(("\n" if opts.pilot == "keyboard" else "") + f"[launch] stopping ({reason.splitlines()[0]})")
        for role in STOP_ORDER:
            if role in procs:
                rc = procs[role].stop(grace_s=10.0 if role == "recorder" else 5.0)
                if rc not in (0, -2, 130, None) and status == 0 and not procs[role].spec.ends_run:
                    _say(f"[launch] {role} exited with status {rc} on stop")
        node.destroy_node()
        rclpy.try_shutdown()
        for s, h in old.items():
            signal.signal(s, h)
    if status == REFUSED:
        _say(f"[launch] refusing to start: {reason}", sys.stderr)
    elif status == 1:
        _say(f"[launch] FAILED: {reason}", sys.stderr)
    return LaunchResult(status, run_dir, bag, reason, last["t"], time.monotonic() - t_wall0)


def _say(text: str, stream=None) -> None:
    """Print a line; a stream that is gone (a hung-up terminal) does not stop the shutdown."""
    try:
        print(text, file=stream or sys.stdout, flush=True)
    except OSError:
        pass


def _wait_up(node, procs, specs, timeout_s: float, namespace: str = "") -> None:
    import rclpy

    needed = [
        graph_topic(t, namespace)
        for t in ("/fdm/state", "/fcs/command", "/fcs/actuator_command", "/pilot/stick", "/pilot/hand")
    ]
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.1)
        for spec in specs:
            rc = procs[_role(spec)].returncode
            if rc is not None:
                raise _Stop(
                    f"node {spec.name} died with exit status {rc} during start-up:\n" + procs[_role(spec)].tail()
                )
        if all(node.count_publishers(t) > 0 for t in needed):
            return
    missing = [t for t in needed if node.count_publishers(t) == 0]
    raise _Stop(f"node graph did not come up within {timeout_s:g} s; no publisher on {', '.join(missing)}")


def print_progress(msg) -> None:
    t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
    phase = {0: "hover", 1: "transition", 2: "cruise"}.get(msg.phase, "?")
    import math

    print(
        f"[sim {t:7.1f} s] {phase:10s} h {msg.altitude_m:7.1f} m  v_x {msg.v_c_mps.x:6.1f} m/s  "
        f"phi {math.degrees(msg.euler_rad.x):6.1f} deg  psi {math.degrees(msg.euler_rad.z):7.1f} deg",
        flush=True,
    )


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing launch", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    add_arguments(p)
    argv = sys.argv[1:] if argv is None else list(argv)
    if any(is_launch_argument(a) for a in argv):
        try:
            argv = launch_argv(argv)  # name:=value, as ros2 launch takes them
        except ValueError as err:
            p.error(str(err))
    opts = p.parse_args(argv)
    # the keyboard pilot draws its own status line (with the flight state) on this terminal:
    # progress lines of the launcher would break it
    quiet = opts.quiet or opts.pilot == "keyboard"
    result = run(opts, progress=None if quiet else print_progress)
    if result.status == REFUSED:
        return result.status
    _say(
        f"[launch] {result.sim_time_s:.1f} s simulated in {result.wall_time_s:.1f} s wall"
        + (f"; bag {result.bag}" if result.bag else "")
    )
    return result.status


if __name__ == "__main__":
    sys.exit(main())
