"""Shipped parameter files validate; a malformed file stops each node with a message naming the
file and the key, and a non-zero exit status."""

from pathlib import Path

import pytest
import yaml

from tiltwing_tools.param_check import NODE_SCHEMAS, SHIPPED, check_file, schema_of

NODE_EXECUTABLES = {  # node -> (package, executable, shipped file)
    "fdm": ("tiltwing_fdm", "fdm", "aircraft.yaml"),
    "controller": ("tiltwing_fcs", "controller", "controller.yaml"),
    "command_filter": ("tiltwing_fcs", "command_filter", "command_filter.yaml"),
    "active_stick": ("force_feedback", "active_stick", "force_feedback.yaml"),
    "scripted_pilot": ("pilot_interface", "scripted_pilot", "pilot.yaml"),
    "state_publisher": ("tiltwing_description", "state_publisher", "description.yaml"),
}


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_file_validates(params_dir, name):
    assert check_file(params_dir / name, SHIPPED[name]) == SHIPPED[name]


def test_every_node_with_a_schema_has_a_shipped_section():
    shipped_nodes = {n for nodes in SHIPPED.values() for n in nodes}
    assert set(NODE_SCHEMAS) - shipped_nodes == {"recorder"}  # the recorder takes command-line options


def _out_of_range_key(schema):
    """A numeric parameter with an upper bound, and a value above it."""
    for p in schema:
        if isinstance(p.default, (int, float)) and not isinstance(p.default, bool) and p.hi is not None:
            return p.name, (p.hi + abs(p.hi) + 1.0)
    raise AssertionError(f"schema {schema.node} has no bounded number")


def _nest(dotted: str, value):
    out = value
    for part in reversed(dotted.split(".")):
        out = {part: out}
    return out


@pytest.mark.ros
@pytest.mark.parametrize("node", sorted(NODE_EXECUTABLES))
def test_malformed_file_stops_node_naming_file_and_key(ros_proc, tmp_path, node):
    pkg, exe, _ = NODE_EXECUTABLES[node]
    key, bad = _out_of_range_key(schema_of(node))
    path = tmp_path / f"broken_{node}.yaml"
    path.write_text(yaml.safe_dump({node: {"ros__parameters": _nest(key, bad)}}))
    proc = ros_proc(pkg, exe, params=[path], name=node)
    status = proc.wait_exit(timeout_s=60)
    out = proc.output()
    assert status != 0, out
    assert str(path) in out and key in out and "out of range" in out, out
    assert "Traceback" not in out, out


def test_every_shipped_file_is_installed_and_an_installed_workspace_gets_them_all(tmp_path):
    """Each file of params/ has an owning package that installs it to share/<pkg>/config, and the
    folder tiltwing launch builds in an installed workspace (links to those copies) holds every
    one of them with the content of params/ (the source)."""
    from tiltwing_common.params import CONFIG_OWNERS, installed_params_view, workspace_params_dir

    src = Path(workspace_params_dir())
    assert {p.name for p in src.iterdir()} == set(CONFIG_OWNERS)
    view = Path(installed_params_view(tmp_path / "params"))
    for name in CONFIG_OWNERS:
        installed, source = view / name, src / name
        assert installed.exists(), name
        if source.is_file():
            assert installed.read_bytes() == source.read_bytes(), name
        else:
            assert sorted(p.name for p in installed.iterdir()) == sorted(p.name for p in source.iterdir())
