"""The messaging floor of the whole lockstep graph: its processes and topics, no work at all.

Each role of `tiltwing launch` (fdm, scripted pilot, active stick, command filter, controller,
recorder, launch watcher) is a process with the same subscriptions, publishers, message types and
QoS as the real node, on the same executor (EventsExecutor; the recorder on the DrainingExecutor,
the watcher polling a best-effort depth-1 reader 20 times a second). A role relays pre-serialized
default messages (no math) as soon as it holds every input of the step, exactly where the real
node would publish; by default it neither decodes what it takes nor encodes what it sends, and
``--take``/``--publish`` (or ``--compare-take``, side by side) measure what converting costs:

    fdm      /fcs/actuator_command -> /fdm/state + /clock (+ /fdm/odom and /tf every 5th step;
             /tf only where tf2_msgs is installed, as in the fdm node)
    pilot    /fdm/state -> /pilot/hand            stick  /fdm/state -> /pilot/stick + /force_feedback/cue
    filter   /fdm/state + /pilot/stick -> /fcs/command
    controller /fdm/state + /fcs/command -> /fcs/actuator_command + /fcs/status
    recorder every topic above (counts only)     watcher /fdm/state, sampled at 20 Hz

The recorder and the watcher always take raw bytes, as theirs do. So the real-time factor at
100 Hz bounds the real graph's from above on this machine, and leaving roles out
(``--without recorder,watcher,pilot``, or ``--compare``) shows what each costs. CPU per step is
summed over every role's process (utime + stime from /proc over the timed steps).

    source scripts/env.sh && python bench/dds_graph_floor.py [--steps 3000] [--compare] [--compare-take]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

ROLES = ("fdm", "pilot", "stick", "filter", "controller", "recorder", "watcher")
OPTIONAL = ("pilot", "recorder", "watcher")
# topic -> message type (module, class) as in the real graph
TOPICS = {
    "/fdm/state": ("tiltwing_msgs.msg", "AircraftState"),
    "/clock": ("rosgraph_msgs.msg", "Clock"),
    "/fdm/odom": ("nav_msgs.msg", "Odometry"),
    "/tf": ("tf2_msgs.msg", "TFMessage"),
    "/pilot/hand": ("tiltwing_msgs.msg", "PilotHand"),
    "/pilot/stick": ("tiltwing_msgs.msg", "Inceptor"),
    "/force_feedback/cue": ("tiltwing_msgs.msg", "ForceFeedbackCue"),
    "/fcs/command": ("tiltwing_msgs.msg", "FcsCommand"),
    "/fcs/actuator_command": ("tiltwing_msgs.msg", "ActuatorCommand"),
    "/fcs/status": ("tiltwing_msgs.msg", "ControllerStatus"),
}
WARMUP_STEPS = 200
try:  # as in the fdm node: no /tf where tf2_msgs is not installed
    import tf2_msgs.msg  # noqa: F401
except ImportError:
    del TOPICS["/tf"]


def _type(topic: str):
    import importlib

    mod, cls = TOPICS[topic]
    return getattr(importlib.import_module(mod), cls)


def _decoder(take: str, cls):
    """bytes -> what the role's callback gets: the bytes ('raw'), the values of the project's
    struct codec ('codec', tiltwing_common.cdr), a rosbags typestore message ('rosbags')."""
    if take == "raw":
        return lambda data: data
    if take == "codec":
        from tiltwing_common.cdr import codec

        return codec(cls).decode
    if take == "rosbags":
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore

        from tiltwing_tools.msg_definitions import msg_text

        store = get_typestore(Stores.ROS2_JAZZY)
        name = f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"
        types = {}
        for t in (
            "ActuatorCommand",
            "ActuatorState",
            "AircraftState",
            "ControllerStatus",
            "FcsCommand",
            "ForceFeedbackCue",
            "Inceptor",
            "PilotHand",
        ):
            types.update(get_types_from_msg(msg_text(f"tiltwing_msgs/msg/{t}"), f"tiltwing_msgs/msg/{t}"))
        store.register(types)
        return lambda data: store.deserialize_cdr(data, name)
    raise ValueError(f"unknown take {take!r}")


def role_main(role: str, steps: int, roles: set[str], take: str = "raw", publish: str = "bytes") -> None:
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message

    from tiltwing_common.ros import make_executor, publisher_qos

    rclpy.init()
    node = rclpy.create_node(f"floor_{role}", start_parameter_services=role != "recorder")
    sub_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    # --publish objects: message objects (rclpy converts each); bytes: pre-serialized
    payload = {t: _type(t)() if publish == "objects" else serialize_message(_type(t)()) for t in TOPICS}
    pubs = {}

    def pub(topic: str) -> None:
        if topic not in pubs:
            pubs[topic] = node.create_publisher(_type(topic), topic, publisher_qos())

    def send(*topics: str) -> None:
        for t in topics:
            pubs[t].publish(payload[t])

    def sub(topic: str, callback, qos=sub_qos) -> None:
        cls = _type(topic)
        if take == "objects":  # rclpy builds a message object for each delivery
            node.create_subscription(cls, topic, callback, qos)
            return
        decode = _decoder(take, cls)
        node.create_subscription(cls, topic, lambda data: callback(decode(data)), qos, raw=True)

    count = {"state": 0, "b": 0, "sent": 0}  # states seen, second inputs seen, answers sent
    done = []

    def pair(second_topic: str, *out: str):
        """A role that answers state k once the second input of step k has arrived too."""

        def on_state(_data):
            count["state"] += 1
            maybe()

        def on_second(_data):
            count["b"] += 1
            maybe()

        def maybe():
            if count["sent"] < min(count["state"], count["b"]):
                count["sent"] += 1
                send(*out)

        sub("/fdm/state", on_state)
        sub(second_topic, on_second)

    kind = "events"
    if role == "fdm":
        for t in ("/fdm/state", "/clock", "/fdm/odom", "/tf"):
            if t in TOPICS:
                pub(t)
        clock = {"n": 0}

        def on_actuator(_data):
            clock["n"] += 1
            n = clock["n"]
            if n == WARMUP_STEPS:
                print("T0", flush=True)
                clock["t0"] = time.perf_counter()
            if n == WARMUP_STEPS + steps:
                print(f"END {(time.perf_counter() - clock['t0']) / steps * 1e6:.1f}", flush=True)
                done.append(1)
                return
            send("/fdm/state", "/clock")
            if n % 5 == 0:
                send(*[t for t in ("/fdm/odom", "/tf") if t in TOPICS])

        sub("/fcs/actuator_command", on_actuator)
    elif role == "pilot":
        pub("/pilot/hand")
        sub("/fdm/state", lambda _d: send("/pilot/hand"))
    elif role == "stick":
        pub("/pilot/stick"), pub("/force_feedback/cue")
        if "pilot" in roles:
            sub("/pilot/hand", lambda _d: None)
        sub("/fcs/command", lambda _d: None)
        sub("/fdm/state", lambda _d: send("/pilot/stick", "/force_feedback/cue"))
    elif role == "filter":
        pub("/fcs/command")
        pair("/pilot/stick", "/fcs/command")
    elif role == "controller":
        pub("/fcs/actuator_command"), pub("/fcs/status")
        pair("/fcs/command", "/fcs/actuator_command", "/fcs/status")
    elif role == "recorder":
        kind = "drain"
        for t in TOPICS:
            node.create_subscription(_type(t), t, lambda _d, _i: None, sub_qos, raw=True)
    elif role == "watcher":
        node.create_subscription(
            _type("/fdm/state"),
            "/fdm/state",
            lambda _d: None,  # raw, as the launch's
            QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT),
            raw=True,
        )
    ex = make_executor(kind)
    ex.add_node(node)
    if role == "fdm":
        # wait for every role's subscription of /fdm/state, then start the chain
        readers = len(roles & {"pilot", "stick", "filter", "controller", "recorder", "watcher"})
        end = time.monotonic() + 60.0
        while (
            pubs["/fdm/state"].get_subscription_count() < readers or node.count_publishers("/fcs/actuator_command") < 1
        ) and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        time.sleep(1.0)
        send("/fdm/state", "/clock")
    while not done and rclpy.ok():
        if role == "watcher":
            time.sleep(0.05)
            ex.spin_once(timeout_sec=0.0)
        else:
            ex.spin_once(timeout_sec=0.1)
    os._exit(0)


def _cpu_s(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def floor(
    roles: set[str], steps: int = 3000, take: str = "raw", publish: str = "bytes"
) -> tuple[float, float, dict[str, float]]:
    """(wall us per step, CPU us per step summed over every process, CPU us per step of each
    role) of the graph of ``roles``; ``take``/``publish`` as the command-line options."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    me = [
        sys.executable,
        os.path.abspath(__file__),
        "--steps",
        str(steps),
        "--roles",
        ",".join(sorted(roles)),
        "--take",
        take,
        "--publish",
        publish,
    ]
    names = sorted(roles - {"fdm"}) + ["fdm"]
    procs = [
        subprocess.Popen(me + ["--role", r], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for r in names[:-1]
    ]
    fdm = subprocess.Popen(me + ["--role", "fdm"], stdout=subprocess.PIPE, text=True)
    procs.append(fdm)
    try:
        wall_us, cpu0 = None, None
        deadline = time.monotonic() + 600.0
        for line in fdm.stdout:
            if line.startswith("T0"):
                cpu0 = [_cpu_s(p.pid) for p in procs]
            elif line.startswith("END"):
                cpu1 = [_cpu_s(p.pid) for p in procs]
                wall_us = float(line.split()[1])
                break
            if time.monotonic() > deadline:
                break
    finally:
        for p in procs:
            p.kill()
            p.wait()
    if wall_us is None or cpu0 is None:
        raise RuntimeError("the graph floor did not complete (is the workspace sourced?)")
    per_role = {n: (b - a) / steps * 1e6 for n, a, b in zip(names, cpu0, cpu1)}
    return wall_us, sum(per_role.values()), per_role


TAKES = ("raw", "codec", "rosbags", "objects")


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], epilog="Roles: " + ", ".join(ROLES) + "; optional: " + ", ".join(OPTIONAL)
    )
    ap.add_argument("--steps", type=int, default=3000, help="timed lockstep steps (after 200 warm-up)")
    ap.add_argument("--without", default="", help="comma-separated optional roles to leave out")
    ap.add_argument(
        "--take",
        choices=TAKES,
        default="raw",
        help="how a role takes a message: raw bytes (default), decoded by the project's struct "
        "codec (tiltwing_common.cdr), by a rosbags typestore, or as an rclpy message object",
    )
    ap.add_argument(
        "--publish",
        choices=("bytes", "objects"),
        default="bytes",
        help="publish pre-serialized bytes (default) or message objects (rclpy converts each)",
    )
    ap.add_argument(
        "--compare",
        action="store_true",
        help="also run without the watcher, without the recorder and without the pilot, "
        "and the bare 4-process chain, side by side",
    )
    ap.add_argument(
        "--compare-take", action="store_true", help="also run every --take and --publish objects, side by side"
    )
    ap.add_argument("--role", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--roles", default="", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.role is not None:
        role_main(a.role, a.steps, set(a.roles.split(",")), a.take, a.publish)
        return 0
    without = {r.strip() for r in a.without.split(",") if r.strip()}
    bad = without - set(OPTIONAL)
    if bad:
        ap.error(f"--without: {', '.join(sorted(bad))} cannot be left out (optional: {', '.join(OPTIONAL)})")
    os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 50))
    full = set(ROLES) - without
    label = "full graph" + (f" without {', '.join(sorted(without))}" if without else "")
    configs = [(f"{label}, take {a.take}, publish {a.publish}", full, a.take, a.publish)]
    if a.compare_take:
        configs += [(f"{label}, take {t}, publish bytes", full, t, "bytes") for t in TAKES if t != a.take]
        configs += [(f"{label}, take objects, publish objects", full, "objects", "objects")]
    if a.compare:
        configs += [
            (name, set(ROLES) - leave, a.take, a.publish)
            for name, leave in (
                ("without watcher", {"watcher"}),
                ("without recorder", {"recorder"}),
                ("without pilot", {"pilot"}),
                ("chain only (fdm, stick, filter, controller)", set(OPTIONAL)),
            )
        ]
    rows = []
    for name, roles, take, publish in configs:
        print(f"  {name}: {a.steps} steps ...", file=sys.stderr, flush=True)
        rows.append((name, len(roles)) + floor(roles, a.steps, take, publish))
    print(
        "\nCPU us per step of each role, "
        + rows[0][0]
        + ": "
        + ", ".join(f"{r} {c:.0f}" for r, c in rows[0][4].items())
    )
    base = rows[0][2]
    print(
        f"\n{'graph (no work)':52s} {'procs':>5s} {'us/step':>8s} {'CPU us/step':>11s} "
        f"{'RTF @100 Hz':>11s} {'vs first':>8s}"
    )
    for name, n, wall, cpu, _ in rows:
        print(f"{name:52s} {n:5d} {wall:8.0f} {cpu:11.0f} {1e6 / (100.0 * wall):10.1f}x {base / wall:7.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
