"""``tiltwing param list|get|set|describe|dump NODE [NAME] [VALUE]``: a running node's parameters.

The same verbs and output as ros2cli's ``ros2 param`` (which cannot be installed here), over the
node's parameter services through rclpy's ``AsyncParameterClient``:

    tiltwing param list controller [--param-type]     names, one a line (indented as ros2 param)
    tiltwing param get controller ndi.k_v_per_s       "Double values are: [1.2, 1.0, 1.5]"
    tiltwing param set controller ndi.k_vy_roll_per_s 0.0   "Set parameter successful" (exit 0),
                                                      or "Setting parameter failed: <reason>" (1)
    tiltwing param describe controller rate_hz        type, description, range, read-only
    tiltwing param dump controller [-o FILE]          the ROS parameter-file YAML
                                                      (``/controller: ros__parameters: ...``)

NODE is the node's name (``controller``) or its fully qualified name (``/ns/controller``). VALUE
is read as YAML, as ros2 param does (``1.5``, ``true``, ``[1.2, 1.0, 1.5]``, ``text``); a list of
numbers with a whole number among them is a list of floats. A dump loads back with
``--params-file`` and passes ``tiltwing params check``. Exit 2 when the node's parameter
services do not answer within ``--timeout`` seconds.

Not as ros2 param: ``get`` prints an array as a list (ros2: ``array('d', [...])``); a number
written without a dot (``1e9``), which YAML 1.1 and so ros2 read as a string, is a float here;
``load`` and ``delete`` are not there (restart the node with ``--params-file``; the project's
nodes declare every parameter at start-up). The recorder offers no parameter services.
"""

from __future__ import annotations

import argparse
import sys

import yaml

TYPE_NAMES = {
    1: "Boolean",
    2: "Integer",
    3: "Double",
    4: "String",
    5: "Byte",
    6: "Boolean",
    7: "Integer",
    8: "Double",
    9: "String",
}


def fqn(node: str) -> str:
    """``controller`` -> ``/controller``; a fully qualified name stays as it is."""
    return "/" + node.strip().lstrip("/")


def parse_value(text: str):
    """A ParameterValue from the command line text, typed as ros2 param set types it, except that
    a list of numbers mixing whole and decimal numbers is a list of floats (ros2 would make it a
    string)."""
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rclpy.parameter import get_parameter_value

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = None
    if isinstance(value, str):
        try:  # YAML 1.1 reads 1e9 (no dot) as a string; a number is meant
            return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(text))
        except ValueError:
            pass
    if (
        isinstance(value, list)
        and value
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        and any(isinstance(v, float) for v in value)
    ):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[float(v) for v in value])
    return get_parameter_value(text)


def format_get(pv) -> str:
    """ros2 param get's line for one ParameterValue."""
    from rclpy.parameter import parameter_value_to_python

    if pv.type == 0:
        return "Parameter not set."
    value = parameter_value_to_python(pv)
    name = TYPE_NAMES.get(pv.type, "Unknown")
    if pv.type >= 5:
        return f"{name} values are: {list(value)}"
    return f"{name} value is: {value}"


def nest(flat: dict) -> dict:
    """Dotted names -> nested mappings, the layout of a ROS parameter file."""
    out: dict = {}
    for name in sorted(flat):
        d = out
        parts = name.split(".")
        for part in parts[:-1]:
            d = d.setdefault(part, {})
        d[parts[-1]] = flat[name]
    return out


class ParamClient:
    """The parameter services of one remote node, called synchronously."""

    def __init__(self, node_name: str, timeout_s: float):
        import rclpy
        from rclpy.parameter_client import AsyncParameterClient

        self.rclpy, self.timeout_s, self.target = rclpy, timeout_s, fqn(node_name)
        self.node = rclpy.create_node("tiltwing_param_client", start_parameter_services=False)
        self.client = AsyncParameterClient(self.node, self.target)
        if not self.client.wait_for_services(timeout_sec=timeout_s):
            raise LookupError(
                f"node {self.target} not found (no parameter services answered within "
                f"{timeout_s:g} s; is it running, in this ROS_DOMAIN_ID?)"
            )

    def call(self, future):
        self.rclpy.spin_until_future_complete(self.node, future, timeout_sec=self.timeout_s)
        if not future.done() or future.result() is None:
            raise LookupError(f"node {self.target} did not answer within {self.timeout_s:g} s")
        return future.result()

    def names(self) -> list[str]:
        return sorted(self.call(self.client.list_parameters()).result.names)

    def values(self, names: list[str]) -> list:
        return list(self.call(self.client.get_parameters(names)).values)

    def types(self, names: list[str]) -> list[int]:
        return list(self.call(self.client.get_parameter_types(names)).types)

    def describe(self, names: list[str]) -> list:
        return list(self.call(self.client.describe_parameters(names)).descriptors)

    def set(self, name: str, pv):
        from rcl_interfaces.msg import Parameter as ParameterMsg

        return self.call(self.client.set_parameters([ParameterMsg(name=name, value=pv)])).results[0]

    def close(self) -> None:
        self.node.destroy_node()


def dump_text(target: str, names: list[str], values: list) -> str:
    """The ROS parameter-file YAML of a node's parameters (as ros2 param dump writes it)."""
    from rclpy.parameter import parameter_value_to_python

    flat = {}
    for name, pv in zip(names, values):
        if pv.type == 0:
            continue
        v = parameter_value_to_python(pv)
        flat[name] = list(v) if pv.type >= 5 else v
    return yaml.dump({target: {"ros__parameters": nest(flat)}}, Dumper=_DumpStyle, sort_keys=True, width=100)


class _DumpStyle(yaml.SafeDumper):
    """Mappings as blocks, lists inline (``k_v_per_s: [1.2, 1.0, 1.5]``), as the params/ files."""


_DumpStyle.add_representer(
    list, lambda dumper, data: dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)
)


def describe_text(d) -> str:
    lines = [
        f"Parameter name: {d.name}",
        f"  Type: {TYPE_NAMES.get(d.type, 'not set')}" + (" array" if d.type >= 5 else ""),
        f"  Description: {d.description}",
        "  Constraints:",
    ]
    if d.read_only:
        lines.append("    Read only: true")
    for r in d.floating_point_range:
        lines += [f"    Min value: {r.from_value:g}", f"    Max value: {r.to_value:g}"]
    for r in d.integer_range:
        lines += [f"    Min value: {r.from_value}", f"    Max value: {r.to_value}"]
    if d.additional_constraints:
        lines.append(f"    {d.additional_constraints}")
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="tiltwing param", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the node (default 10)")
    sub = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    q = sub.add_parser("list", help="names of the node's parameters")
    q.add_argument("node")
    q.add_argument("--param-type", action="store_true", help="print each parameter's type too")
    q = sub.add_parser("get", help="a parameter's value")
    q.add_argument("node")
    q.add_argument("name")
    q = sub.add_parser("set", help="set a parameter (refused with the node's reason)")
    q.add_argument("node")
    q.add_argument("name")
    q.add_argument("value")
    q = sub.add_parser("describe", help="type, meaning, range and read-only flag of parameters")
    q.add_argument("node")
    q.add_argument("names", nargs="+")
    q = sub.add_parser("dump", help="every parameter as a ROS parameter file (YAML)")
    q.add_argument("node")
    q.add_argument("-o", "--output", help="write the YAML to this file instead of stdout")
    return p


def run(opts) -> int:
    client = ParamClient(opts.node, opts.timeout)
    try:
        if opts.verb == "list":
            names = client.names()
            types = client.types(names) if opts.param_type else [None] * len(names)
            for name, t in zip(names, types):
                suffix = "" if t is None else f" (type: {TYPE_NAMES.get(t, 'not set').lower()}"
                suffix += "" if t is None else (" array)" if t >= 5 else ")")
                print(f"  {name}{suffix}")
            return 0
        if opts.verb == "get":
            pv = client.values([opts.name])
            if not pv or pv[0].type == 0:
                print("Parameter not set.", file=sys.stderr)
                return 1
            print(format_get(pv[0]))
            return 0
        if opts.verb == "set":
            res = client.set(opts.name, parse_value(opts.value))
            if res.successful:
                print("Set parameter successful")
                return 0
            print(f"Setting parameter failed: {res.reason}", file=sys.stderr)
            return 1
        if opts.verb == "describe":
            known = set(client.names())
            missing = [n for n in opts.names if n not in known]
            if missing:
                print(f"Parameter not set: {', '.join(missing)}", file=sys.stderr)
                return 1
            print("\n".join(describe_text(d) for d in client.describe(opts.names)))
            return 0
        names = client.names()
        text = dump_text(client.target, names, client.values(names))
        if opts.output:
            with open(opts.output, "w", encoding="utf-8") as fh:
                fh.write(text)
        else:
            sys.stdout.write(text)
        return 0
    finally:
        client.close()


def main(argv=None) -> int:
    import signal

    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `tiltwing param list x | head` ends quietly
    opts = build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
    import rclpy

    from tiltwing_common.ros import apply_ros_env_defaults

    apply_ros_env_defaults()
    rclpy.init(args=[])
    try:
        return run(opts)
    except LookupError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
