"""``tiltwing params check [FILE...]``: validate parameter files against every node's schema.

Each shipped file in ``params/`` belongs to known nodes; each node's schema lives in its own
package's pure core. A file given on the command line is checked for every node section it has:
the section's node name (``controller``, ``/controller``, ``/ns/controller``, as ``ros2 param
dump`` and ``tiltwing param dump`` write it) picks the schema; ``--as SCHEMA`` checks a renamed
node (``__node:=controller_b``) against a known node's schema. rclpy's own parameters
(use_sim_time, start_type_description_service, qos_overrides.*) are allowed everywhere.
Errors name the file, the key and the allowed range (tiltwing_common.params).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

from tiltwing_common.params import ParamError, find_params_file, load_params_file, read_params_section, section_nodes

# node name -> "module:SCHEMA", the schema the node itself validates against (core + node options)
NODE_SCHEMAS = {
    "fdm": "tiltwing_fdm.fdm_node:NODE_SCHEMA",
    "controller": "tiltwing_fcs.controller_node:NODE_SCHEMA",
    "command_filter": "tiltwing_fcs.command_filter_node:NODE_SCHEMA",
    "active_stick": "force_feedback.active_stick:ACTIVE_STICK_SCHEMA",
    "scripted_pilot": "pilot_interface.pilot_schema:SCRIPTED_SCHEMA",
    "recorded_pilot": "pilot_interface.pilot_schema:RECORDED_SCHEMA",
    "joy_pilot": "pilot_interface.pilot_schema:JOY_SCHEMA",
    "joystick_pilot": "pilot_interface.pilot_schema:JOYSTICK_SCHEMA",
    "keyboard_pilot": "pilot_interface.pilot_schema:KEYBOARD_SCHEMA",
    "recorder": "tiltwing_tools.recorder_node:SCHEMA",
    "state_publisher": "tiltwing_description.state_publisher_node:SCHEMA",
    "station": "tiltwing_station.station_schema:STATION_SCHEMA",
}
# shipped file -> the nodes it configures
SHIPPED = {
    "aircraft.yaml": ["fdm"],
    "sensors.yaml": ["fdm"],
    "environment.yaml": ["fdm"],
    "controller.yaml": ["controller"],
    "onboard_model.yaml": ["controller"],
    "command_filter.yaml": ["command_filter"],
    "force_feedback.yaml": ["active_stick"],
    "pilot.yaml": ["scripted_pilot", "recorded_pilot", "joy_pilot", "joystick_pilot", "keyboard_pilot"],
    "description.yaml": ["state_publisher"],
    "station.yaml": ["station"],
}


def schema_of(node: str):
    module, attr = NODE_SCHEMAS[node].split(":")
    return getattr(importlib.import_module(module), attr)


def check_file(path: Path, nodes=None, as_schema: str | None = None) -> list[str]:
    """Nodes validated in ``path``; raises ParamError on the first bad key or value.

    ``nodes``: the node sections that must be there (default: every node section of the file,
    named by its node name). ``as_schema``: check every section against that node's schema."""
    if as_schema is not None and as_schema not in NODE_SCHEMAS:
        raise ParamError(f"--as {as_schema}: no such schema; known: {', '.join(NODE_SCHEMAS)}")
    if nodes is None:
        nodes = list(dict.fromkeys(section_nodes(path)))
        if not nodes:
            raise ParamError(f"{path}: configures none of the nodes {', '.join(NODE_SCHEMAS)}")
    for node in nodes:
        kind = as_schema or node
        if kind not in NODE_SCHEMAS:
            raise ParamError(
                f"{path}: no schema for node {node!r} (known: {', '.join(NODE_SCHEMAS)}); "
                "for a renamed node give --as SCHEMA"
            )
        if not read_params_section(path, node):
            raise ParamError(f"{path}: has no section '{node}: ros__parameters:'")
        load_params_file(path, schema_of(kind), node=node)
    return list(nodes)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing params check", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("files", nargs="*", type=Path, help="parameter files (default: every shipped file in params/)")
    p.add_argument(
        "--as",
        dest="as_schema",
        metavar="SCHEMA",
        help=f"check every section against this node's schema ({', '.join(NODE_SCHEMAS)})",
    )
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["check"]:  # `tiltwing params check ...`
        argv = argv[1:]
    opts = p.parse_args(argv)
    if opts.files:
        jobs = [(f, None) for f in opts.files]
    else:
        jobs = [(Path(find_params_file(name)), nodes) for name, nodes in SHIPPED.items()]
    bad = 0
    for path, nodes in jobs:
        try:
            done = check_file(path, nodes, opts.as_schema)
            print(f"ok     {path}: {', '.join(done)}")
        except ParamError as exc:
            bad += 1
            print(f"error  {exc}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
