"""The package graph of docs/architecture.md, checked on the imports of every module.

Every src/<package>/<package>/**/*.py is parsed (ast, nothing is imported), every absolute import
(top level or inside a function) is collected, and three rules are checked:

1. an import of another workspace package follows an allowed edge of the graph (ALLOWED), or one
   of the module edges allowed for now (TRANSITIONAL, each with the reason it is still there);
2. a core module (every module that is not a ROS adapter, see is_ros_module) imports neither
   rclpy (nor another rclpy-based ROS client module) nor a ROS adapter of the workspace;
3. every workspace or ROS package a package imports, and every third-party Python module with
   a rosdep key, is declared in its package.xml (exec_depend or depend).

The checks are plain functions of a {module: [imports]} map, so the self-checks at the end feed
them a synthetic forbidden import and see them fail.
"""

from __future__ import annotations

import ast
import fnmatch
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
PACKAGES = (
    "tiltwing_common",
    "tiltwing_model",
    "tiltwing_fdm",
    "tiltwing_fcs",
    "force_feedback",
    "pilot_interface",
    "tiltwing_eval",
    "tiltwing_description",
    "tiltwing_tools",
    "tiltwing_station",
    "tiltwing_ocp",
)
MSGS = "tiltwing_msgs"

# package -> workspace packages it may import (docs/architecture.md, "Allowed edges")
ALLOWED = {
    "tiltwing_common": {MSGS},
    "tiltwing_model": {"tiltwing_common"},
    "tiltwing_fdm": {MSGS, "tiltwing_common", "tiltwing_model"},
    "tiltwing_fcs": {MSGS, "tiltwing_common", "tiltwing_model"},
    "force_feedback": {MSGS, "tiltwing_common"},
    "pilot_interface": {MSGS, "tiltwing_common", "force_feedback"},
    "tiltwing_eval": {MSGS, "tiltwing_common", "tiltwing_fcs", "force_feedback"},
    # the robot model reads AircraftState field by field: no edge to the plant
    "tiltwing_description": {MSGS, "tiltwing_common"},
    "tiltwing_tools": {
        MSGS,
        "tiltwing_common",
        "tiltwing_model",
        "tiltwing_fdm",
        "tiltwing_fcs",
        "force_feedback",
        "pilot_interface",
        "tiltwing_eval",
        "tiltwing_description",
    },
    # the pilot station sits on top: it serves every topic with the recorder's message
    # definitions and topic helpers and turns client input into the pilots' hand; the launcher
    # starts it by executable name, so nothing imports it
    "tiltwing_station": {MSGS, "tiltwing_common", "force_feedback", "pilot_interface", "tiltwing_tools"},
    # top layer beside the tools: the optimal-control study writes the simulation's model and
    # control laws symbolically and re-flies its optima in the simulation (through tiltwing_ocp.sim);
    # force_feedback for the cue laws it restates (case 2c) and the hand of its piloted re-flights
    "tiltwing_ocp": {
        MSGS,
        "tiltwing_common",
        "tiltwing_model",
        "tiltwing_fdm",
        "tiltwing_fcs",
        "force_feedback",
        "tiltwing_tools",
    },
}

# (importing module pattern, imported module) allowed for now (docs/architecture.md,
# "Allowed for now"); a new module edge across these packages fails until it is listed here
TRANSITIONAL = {}

# ROS client libraries a core may not import (message packages are fine: classes only)
ROS_CLIENT = {"rclpy", "rcl_interfaces", "launch", "launch_ros", "rosbag2_py"}
# ROS adapters besides the *_node.py modules: they own rclpy for the rest of their package
ROS_ADAPTERS = {
    "tiltwing_common.ros",  # node/executor/parameter/QoS helpers of every node
    "tiltwing_common.drain",  # the recorder's executor
    "tiltwing_tools.launch",  # graph launcher
    "tiltwing_tools.graph_process",  # one node process of the graph
    "tiltwing_tools.replay",  # bag replay onto the graph
    "tiltwing_tools.topic_tools",  # echo/hz/record helpers on a live graph
    "tiltwing_tools.cli",  # the `tiltwing` command (finds params, starts the graph)
    "tiltwing_tools.param_tool",  # `tiltwing param`: a running node's parameter services
}

# third-party Python modules -> rosdep key declared in package.xml
ROSDEP_KEYS = {
    "numpy": "python3-numpy",
    "yaml": "python3-yaml",
    "evdev": "python3-evdev",
    "osqp": "python3-osqp",
    "matplotlib": "python3-matplotlib",
    "scipy": "python3-scipy",
}
# third-party modules without a rosdep key: installed from requirements.txt only
PIP_ONLY = {"numba", "mcap", "mcap_ros2", "distributed", "foxglove", "casadi"}
# ROS packages known to the project, for a machine whose ament index is not set up
ROS_PACKAGES_FALLBACK = {
    "rclpy",
    "rcl_interfaces",
    "std_msgs",
    "nav_msgs",
    "geometry_msgs",
    "sensor_msgs",
    "rosgraph_msgs",
    "builtin_interfaces",
    "tf2_msgs",
    "ament_index_python",
}


@dataclass(frozen=True)
class Import:
    module: str  # importing module, e.g. tiltwing_fcs.controller
    target: str  # imported module, e.g. tiltwing_model.limits
    where: str  # file:line

    @property
    def package(self) -> str:
        return self.module.split(".")[0]

    @property
    def top(self) -> str:
        return self.target.split(".")[0]


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = list(rel.parts[1:])  # drop src/<package>/
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def module_files() -> list[Path]:
    return sorted(p for pkg in PACKAGES for p in (SRC / pkg / pkg).rglob("*.py"))


def _is_module(name: str) -> bool:
    top, *rest = name.split(".")
    base = SRC / top / top
    return (
        base.joinpath(*rest).with_suffix(".py").exists() or (base.joinpath(*rest) / "__init__.py").exists()
        if rest
        else base.is_dir()
    )


def parse_imports(path: Path, source: str | None = None, module: str | None = None) -> list[Import]:
    """Absolute imports of one file; ``from pkg import sub`` counts as pkg.sub when sub is a
    workspace module (relative imports stay in their package and are not listed)."""
    source = path.read_text() if source is None else source
    module = module_name(path) if module is None else module
    out = []
    for node in ast.walk(ast.parse(source, str(path))):
        where = f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}:{getattr(node, 'lineno', 0)}"
        if isinstance(node, ast.Import):
            out += [Import(module, a.name, where) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            subs = [f"{node.module}.{a.name}" for a in node.names if _is_module(f"{node.module}.{a.name}")]
            out += [Import(module, t, where) for t in (subs or [node.module])]
    return out


def all_imports() -> list[Import]:
    return [i for p in module_files() for i in parse_imports(p)]


def is_ros_module(module: str) -> bool:
    return module.rsplit(".", 1)[-1].endswith("_node") or module in ROS_ADAPTERS


def _transitional(imp: Import) -> bool:
    return any(
        fnmatch.fnmatchcase(imp.module, pat) and (imp.target == tgt or imp.target.startswith(tgt + "."))
        for pat, tgt in TRANSITIONAL
    )


def graph_violations(imports: list[Import]) -> list[str]:
    bad = []
    for imp in imports:
        if imp.top not in PACKAGES + (MSGS,) or imp.top == imp.package:
            continue
        if imp.top in ALLOWED[imp.package] or _transitional(imp):
            continue
        bad.append(f"{imp.where}: {imp.module} imports {imp.target} ({imp.package} -> {imp.top} is not allowed)")
    return bad


def rclpy_violations(imports: list[Import]) -> list[str]:
    bad = []
    for imp in imports:
        if is_ros_module(imp.module):
            continue
        if imp.top in ROS_CLIENT:
            bad.append(f"{imp.where}: core module {imp.module} imports {imp.target}")
        elif imp.top in PACKAGES and is_ros_module(imp.target):
            bad.append(f"{imp.where}: core module {imp.module} imports the ROS module {imp.target}")
    return bad


def declared_depends(package: str) -> set[str]:
    root = ET.parse(SRC / package / "package.xml").getroot()
    return {e.text.strip() for tag in ("depend", "exec_depend") for e in root.iter(tag)}


def ros_packages() -> set[str]:
    try:
        from ament_index_python.packages import get_packages_with_prefixes

        found = set(get_packages_with_prefixes())
    except Exception:  # no ament index on this machine: the project's known ROS packages
        found = set()
    return (found | ROS_PACKAGES_FALLBACK) - set(PACKAGES) - {MSGS}


def dependency_violations(imports: list[Import], depends: dict[str, set[str]], ros: set[str]) -> list[str]:
    bad, missing = set(), {}
    for imp in imports:
        top = imp.top
        if top == imp.package or top in sys.stdlib_module_names or top in PIP_ONLY:
            continue
        if top in PACKAGES or top == MSGS or top in ros:
            key = top
        elif top in ROSDEP_KEYS:
            key = ROSDEP_KEYS[top]
        else:
            bad.add(
                f"{imp.where}: {top} is neither a ROS package nor listed in ROSDEP_KEYS/PIP_ONLY (test_architecture.py)"
            )
            continue
        if key not in depends[imp.package]:
            missing.setdefault((imp.package, key), imp.where)
    bad |= {
        f"src/{pkg}/package.xml lacks <exec_depend>{key}</exec_depend> (imported at {where})"
        for (pkg, key), where in missing.items()
    }
    return sorted(bad)


@pytest.fixture(scope="module")
def imports() -> list[Import]:
    found = all_imports()
    assert len({i.module for i in found}) > 50, "the scan found too few modules (wrong src path?)"
    return found


def test_imports_follow_the_package_graph(imports):
    assert graph_violations(imports) == []


def test_core_modules_import_no_rclpy(imports):
    assert rclpy_violations(imports) == []


def test_package_xml_declares_every_imported_package(imports):
    depends = {p: declared_depends(p) for p in PACKAGES}
    assert dependency_violations(imports, depends, ros_packages()) == []


def test_transitional_edges_are_all_still_used(imports):
    """An edge removed from the code leaves the list too (else it silently allows it again)."""
    used = {
        (pat, tgt)
        for pat, tgt in TRANSITIONAL
        for i in imports
        if fnmatch.fnmatchcase(i.module, pat) and (i.target == tgt or i.target.startswith(tgt + "."))
    }
    assert set(TRANSITIONAL) - used == set()


def test_the_documented_graph_is_the_tested_one():
    """docs/architecture.md lists the same allowed edges as ALLOWED."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    for pkg, targets in ALLOWED.items():
        line = next((ln for ln in text.splitlines() if ln.startswith(f"| {pkg} |")), None)
        assert line is not None, pkg
        assert set(line.split("|")[2].replace(" ", "").split(",")) == targets, pkg


# --- self-checks: the rules catch a forbidden import -------------------------------------------


def _synthetic(module: str, source: str) -> list[Import]:
    return parse_imports(SRC / module.split(".")[0] / "synthetic.py", source, module)


def test_self_check_a_forbidden_edge_fails():
    bad = _synthetic("tiltwing_fdm.model", "def f():\n    from tiltwing_fcs.controller import Controller\n")
    assert len(graph_violations(bad)) == 1
    # the controller may not reach into the plant, but it may use the model library
    new = _synthetic("tiltwing_fcs.controller", "from tiltwing_fdm import kernels\n")
    assert [i.target for i in new] == ["tiltwing_fdm.kernels"]
    assert len(graph_violations(new)) == 1
    ok = _synthetic("tiltwing_fcs.controller", "from tiltwing_model.limits import actuator_limits\n")
    assert graph_violations(ok) == []
    # the model library sits below the plant: it may not import it
    up = _synthetic("tiltwing_model.forces", "from tiltwing_fdm.model import TiltwingModel\n")
    assert len(graph_violations(up)) == 1


def test_self_check_rclpy_in_a_core_fails():
    assert len(rclpy_violations(_synthetic("tiltwing_fcs.ndi", "import rclpy.node\n"))) == 1
    assert len(rclpy_violations(_synthetic("tiltwing_fcs.ndi", "from tiltwing_common.ros import spin\n"))) == 1
    assert rclpy_violations(_synthetic("tiltwing_fcs.controller_node", "import rclpy.node\n")) == []
    assert rclpy_violations(_synthetic("tiltwing_common.state_convert", "from nav_msgs.msg import Odometry\n")) == []


def test_self_check_an_undeclared_dependency_fails():
    imps = _synthetic("force_feedback.cue_laws", "import numpy\nfrom nav_msgs.msg import Odometry\nimport foo_lib\n")
    bad = dependency_violations(imps, {"force_feedback": {"python3-numpy"}}, {"nav_msgs"})
    assert len(bad) == 2 and "nav_msgs" in bad[0] + bad[1] and "foo_lib" in bad[0] + bad[1]
