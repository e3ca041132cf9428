"""``tiltwing``: one command for the workspace, in the spirit of ``ros2``.

    tiltwing run <pkg> <exe> [args]           run a node executable (like ros2 run)
    tiltwing launch [options]                 start the whole graph (tiltwing_tools.launch)
    tiltwing mission [options]                the paper mission: launch, record, plot, summary
    tiltwing plot <bag> [options]             fig:results_sim panels from a bag
    tiltwing sim [options]                    fly a mission in one process, no DDS (batch runs)
    tiltwing params check [FILE...]           validate parameter files against the node schemas
    tiltwing param list|get|set|describe|dump a running node's parameters (like ros2 param)
    tiltwing trim                             trim table hover..70 m/s (the transition corridor)
    tiltwing ocp [--case C] [--nodes N]       optimal-control study of sec:res:ocp (tiltwing_ocp)
    tiltwing topic list|echo|hz|info          inspect live topics (like ros2 topic)
    tiltwing bag record|play|info|repair      MCAP bags (like ros2 bag)

Every command that starts ROS keeps DDS on this machine unless ROS_AUTOMATIC_DISCOVERY_RANGE is
set (tiltwing_common.ros.apply_ros_env_defaults). ``tiltwing <command> --help`` tells more.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

# commands whose module parses its own arguments: name -> (module, help)
DELEGATED = {
    "launch": ("tiltwing_tools.launch", "start the whole node graph (see tiltwing launch --help)"),
    "mission": ("tiltwing_tools.mission", "fly the paper mission: launch, record, plot, summary"),
    "plot": ("tiltwing_tools.plot", "plot a bag as the paper's fig:results_sim panels"),
    "campaign": ("tiltwing_tools.campaign", "clearance campaign: many in-process runs over a spec, one table"),
    "campaign-report": ("tiltwing_tools.campaign_report", "Markdown report of a campaign's table (envelope, failures)"),
    "refly": ("tiltwing_tools.refly", "fly the recorded pilot of a bag again (graph or in process), compare"),
    "sim": ("tiltwing_tools.sim_chain", "fly a mission in one process without DDS, print its summary"),
    "params": ("tiltwing_tools.param_check", "params check [FILE...]: validate parameter files"),
    "param": (
        "tiltwing_tools.param_tool",
        "param list|get|set|describe|dump NODE: a running node's parameters (like ros2 param)",
    ),
    "trim": ("tiltwing_fdm.trim_table", "print the trim table from hover to 70 m/s"),
    "ocp": ("tiltwing_ocp.cli", "optimal-control study of sec:res:ocp: solve, write results and figure"),
}
BAG_DELEGATED = {
    "record": ("tiltwing_tools.recorder_node", "record topics to an MCAP bag"),
    "play": ("tiltwing_tools.replay", "replay an MCAP bag at its recorded timing"),
}


def _delegate(module_name: str, argv: list[str], prog: str) -> int:
    """Import ``module_name`` lazily and call its ``main``; exit 2 with a note if it is missing."""
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        print(
            f"error: `{prog}` is not available in this installation (module {module_name} is missing)", file=sys.stderr
        )
        return 2
    if module_name in ("tiltwing_tools.recorder_node", "tiltwing_tools.replay"):
        return int(module.main([prog, *argv]) or 0)  # these take a full argv (ROS style)
    return int(module.main(argv) or 0)


def _executables(prefix: str, pkg: str) -> list[str]:
    libdir = os.path.join(prefix, "lib", pkg)
    if not os.path.isdir(libdir):
        return []
    return sorted(
        f
        for f in os.listdir(libdir)
        if os.path.isfile(os.path.join(libdir, f)) and os.access(os.path.join(libdir, f), os.X_OK)
    )


def cmd_run(args: argparse.Namespace) -> int:
    """exec ``<prefix of pkg>/lib/<pkg>/<exe>`` with the remaining arguments, as ``ros2 run``."""
    from ament_index_python.packages import get_packages_with_prefixes

    from tiltwing_common.ros import apply_ros_env_defaults

    packages = get_packages_with_prefixes()
    if args.package not in packages:
        own = sorted(p for p, prefix in packages.items() if _executables(prefix, p))
        ws = [p for p in own if os.sep + "install" + os.sep in packages[p] + os.sep]
        own = ws or own
        print(
            f"error: package {args.package!r} not found; packages with executables: "
            f"{', '.join(own) or 'none (run scripts/setup.sh and source scripts/env.sh)'}",
            file=sys.stderr,
        )
        return 2
    exes = _executables(packages[args.package], args.package)
    if args.executable not in exes:
        print(
            f"error: package {args.package!r} has no executable {args.executable!r}; "
            f"it has: {', '.join(exes) or 'none'}",
            file=sys.stderr,
        )
        return 2
    path = os.path.join(packages[args.package], "lib", args.package, args.executable)
    apply_ros_env_defaults()
    sys.stdout.flush()
    os.execv(path, [path, *args.args])
    return 0  # pragma: no cover - exec does not return


def build_parser() -> argparse.ArgumentParser:
    from . import bag_info, bag_repair, topic_tools

    parser = argparse.ArgumentParser(
        prog="tiltwing", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser("run", help="run a node executable of a package (like ros2 run)")
    p.add_argument("package")
    p.add_argument("executable")
    p.add_argument("args", nargs=argparse.REMAINDER, help="arguments for the executable")
    p.set_defaults(func=cmd_run)

    for name, (_, text) in DELEGATED.items():
        sub.add_parser(name, help=text, add_help=False)

    p = sub.add_parser("topic", help="inspect live topics: list, echo, hz, info")
    topic_tools.add_subcommands(p.add_subparsers(dest="topic_command", metavar="COMMAND", required=True))

    p = sub.add_parser("bag", help="MCAP bags: record, play, info, repair")
    bag = p.add_subparsers(dest="bag_command", metavar="COMMAND", required=True)
    for name, (_, text) in BAG_DELEGATED.items():
        bag.add_parser(name, help=text + f" (see tiltwing bag {name} --help)", add_help=False)
    q = bag.add_parser("info", help="summary of a bag: topics, types, counts, duration, size")
    bag_info.build_parser(q)
    q.set_defaults(func=bag_info.run)
    q = bag.add_parser("repair", help="rewrite a truncated bag into a complete indexed one")
    bag_repair.build_parser(q)
    q.set_defaults(func=bag_repair.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in DELEGATED:
        return _delegate(DELEGATED[argv[0]][0], argv[1:], f"tiltwing {argv[0]}")
    if len(argv) >= 2 and argv[0] == "bag" and argv[1] in BAG_DELEGATED:
        return _delegate(BAG_DELEGATED[argv[1]][0], argv[2:], f"tiltwing bag {argv[1]}")
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
