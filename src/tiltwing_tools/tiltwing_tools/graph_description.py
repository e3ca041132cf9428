"""The node graph of one run as data: which nodes, their executables, parameter files, parameters,
remappings and which node ends the run. Pure Python (no rclpy, no launch).

Two launchers build the same graph from :func:`describe_graph`:

- ``tiltwing launch`` (tiltwing_tools.launch) turns each :class:`NodeDescription` into a
  NodeSpec (``--ros-args --params-file F -p name:=value -r from:=to``) and supervises the
  processes itself;
- ``ros2 launch tiltwing_tools tiltwing.launch.py`` (``launch/tiltwing.launch.py``) turns each
  into a ``launch_ros.actions.Node`` (``parameters=[files..., {name: value}]``,
  ``remappings=[(from, to)]``) and ends the launch when the node with ``ends_run`` exits.

The launch arguments both take (:data:`LAUNCH_ARGUMENTS`, ``name:=value``) map onto the options
of ``tiltwing launch`` (:func:`launch_argv`), so ``tiltwing launch pilot:=keyboard mode:=realtime``
and ``ros2 launch tiltwing_tools tiltwing.launch.py pilot:=keyboard mode:=realtime`` start the
same nodes with the same parameters.

Namespaces: every node names its topics relative (``fdm/state``), so ``namespace`` (``-r
__ns:=/a1``) moves the whole graph under ``/a1`` (``/a1/fdm/state``). ``/tf``, ``/tf_static``
and ``/clock`` are absolute in the nodes, as in ROS; in a namespace the graph remaps them into
it (:data:`NAMESPACED_GLOBALS`), as multi-robot ROS launches do for tf: each graph's fdm owns
its own simulation time in lockstep, so two graphs on one ``/clock`` would each step the
other's clock, and two aircraft on one ``/tf`` would both be ``odom -> base_link``. The
recorder of a namespaced graph records that namespace only, and its hold topics (lockstep
rule 6) are the namespaced names; its pilot station serves that namespace only and takes client
input on the namespaced pilot-input topics (tiltwing_station.station_node).
"""

from __future__ import annotations

import datetime as _dt
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tiltwing_common.lockstep import SENSED_STATE_TOPIC, lockstep_parameters

PILOTS = {
    "scripted": "scripted_pilot",
    "recorded": "recorded_pilot",
    "joy": "joy_pilot",
    "joystick": "joystick_pilot",
    "keyboard": "keyboard_pilot",
    "browser": "station",
}
# a pilot that is not of pilot_interface: the pilot station (the hand from the PFD page in the browser)
PILOT_PACKAGES = {"browser": "tiltwing_station"}
# pilots that fly a finite input on simulation time and exit 0 at its end (unless keep_running): the
# run ends then; in lockstep the fdm publishes no state until they listen (tiltwing_common.lockstep rule 7)
FINITE_PILOTS = ("scripted", "recorded")
STICKS = ("virtual", "evdev")
MODES = ("lockstep", "realtime")
# absolute names that a namespaced graph remaps into its namespace (module docstring says why)
NAMESPACED_GLOBALS = ("/tf", "/tf_static", "/clock")


def namespace_prefix(namespace: str) -> str:
    """``/a1`` for ``a1``, ``/a1`` or ``a1/``; ``""`` for no namespace."""
    ns = namespace.strip("/")
    return "/" + ns if ns else ""


def graph_topic(topic: str, namespace: str) -> str:
    """The fully qualified name of the graph topic ``topic`` (its name in the root namespace,
    e.g. ``/fdm/state`` or ``/clock``) in a graph run under ``namespace``."""
    return namespace_prefix(namespace) + topic


@dataclass(frozen=True)
class NodeDescription:
    """One node of the graph. ``parameters`` (name -> value, in order) are given after the
    ``param_files`` and so override them; ``arguments`` are the executable's own (non-ROS)
    command-line arguments; ``remappings`` are (from, to) name pairs."""

    name: str
    package: str
    executable: str
    param_files: tuple[Path, ...] = ()
    parameters: dict[str, Any] = field(default_factory=dict)
    remappings: tuple[tuple[str, str], ...] = ()
    arguments: tuple[str, ...] = ()
    namespace: str = ""
    ends_run: bool = False  # when this node exits 0, the run is complete


@dataclass
class GraphOptions:
    """What decides the graph (the options of ``tiltwing launch`` that reach the nodes)."""

    pilot: str = "scripted"
    mode: str = "lockstep"
    record: bool = True
    rate_hz: float = 100.0
    namespace: str = ""
    mission: Path | None = None  # scripted pilot: default params/missions/paper_mission.yaml
    hand: Path | None = None  # recorded pilot: the hand recording (CSV)
    stick: str = "virtual"
    keep_running: bool = False
    live: bool = False  # also the pilot station
    duration_s: float | None = None  # s of simulation time: the fdm's last state (its end_s)


def options_from_args(opts) -> GraphOptions:
    """GraphOptions from the argparse namespace of ``tiltwing launch``."""
    return GraphOptions(
        pilot=opts.pilot,
        mode=opts.mode,
        record=not opts.no_record,
        rate_hz=float(opts.rate_hz),
        namespace=getattr(opts, "namespace", "") or "",
        mission=opts.mission,
        hand=getattr(opts, "hand", None),
        stick=getattr(opts, "stick", "virtual"),
        keep_running=bool(getattr(opts, "keep_running", False)),
        live=bool(getattr(opts, "live", False)),
        duration_s=getattr(opts, "duration", None),
    )


def default_run_dir() -> Path:
    """``runs/<date-time>`` under $TILTWING_ROOT (else the working directory)."""
    root = Path(os.environ.get("TILTWING_ROOT", Path.cwd()))
    return root / "runs" / _dt.datetime.now().strftime("%Y%m%d-%H%M%S")


def sensors_enabled(params_dir: Path) -> bool:
    """``sensors.enabled`` of the graph's params/sensors.yaml (False where the file is absent)."""
    path = Path(params_dir) / "sensors.yaml"
    if not path.is_file():
        return False
    from tiltwing_common.params import load_params_file
    from tiltwing_fdm.sensors import PREFIX, SENSORS_SCHEMA

    return bool(load_params_file(path, SENSORS_SCHEMA)[PREFIX + "enabled"])


def fcs_state_remap(sensed: bool) -> tuple[tuple[str, str], ...]:
    """With sensors on, the flight control system's nodes (stick, command filter, controller) read
    the sensed state: their ``fdm/state`` remapped to ``fdm/sensed_state`` (relative names, so the
    remap holds in a namespace); with sensors off, none."""
    return (("fdm/state", SENSED_STATE_TOPIC.lstrip("/")),) if sensed else ()


def namespaced_params_file(path: Path, ns: str, run_dir: Path) -> Path:
    """A copy of the parameter file ``path`` for a graph under namespace ``ns``, in
    ``run_dir/params-<ns>/``: each plain node section (``fdm:``) becomes the fully qualified
    ``/<ns>/fdm:``, since rcl applies a plain section to the root node ``/fdm`` only (a namespaced
    node would run on its schema's defaults); sections that already start with ``/`` (``/**/station``)
    stay as they are."""
    import yaml

    path = Path(path)
    doc = yaml.safe_load(path.read_text()) or {}
    if not isinstance(doc, dict):
        return path  # not a parameter file: the node's own check reports it
    out = {(k if str(k).startswith("/") else f"/{ns}/{k}"): v for k, v in doc.items()}
    target = Path(run_dir) / f"params-{ns.replace('/', '_')}" / path.name
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(f"# {path} for the namespace /{ns} (tiltwing_tools.graph_description)\n" + yaml.safe_dump(out))
    return target


def describe_graph(o: GraphOptions, params_dir: Path, run_dir: Path) -> list[NodeDescription]:
    """The nodes of one run, in start order: the recorder first (so it misses nothing), then the
    sources of inputs, the fdm (the clock) last, so every input exists when time starts. The
    waits and holds of the lockstep protocol (and their reasons) come from
    tiltwing_common.lockstep.lockstep_parameters. With ``sensors.enabled`` in params/sensors.yaml
    the FCS nodes read /fdm/sensed_state (:func:`fcs_state_remap`) and the recorder's hold waits
    for it too."""
    if o.pilot not in PILOTS:
        raise ValueError(f"unknown pilot {o.pilot!r}; one of {', '.join(sorted(PILOTS))}")
    if o.mode not in MODES:
        raise ValueError(f"unknown mode {o.mode!r}; one of {', '.join(MODES)}")
    params_dir = Path(params_dir)
    # a pilot that flies on simulation time is waited for at the start and by the stick (lockstep rule 7)
    sensed = sensors_enabled(params_dir)
    pilot = PILOTS[o.pilot] if o.pilot in FINITE_PILOTS else ""
    protocol = lockstep_parameters(o.mode, o.record, o.rate_hz, pilot, sensed=sensed)
    sim = {"use_sim_time": True}
    rate = {"rate_hz": float(o.rate_hz)}
    ns = o.namespace.strip("/")
    remaps = tuple((g, g.lstrip("/")) for g in NAMESPACED_GLOBALS) if ns else ()

    def node(name, pkg, exe, files, params, extra_remaps=(), **kw) -> NodeDescription:
        files = [namespaced_params_file(f, ns, run_dir) if ns else Path(f) for f in files]
        return NodeDescription(name, pkg, exe, tuple(files), dict(params), remaps + extra_remaps, namespace=ns, **kw)

    fcs_remaps = fcs_state_remap(sensed)

    nodes = []
    if o.record:
        rec_args = [
            "--output",
            str(Path(run_dir) / "bag"),
            "--params-files",
            *map(str, sorted(params_dir.glob("*.yaml"))),
        ]
        if o.mode == "lockstep":
            rec_args.append("--use-sim-time")  # log times are simulation time (the bag's timeline)
        if ns:
            rec_args += ["--regex", f"^/{ns}/"]  # this graph's topics only
        hold = protocol.get("recorder", {})
        if ns and hold:
            hold = {
                **hold,
                "hold_topic": graph_topic(hold["hold_topic"], ns),
                "hold_until": [graph_topic(t, ns) for t in hold["hold_until"]],
            }
        # nice 10: the nodes of the loop get the CPU first
        nodes.append(
            node(
                "recorder",
                "tiltwing_tools",
                "recorder",
                [],
                {"nice": 10, **hold},
                arguments=tuple(rec_args),
            )
        )
    pilot_params: dict[str, Any] = {**sim, **rate}
    if o.pilot == "scripted":
        mission = o.mission or params_dir / "missions" / "paper_mission.yaml"
        pilot_params["script_path"] = str(Path(mission).resolve())
    if o.pilot == "recorded":
        if o.hand is None:
            raise SystemExit("error: --pilot recorded needs --hand CSV (a hand recording; tiltwing refly writes one)")
        pilot_params["hand_path"] = str(Path(o.hand).resolve())
    if o.pilot in FINITE_PILOTS:
        pilot_params["exit_when_done"] = not o.keep_running
        pilot_params.update(protocol.get(PILOTS[o.pilot], {}))  # its lockstep_partners (rule 6)
    if o.pilot == "browser":
        pilot_params["pilot"] = True
    if o.live and o.pilot != "browser":
        nodes.append(node("station", "tiltwing_station", "station", [params_dir / "station.yaml"], sim))
    pilot_file = params_dir / ("station.yaml" if o.pilot == "browser" else "pilot.yaml")
    nodes += [
        node(
            PILOTS[o.pilot],
            PILOT_PACKAGES.get(o.pilot, "pilot_interface"),
            PILOTS[o.pilot],
            [pilot_file],
            pilot_params,
            ends_run=o.pilot in FINITE_PILOTS and not o.keep_running,
        ),
        # the stick steps once per state, as in the in-process chain
        node(
            "active_stick",
            "force_feedback",
            "active_stick",
            [params_dir / "force_feedback.yaml"],
            {**sim, "backend": o.stick, **rate, "trigger": "state", **protocol.get("active_stick", {})},
            fcs_remaps,
        ),
        node(
            "command_filter",
            "tiltwing_fcs",
            "command_filter",
            [params_dir / "command_filter.yaml"],
            {**sim, **protocol.get("command_filter", {})},
            fcs_remaps,
        ),
        node(
            "controller",
            "tiltwing_fcs",
            "controller",
            [params_dir / "controller.yaml", params_dir / "onboard_model.yaml"],
            {**sim, **rate, **protocol.get("controller", {})},
            fcs_remaps,
        ),
        # the aircraft for rviz/Foxglove: /tf, /tf_static, robot_description, joint_states, fdm/imu
        node("state_publisher", "tiltwing_description", "state_publisher", [params_dir / "description.yaml"], sim),
        node(
            "fdm",
            "tiltwing_fdm",
            "fdm",
            [
                params_dir / "aircraft.yaml",
                *[f for f in [params_dir / "environment.yaml", params_dir / "sensors.yaml"] if f.is_file()],
            ],
            {
                "mode": o.mode,
                **rate,
                **protocol.get("fdm", {}),
                **({"end_s": float(o.duration_s)} if o.duration_s else {}),
            },
        ),
    ]
    return nodes


def ros_value(value) -> str:
    """A parameter value as rcl reads it after ``-p name:=`` (YAML): booleans lower case, a float
    with its point (repr) so it stays a double, lists in brackets."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(ros_value(v) for v in value) + "]"
    return repr(value) if isinstance(value, float) else str(value)


def ros_arguments(n: NodeDescription) -> list[str]:
    """The ``--ros-args`` part after the parameter files: ``-p name:=value`` for each parameter,
    ``-r from:=to`` for each remapping, ``-r __ns:=NS`` for a namespace."""
    out = [a for k, v in n.parameters.items() for a in ("-p", f"{k}:={ros_value(v)}")]
    out += [a for src, dst in n.remappings for a in ("-r", f"{src}:={dst}")]
    if n.namespace:
        out += ["-r", f"__ns:={'/' + n.namespace.strip('/')}"]
    return out


# name:=value launch arguments: (option of tiltwing launch, default as text, help). record is
# the inverse of --no-record; the rest take the value as it is.
LAUNCH_ARGUMENTS = {
    "pilot": ("--pilot", "scripted", f"pilot source: {', '.join(sorted(PILOTS))}"),
    "mode": ("--mode", "lockstep", "lockstep (as fast as the graph allows, deterministic) or realtime"),
    "record": ("--no-record", "true", "true: record the run to <run>/bag (rosbag2 bag folder)"),
    "rate_hz": ("--rate-hz", "100.0", "integration and control rate, Hz"),
    "namespace": ("--namespace", "", "namespace of every node (empty: none)"),
    "mission": ("--mission", "", "scripted pilot's mission file (empty: params/missions/paper_mission.yaml)"),
    "out": ("--out", "", "run folder for logs and bag (empty: runs/<date-time>)"),
}
TRUE, FALSE = ("true", "1", "yes", "on"), ("false", "0", "no", "off")


def is_launch_argument(arg: str) -> bool:
    return ":=" in arg and not arg.startswith("-")


def launch_argv(argv: list[str]) -> list[str]:
    """``argv`` with every ``name:=value`` replaced by the option it stands for
    (``pilot:=keyboard`` -> ``--pilot keyboard``, ``record:=false`` -> ``--no-record``); an
    empty value leaves the default. Raises ValueError naming an unknown name or a bad boolean."""
    out = []
    for arg in argv:
        if not is_launch_argument(arg):
            out.append(arg)
            continue
        name, value = arg.split(":=", 1)
        if name not in LAUNCH_ARGUMENTS:
            raise ValueError(f"unknown launch argument {name!r}; known: {', '.join(LAUNCH_ARGUMENTS)}")
        option = LAUNCH_ARGUMENTS[name][0]
        if name == "record":
            if value.lower() not in TRUE + FALSE:
                raise ValueError(f"record:={value}: expected true or false")
            out += [option] if value.lower() in FALSE else []
        elif value != "":
            out += [option, value]
    return out


def options_from_launch_arguments(values: dict[str, str]) -> GraphOptions:
    """GraphOptions from the text values of the launch arguments (the launch file's side)."""
    v = {k: d for k, (_, d, _) in LAUNCH_ARGUMENTS.items()} | {k: str(x) for k, x in values.items()}
    if v["record"].lower() not in TRUE + FALSE:
        raise ValueError(f"record:={v['record']}: expected true or false")
    return GraphOptions(
        pilot=v["pilot"],
        mode=v["mode"],
        record=v["record"].lower() in TRUE,
        rate_hz=float(v["rate_hz"]),
        namespace=v["namespace"],
        mission=Path(v["mission"]) if v["mission"] else None,
    )
