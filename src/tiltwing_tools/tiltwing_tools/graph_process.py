"""Several graph nodes in one process and one executor (``tiltwing launch --single-process``).

    python -m tiltwing_tools.graph_process '<json>' --ros-args --params-file A.yaml --params-file B.yaml

``<json>`` lists the nodes in start order, each ``{"name": <node>, "params": {name: value},
"remaps": [[from, to], ...]}``; ``name`` is one of :data:`NODE_CLASSES` (the node classes of the
node executables, unchanged), ``params`` are that node's own overrides (what ``-p name:=value``
gives a node process) and ``remaps`` its own remappings (``-r from:=to``; the FCS nodes read
/fdm/sensed_state that way with sensors on). The
parameter files are global: rclpy hands each node the section of its own name, and each node
validates that section against its schema. The nodes still talk over DDS (rclpy has no
intra-process transport), but deliveries between nodes of one process are much cheaper, and one
EventsExecutor serves them all. Ctrl-C/SIGTERM stop every node; a node that ends the run (the
scripted pilot with exit_when_done) ends the process with its exit status.
"""

from __future__ import annotations

import functools
import importlib
import json
import sys

from tiltwing_common.ros import run_nodes

NODE_CLASSES = {
    "scripted_pilot": "pilot_interface.scripted_pilot_node:ScriptedPilotNode",
    "recorded_pilot": "pilot_interface.recorded_pilot_node:RecordedPilotNode",
    "joy_pilot": "pilot_interface.joy_pilot_node:JoyPilotNode",
    "joystick_pilot": "pilot_interface.joystick_pilot_node:JoystickPilotNode",
    "keyboard_pilot": "pilot_interface.keyboard_pilot_node:KeyboardPilotNode",
    "active_stick": "force_feedback.active_stick_node:ActiveStickNode",
    "command_filter": "tiltwing_fcs.command_filter_node:CommandFilterNode",
    "controller": "tiltwing_fcs.controller_node:ControllerNode",
    "fdm": "tiltwing_fdm.fdm_node:FdmNode",
    "state_publisher": "tiltwing_description.state_publisher_node:StatePublisherNode",
}


def make_node(name: str, params: dict, remaps=()):
    """The node ``name`` of :data:`NODE_CLASSES` with its own parameter overrides and remappings."""
    from rclpy.parameter import Parameter

    module, cls = NODE_CLASSES[name].split(":")
    node_cls = getattr(importlib.import_module(module), cls)
    cli_args = ["--ros-args", *(a for src, dst in remaps for a in ("-r", f"{src}:={dst}"))] if remaps else None
    return node_cls(parameter_overrides=[Parameter(k, value=v) for k, v in params.items()], cli_args=cli_args)


def parse_nodes(text: str) -> list[dict]:
    """The node list of the command line; raises ValueError naming what is wrong."""
    nodes = json.loads(text)
    if not isinstance(nodes, list) or not nodes:
        raise ValueError("expected a JSON list of {name, params}")
    for n in nodes:
        if n.get("name") not in NODE_CLASSES:
            raise ValueError(f"unknown node {n.get('name')!r}; known: {', '.join(NODE_CLASSES)}")
        if not isinstance(n.get("params", {}), dict):
            raise ValueError(f"node {n['name']}: params must be a mapping")
        remaps = n.get("remaps", [])
        if not isinstance(remaps, list) or not all(isinstance(r, list) and len(r) == 2 for r in remaps):
            raise ValueError(f"node {n['name']}: remaps must be a list of [from, to] pairs")
    return nodes


def main(argv=None) -> int:
    from rclpy.utilities import remove_ros_args

    argv = list(sys.argv if argv is None else argv)
    plain = remove_ros_args(argv)[1:]
    try:
        nodes = parse_nodes(plain[0] if plain else "")
    except ValueError as exc:
        print(f"error: graph_process: {exc}", file=sys.stderr, flush=True)
        return 2
    makers = [functools.partial(make_node, n["name"], n.get("params", {}), n.get("remaps", [])) for n in nodes]
    return run_nodes(makers, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
