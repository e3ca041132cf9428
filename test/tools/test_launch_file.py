"""launch/tiltwing.launch.py and ``tiltwing launch`` start the same graph: the one of
tiltwing_tools.graph_description.

A structural check: the ROS 2 launch packages (``launch``, ``launch_ros``) are not installable
here, so the launch file is executed against a minimal stand-in of the part of their API it uses
(LaunchDescription, DeclareLaunchArgument, OpaqueFunction, RegisterEventHandler, Shutdown,
OnProcessExit, LaunchConfiguration, launch_ros.actions.Node) that records what is constructed.
The test then compares the recorded Node actions with the description, and the description's
NodeSpecs (what ``tiltwing launch`` starts) with the same description. It does not prove the file
runs under the real ``ros2 launch``; it proves that what it builds is the graph."""

import argparse
import importlib.util
import sys
import types
from pathlib import Path

import pytest

from tiltwing_tools import launch as tw_launch
from tiltwing_tools.graph_description import (
    LAUNCH_ARGUMENTS,
    GraphOptions,
    describe_graph,
    launch_argv,
    options_from_args,
)

LAUNCH_FILE = Path(__file__).resolve().parents[2] / "src" / "tiltwing_tools" / "launch" / "tiltwing.launch.py"
PARAMS = Path(__file__).resolve().parents[2] / "params"


class _Recorded:
    """A stand-in action: keeps its constructor's arguments."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration(_Recorded):
    def perform(self, context):
        return context.launch_configurations[self.args[0]]


class _Context:
    def __init__(self, values):
        self.launch_configurations = values


@pytest.fixture
def stand_in(monkeypatch):
    """Modules launch, launch.actions, launch.event_handlers, launch.substitutions, launch_ros,
    launch_ros.actions whose classes record their construction."""
    classes = {}

    def module(name, **attrs):
        m = types.ModuleType(name)
        for k, v in attrs.items():
            setattr(m, k, v)
        monkeypatch.setitem(sys.modules, name, m)
        return m

    def cls(name, base=_Recorded):
        classes[name] = type(name, (base,), {})
        return classes[name]

    module("launch", LaunchDescription=cls("LaunchDescription"))
    module(
        "launch.actions",
        DeclareLaunchArgument=cls("DeclareLaunchArgument"),
        OpaqueFunction=cls("OpaqueFunction"),
        RegisterEventHandler=cls("RegisterEventHandler"),
        Shutdown=cls("Shutdown"),
    )
    module("launch.event_handlers", OnProcessExit=cls("OnProcessExit"))
    module("launch.substitutions", LaunchConfiguration=cls("LaunchConfiguration", _LaunchConfiguration))
    module("launch_ros")
    module("launch_ros.actions", Node=cls("Node"))
    return classes


def _run_launch_file(classes, values):
    """generate_launch_description() of the launch file, its arguments with their defaults, and
    the actions its OpaqueFunction returns for ``values`` (the defaults where not given)."""
    spec = importlib.util.spec_from_file_location("tiltwing_launch_file", LAUNCH_FILE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    ld = mod.generate_launch_description()
    assert isinstance(ld, classes["LaunchDescription"])
    entities = ld.args[0]
    declared = {
        e.args[0]: e.kwargs["default_value"] for e in entities if isinstance(e, classes["DeclareLaunchArgument"])
    }
    opaque = [e for e in entities if isinstance(e, classes["OpaqueFunction"])]
    assert len(opaque) == 1
    actions = opaque[0].kwargs["function"](_Context({**declared, **values}))
    return declared, actions


def _node_view(n):
    """A launch_ros Node's arguments as a comparable tuple."""
    k = n.kwargs
    return (k["package"], k["executable"], k["name"], k["namespace"], k["parameters"], k["remappings"], k["arguments"])


def _description_view(d):
    return (
        d.package,
        d.executable,
        d.name,
        d.namespace,
        [str(f) for f in d.param_files] + [dict(d.parameters)],
        list(d.remappings),
        list(d.arguments),
    )


CASES = [
    {},
    {"pilot": "keyboard", "mode": "realtime", "record": "false", "rate_hz": "50", "namespace": "a1"},
    {"pilot": "joy", "mode": "lockstep", "record": "true", "rate_hz": "200"},
]


@pytest.mark.parametrize("values", CASES, ids=["defaults", "keyboard-realtime", "joy-200Hz"])
def test_launch_file_nodes_equal_the_description(stand_in, values, tmp_path, monkeypatch):
    monkeypatch.setenv("TILTWING_PARAMS_DIR", str(PARAMS))
    values = {**values, "out": str(tmp_path / "run")}
    declared, actions = _run_launch_file(stand_in, values)
    assert set(declared) == set(LAUNCH_ARGUMENTS) >= {"pilot", "mode", "record", "rate_hz", "namespace"}
    nodes = [a for a in actions if isinstance(a, stand_in["Node"])]
    want = {k: d for k, (_, d, _) in LAUNCH_ARGUMENTS.items()} | values
    opts = GraphOptions(
        pilot=want["pilot"],
        mode=want["mode"],
        record=want["record"] == "true",
        rate_hz=float(want["rate_hz"]),
        namespace=want["namespace"],
    )
    desc = describe_graph(opts, PARAMS, tmp_path / "run")
    assert [_node_view(n) for n in nodes] == [_description_view(d) for d in desc]
    assert [n.kwargs["name"] == "recorder" for n in nodes].count(True) == (values.get("record") != "false")
    # the run ends with the scripted pilot: an OnProcessExit on exactly that node, with a Shutdown
    handlers = [a.args[0] for a in actions if isinstance(a, stand_in["RegisterEventHandler"])]
    enders = [n for n, d in zip(nodes, desc) if d.ends_run]
    assert len(handlers) == len(enders) == (1 if want["pilot"] == "scripted" else 0)
    for h, n in zip(handlers, enders):
        assert isinstance(h, stand_in["OnProcessExit"]) and h.kwargs["target_action"] is n
        assert n.kwargs["name"] == "scripted_pilot"
        assert any(isinstance(a, stand_in["Shutdown"]) for a in h.kwargs["on_exit"])


def _parse(argv):
    p = argparse.ArgumentParser()
    tw_launch.add_arguments(p)
    return p.parse_args(launch_argv(argv))


def test_tiltwing_launch_starts_the_nodes_of_the_description(tmp_path):
    """Each NodeSpec of ``tiltwing launch`` is its description's node: same package, executable,
    name, parameter files, and its ROS arguments are the parameters (YAML text), remappings and
    namespace of the description."""
    opts = _parse(["--mission", str(PARAMS / "missions" / "paper_mission.yaml"), "namespace:=a1"])
    specs = tw_launch.graph_specs(opts, PARAMS, tmp_path / "run")
    desc = describe_graph(options_from_args(opts), PARAMS, tmp_path / "run")
    assert [(s.name, s.pkg, s.exe, s.params, s.args, s.ends_run) for s in specs] == [
        (d.name, d.package, d.executable, list(d.param_files), list(d.arguments), d.ends_run) for d in desc
    ]
    fdm = next(s for s in specs if s.name == "fdm")
    # a float stays a float for rcl (100.0, a double), the mode is text
    assert fdm.ros_args[:4] == ["-p", "mode:=lockstep", "-p", "rate_hz:=100.0"]
    assert fdm.ros_args[-2:] == ["-r", "__ns:=/a1"]
    pilot = next(s for s in specs if s.name == "scripted_pilot")
    assert "use_sim_time:=true" in pilot.ros_args and "exit_when_done:=true" in pilot.ros_args
    assert pilot.ends_run


def test_launch_arguments_map_to_the_options():
    """``name:=value`` reads as the option it names; record:=false is --no-record."""
    a = _parse(["pilot:=keyboard", "mode:=realtime", "record:=false", "rate_hz:=50", "--duration", "3"])
    b = _parse(["--pilot", "keyboard", "--mode", "realtime", "--no-record", "--rate-hz", "50", "--duration", "3"])
    assert vars(a) == vars(b)
    assert a.pilot == "keyboard" and a.no_record and a.rate_hz == 50.0
    assert not _parse(["record:=true"]).no_record
    with pytest.raises(ValueError, match="unknown launch argument 'pilto'"):
        launch_argv(["pilto:=keyboard"])
    with pytest.raises(ValueError, match="expected true or false"):
        launch_argv(["record:=maybe"])


def test_tiltwing_launch_main_refuses_an_unknown_launch_argument(capsys):
    with pytest.raises(SystemExit) as err:
        tw_launch.main(["pilto:=keyboard"])
    assert err.value.code == 2 and "unknown launch argument 'pilto'" in capsys.readouterr().err


def test_a_namespaced_graph_keeps_its_topics_its_clock_and_its_bag_to_itself(tmp_path):
    """Under namespace a1: every node remaps /tf, /tf_static and /clock into /a1, the recorder
    records ^/a1/ only and holds /a1/fdm/state until the /a1 loop topics are there (the lockstep
    hold names are the namespaced ones). Without a namespace nothing is remapped."""
    from tiltwing_common.lockstep import HOLD_TOPIC, LOOP_TOPICS

    ns = {d.name: d for d in describe_graph(GraphOptions(namespace="a1"), PARAMS, tmp_path)}
    assert all(d.namespace == "a1" for d in ns.values())
    assert all(
        set(d.remappings) == {("/tf", "tf"), ("/tf_static", "tf_static"), ("/clock", "clock")} for d in ns.values()
    )
    rec = ns["recorder"]
    assert rec.parameters["hold_topic"] == "/a1" + HOLD_TOPIC == "/a1/fdm/state"
    assert rec.parameters["hold_until"] == ["/a1" + t for t in LOOP_TOPICS]
    assert list(rec.arguments[-2:]) == ["--regex", "^/a1/"]
    root = {d.name: d for d in describe_graph(GraphOptions(), PARAMS, tmp_path)}
    assert all(d.remappings == () and d.namespace == "" for d in root.values())
    assert root["recorder"].parameters["hold_topic"] == "/fdm/state" and "--regex" not in root["recorder"].arguments
    # the pilot station joins the namespace like every other node (as --live and as the pilot)
    for opts in (GraphOptions(namespace="a1", live=True), GraphOptions(namespace="a1", pilot="browser")):
        st = {d.name: d for d in describe_graph(opts, PARAMS, tmp_path)}["station"]
        assert st.namespace == "a1" and ("/clock", "clock") in st.remappings


def test_sensors_on_remap_the_flight_control_nodes_to_the_sensed_state(tmp_path):
    """Sensors off (the shipped file): no remap, the fdm reads sensors.yaml; on: the stick, the
    command filter and the controller read fdm/sensed_state, nobody else does, and the recorder's
    start hold waits for the sensed topic as well."""
    import shutil

    from tiltwing_common.lockstep import SENSED_STATE_TOPIC

    off = {d.name: d for d in describe_graph(GraphOptions(), PARAMS, tmp_path / "run")}
    assert all(("fdm/state", "fdm/sensed_state") not in d.remappings for d in off.values())
    assert PARAMS / "sensors.yaml" in off["fdm"].param_files
    assert SENSED_STATE_TOPIC not in off["recorder"].parameters["hold_until"]

    pd = tmp_path / "params"
    shutil.copytree(PARAMS, pd)
    (pd / "sensors.yaml").write_text("fdm:\n  ros__parameters:\n    sensors:\n      enabled: true\n")
    on = {d.name: d for d in describe_graph(GraphOptions(namespace="a1"), pd, tmp_path / "run")}
    fcs = {"active_stick", "command_filter", "controller"}
    for name, d in on.items():
        assert (("fdm/state", "fdm/sensed_state") in d.remappings) == (name in fcs), name
    assert "/a1" + SENSED_STATE_TOPIC in on["recorder"].parameters["hold_until"]


def test_a_namespaced_graph_gives_its_nodes_their_parameter_files(tmp_path):
    """rcl applies a plain section (``fdm:``) to the root node /fdm only, so under namespace a1 each
    node gets a copy of its files with the section fully qualified (``/a1/fdm:``) and every value
    unchanged; wildcard sections (``/**/station``) stay; without a namespace the files themselves."""
    import yaml

    ns = {d.name: d for d in describe_graph(GraphOptions(namespace="a1", live=True), PARAMS, tmp_path)}
    checked = 0
    for d in ns.values():
        for f in d.param_files:
            assert f.parent == tmp_path / "params-a1", (d.name, f)
            original = yaml.safe_load((PARAMS / f.name).read_text())
            copy = yaml.safe_load(f.read_text())
            assert copy == {(k if k.startswith("/") else "/a1/" + k): v for k, v in original.items()}
            checked += 1
    assert "/a1/fdm" in yaml.safe_load(next(f for f in ns["fdm"].param_files if f.name == "aircraft.yaml").read_text())
    assert checked >= 8  # aircraft, environment, sensors, controller, onboard model, filter, stick, ...
    root = {d.name: d for d in describe_graph(GraphOptions(), PARAMS, tmp_path)}
    assert all(f.parent == PARAMS for d in root.values() for f in d.param_files)
