"""``ros2 launch tiltwing_tools tiltwing.launch.py [pilot:=...] [mode:=...] [record:=...] [rate_hz:=...]
[namespace:=...] [mission:=...] [out:=...]``: the graph of ``tiltwing launch``, for a machine with a
full ROS 2 install.

The nodes, executables, parameter files, parameters and remappings come from
tiltwing_tools.graph_description, the description ``tiltwing launch`` builds its processes from,
so both start the same graph. The launch ends (Shutdown) when the node that ends the run exits
(the scripted or recorded pilot at the end of its input). What only ``tiltwing launch`` does: the
ordered stop (fdm first, then the pilot, recorder last), the check for another graph on the domain, progress
lines, ``--duration`` and ``--single-process``.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, RegisterEventHandler, Shutdown
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from tiltwing_common.params import find_params_dir
from tiltwing_tools.graph_description import (
    LAUNCH_ARGUMENTS,
    default_run_dir,
    describe_graph,
    options_from_launch_arguments,
)


def _nodes(context, *args, **kwargs):
    """The Node actions of the graph for the launch arguments' values, and the Shutdown on the
    exit of the node that ends the run."""
    values = {name: LaunchConfiguration(name).perform(context) for name in LAUNCH_ARGUMENTS}
    opts = options_from_launch_arguments(values)
    run_dir = values["out"] or str(default_run_dir())
    actions = []
    for n in describe_graph(opts, find_params_dir(), run_dir):
        node = Node(
            package=n.package,
            executable=n.executable,
            name=n.name,
            namespace=n.namespace,
            parameters=[str(f) for f in n.param_files] + [dict(n.parameters)],
            remappings=list(n.remappings),
            arguments=list(n.arguments),
            output="screen",
        )
        actions.append(node)
        if n.ends_run:
            actions.append(
                RegisterEventHandler(OnProcessExit(target_action=node, on_exit=[Shutdown(reason=f"{n.name} finished")]))
            )
    return actions


def generate_launch_description():
    return LaunchDescription(
        [
            DeclareLaunchArgument(name, default_value=default, description=doc)
            for name, (_, default, doc) in LAUNCH_ARGUMENTS.items()
        ]
        + [OpaqueFunction(function=_nodes)]
    )
