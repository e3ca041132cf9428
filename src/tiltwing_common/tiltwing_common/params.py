"""Parameter files in the ROS format (``node_name: ros__parameters: {...}``), declared and validated.

A core declares its parameters once as a :class:`Schema` of :class:`Param` entries (name,
default, allowed range, unit, meaning). The same schema serves three uses:

* :func:`load_params_file` reads a ``params/*.yaml`` file, flattens nested keys to dotted names
  (as ROS does), checks each value's type and range and rejects unknown keys, raising a
  :class:`ParamError` whose message names the file, the key and the allowed range;
* nodes declare the schema's parameters on a ROS node (see ``tiltwing_common.ros``);
* tests and batch runs build a parameter set in memory with :meth:`Schema.resolve`.

A file written by ``ros2 param dump`` (or ``tiltwing param dump``) loads back: its section is the
node's fully qualified name (``/controller``, ``/ns/controller``), found by the node's own name, and
the parameters every rclpy node has (``use_sim_time``, ``start_type_description_service``,
``qos_overrides.*``; :data:`ROS_BUILTIN_PARAMS`) pass without a schema entry.

Where the files are (:func:`find_params_dir`, :func:`find_params_file`): ``$TILTWING_PARAMS_DIR``,
else the workspace's top-level ``params/`` (the source of every file), else the copy each owning
package installs to ``share/<pkg>/config`` (:data:`CONFIG_OWNERS`), found through the ament index.

No rclpy import here: this module is part of the pure cores.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml

__all__ = [
    "Param",
    "Schema",
    "ParamError",
    "load_params_file",
    "flatten",
    "find_params_dir",
    "find_params_file",
    "CONFIG_OWNERS",
    "installed_params_view",
    "workspace_params_dir",
    "ROS_BUILTIN_PARAMS",
    "is_ros_builtin",
]

# parameters rclpy declares on every node (and ros2 param dump writes), no schema of ours
ROS_BUILTIN_PARAMS = ("use_sim_time", "start_type_description_service")
ROS_BUILTIN_PREFIXES = ("qos_overrides.",)


def is_ros_builtin(name: str) -> bool:
    """True for a parameter that rclpy itself declares on a node (use_sim_time, ...)."""
    return name in ROS_BUILTIN_PARAMS or name.startswith(ROS_BUILTIN_PREFIXES)


class ParamError(ValueError):
    """A parameter file or value is malformed; the message names file, key and allowed range."""


@dataclass(frozen=True)
class Param:
    """One parameter: its default, allowed range and meaning.

    ``default`` fixes the type: float, int, bool, str, or a list of floats/ints/strs.
    ``lo``/``hi`` bound numbers (and every element of a numeric list); ``choices`` bounds strings;
    ``length`` fixes a list's length. ``unit`` and ``doc`` say what the value means.
    """

    name: str
    default: Any
    lo: float | None = None
    hi: float | None = None
    unit: str = ""
    doc: str = ""
    choices: Sequence[str] | None = None
    length: int | None = None

    @property
    def kind(self) -> str:
        """'bool', 'int', 'float', 'str', 'list_int', 'list_float' or 'list_str' (from the default)."""
        return _kind(self.default)

    def allowed(self) -> str:
        """Human-readable allowed range, for error messages and ``--help``."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        kind = _kind(self.default)
        if kind == "bool":
            return "true or false"
        if kind == "str":
            return "a string"
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        rng = f"[{lo}, {hi}]" + (f" {self.unit}" if self.unit else "")
        if kind.startswith("list"):
            n = f"{self.length} " if self.length is not None else ""
            return f"a list of {n}numbers, each in {rng}"
        return f"a {'whole number' if kind == 'int' else 'number'} in {rng}"

    def check(self, value: Any, where: str) -> Any:
        """Return ``value`` converted to this parameter's type, or raise ParamError naming ``where``."""
        kind = _kind(self.default)

        def fail(why: str) -> ParamError:
            return ParamError(
                f"{where}: {self.name} = {value!r} {why}; allowed: {self.allowed()}"
                + (f" ({self.doc})" if self.doc else "")
            )

        if kind == "bool":
            if not isinstance(value, bool):
                raise fail("is not a boolean")
            return value
        if kind == "str":
            if not isinstance(value, str):
                raise fail("is not a string")
            if self.choices is not None and value not in self.choices:
                raise fail("is not allowed")
            return value
        if kind.startswith("list"):
            if not isinstance(value, (list, tuple)):
                raise fail("is not a list")
            if self.length is not None and len(value) != self.length:
                raise fail(f"has {len(value)} elements, not {self.length}")
            if kind == "list_str":
                if not all(isinstance(v, str) for v in value):
                    raise fail("holds a non-string")
                return list(value)
            out = []
            for v in value:
                out.append(self._number(v, kind == "list_int", fail))
            return out
        return self._number(value, kind == "int", fail)

    def _number(self, v: Any, integer: bool, fail) -> float | int:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise fail("is not a number")
        if integer and not float(v).is_integer():
            raise fail("is not a whole number")
        if not math.isfinite(float(v)):
            raise fail("is not finite")
        if (self.lo is not None and v < self.lo) or (self.hi is not None and v > self.hi):
            raise fail("is out of range")
        return int(v) if integer else float(v)


def _kind(default: Any) -> str:
    if isinstance(default, bool):
        return "bool"
    if isinstance(default, int):
        return "int"
    if isinstance(default, float):
        return "float"
    if isinstance(default, str):
        return "str"
    if isinstance(default, (list, tuple)):
        if default and all(isinstance(v, str) for v in default):
            return "list_str"
        if default and all(isinstance(v, int) and not isinstance(v, bool) for v in default):
            return "list_int"
        return "list_float"
    raise TypeError(f"unsupported parameter default {default!r}")


@dataclass
class Schema:
    """The declared parameters of one node (or core), by dotted name."""

    node: str
    params: list[Param] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._by_name = {p.name: p for p in self.params}
        if len(self._by_name) != len(self.params):
            raise ValueError(f"duplicate parameter names in schema {self.node}")

    def __iter__(self):
        return iter(self.params)

    def names(self) -> list[str]:
        return list(self._by_name)

    def get(self, name: str) -> Param:
        return self._by_name[name]

    def defaults(self) -> dict[str, Any]:
        return {p.name: (list(p.default) if isinstance(p.default, (list, tuple)) else p.default) for p in self.params}

    def resolve(
        self, overrides: Mapping[str, Any] | None = None, where: str = "parameters", defaults: bool = True
    ) -> dict[str, Any]:
        """Defaults (or, with ``defaults=False``, nothing) updated by ``overrides`` (flat dotted
        names), each checked; unknown keys rejected."""
        values = self.defaults() if defaults else {}
        for key, value in (overrides or {}).items():
            if key not in self._by_name:
                raise ParamError(
                    f"{where}: unknown parameter {key!r} for node {self.node!r}" + _close_match(key, self.names())
                )
            values[key] = self._by_name[key].check(value, where)
        return values


def _close_match(key: str, names: Iterable[str]) -> str:
    import difflib

    m = difflib.get_close_matches(key, list(names), n=1)
    return f" (did you mean {m[0]!r}?)" if m else ""


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mapping -> flat dict with dotted keys, the way ROS names nested parameters."""
    out: dict[str, Any] = {}
    for k, v in tree.items():
        name = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping):
            out.update(flatten(v, name))
        else:
            out[name] = v
    return out


def read_yaml_file(path: str | os.PathLike, what: str, error: type[Exception] = ParamError):
    """The YAML document in ``path``; ``error`` (naming the file and ``what`` it should be) when
    the file cannot be read or is not valid YAML."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as fh:
            return yaml.safe_load(fh)
    except OSError as exc:
        raise error(f"{path}: cannot read {what}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise error(f"{path}: not valid YAML: {exc}") from None


def section_matches(key: str, node: str) -> bool:
    """True when the section ``key`` of a ROS parameter file applies to the node named ``node``.

    ``/**`` (every node), ``node``, ``/node``, a fully qualified name ending in the node's name
    (``/ns/node``, as ``ros2 param dump`` writes it) and ``/**/node``. A node given with a
    namespace (``/ns/node``) matches only that fully qualified name and the wildcards.
    """
    k = "/" + str(key).lstrip("/")
    want = "/" + node.lstrip("/")
    if k == "/**" or k == want:
        return True
    base = want.rsplit("/", 1)[-1]
    if k == "/**/" + base:
        return True
    return want.count("/") == 1 and k.rsplit("/", 1)[-1] == base


def read_params_section(path: str | os.PathLike, node: str) -> dict[str, Any]:
    """The flat ``ros__parameters`` of ``node`` in a ROS parameter file ({} if the node is absent).

    Every section that applies to the node (:func:`section_matches`: its plain name, with a
    leading slash or a namespace, or a wildcard) is merged, wildcards first.
    Raises ParamError naming the file when it cannot be read or is not a ROS parameter file.
    """
    path = os.fspath(path)
    doc = read_yaml_file(path, "parameter file", ParamError)
    if doc is None:
        return {}
    if not isinstance(doc, Mapping):
        raise ParamError(f"{path}: a ROS parameter file maps node names to 'ros__parameters'")
    out: dict[str, Any] = {}
    keys = sorted((k for k in doc if section_matches(k, node)), key=lambda k: "*" not in str(k))
    for key in keys:
        section = doc[key]
        if not isinstance(section, Mapping) or "ros__parameters" not in section:
            raise ParamError(f"{path}: {key}: expected a mapping with the key 'ros__parameters'")
        params = section["ros__parameters"]
        if not isinstance(params, Mapping):
            raise ParamError(f"{path}: {key}.ros__parameters: expected a mapping of parameters")
        out.update(flatten(params))
    return out


def section_nodes(path: str | os.PathLike) -> list[str]:
    """The node names (last component, no wildcard) that the sections of a parameter file name."""
    doc = read_yaml_file(path, "parameter file", ParamError)
    if not isinstance(doc, Mapping):
        return []
    return [str(k).rsplit("/", 1)[-1] for k in doc if "*" not in str(k)]


def load_params_file(
    path: str | os.PathLike, schema: Schema, base: Mapping[str, Any] | None = None, node: str | None = None
) -> dict[str, Any]:
    """Validated parameters of ``node`` (default ``schema.node``) from one ROS parameter file.

    Starts from ``base`` (default: the schema defaults), applies the file's values and checks each
    (type, range, unknown keys). rclpy's own parameters (:func:`is_ros_builtin`) pass.
    """
    raw = read_params_section(path, node or schema.node)
    values = dict(base) if base is not None else schema.defaults()
    values.update(
        schema.resolve({k: v for k, v in raw.items() if not is_ros_builtin(k)}, where=os.fspath(path), defaults=False)
    )
    return values


def load_params_files(paths: Sequence[str | os.PathLike], schema: Schema) -> dict[str, Any]:
    """Parameters of ``schema.node`` from several files, later files overriding earlier ones."""
    values = schema.defaults()
    for p in paths:
        values = load_params_file(p, schema, base=values)
    return values


# shipped parameter file -> the package that installs it to share/<pkg>/config (its setup.py)
CONFIG_OWNERS = {
    "aircraft.yaml": "tiltwing_fdm",
    "sensors.yaml": "tiltwing_fdm",
    "environment.yaml": "tiltwing_fdm",
    "controller.yaml": "tiltwing_fcs",
    "command_filter.yaml": "tiltwing_fcs",
    "force_feedback.yaml": "force_feedback",
    "pilot.yaml": "pilot_interface",
    "missions": "pilot_interface",
    "onboard_model.yaml": "tiltwing_fcs",
    "description.yaml": "tiltwing_description",
    "station.yaml": "tiltwing_station",
}


def _source_params_dir() -> str | None:
    """$TILTWING_PARAMS_DIR, else the source tree's top-level ``params/`` found upward from this
    file (through a symlinked install too), else None."""
    env = os.environ.get("TILTWING_PARAMS_DIR")
    if env:
        return env
    d = os.path.dirname(os.path.realpath(__file__))
    for _ in range(8):
        cand = os.path.join(d, "params")
        if os.path.isfile(os.path.join(cand, "aircraft.yaml")):
            return cand
        d = os.path.dirname(d)
    return None


def _installed_config(name: str) -> str | None:
    """share/<owner>/config/<name> of the package that installs ``name`` (ament index), or None."""
    owner = CONFIG_OWNERS.get(name.split("/", 1)[0])
    if owner is None:
        return None
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    except ImportError:  # ament_index_python absent: no installed workspace to look in
        return None
    try:
        cand = os.path.join(get_package_share_directory(owner), "config", name)
    except (PackageNotFoundError, LookupError, ValueError):
        return None
    return cand if os.path.exists(cand) else None


def find_params_file(name: str) -> str:
    """The path of a shipped parameter file (``controller.yaml``, ``missions/paper_mission.yaml``):
    in the workspace's params/ folder (:func:`_source_params_dir`) when there is one, else the
    installed copy in ``share/<owner>/config`` (:data:`CONFIG_OWNERS`, ament index)."""
    src = _source_params_dir()
    if src is not None:
        return os.path.join(src, name)
    inst = _installed_config(name)
    if inst is not None:
        return inst
    raise FileNotFoundError(
        f"cannot find the parameter file {name!r}: no params/ folder in the "
        "workspace and no installed share/<pkg>/config copy; set TILTWING_PARAMS_DIR"
    )


def workspace_params_dir() -> str | None:
    """The source tree's params/ folder (or $TILTWING_PARAMS_DIR), None in an installed workspace
    without its sources."""
    return _source_params_dir()


def installed_params_view(dest: str | os.PathLike) -> str:
    """A folder ``dest`` of links to every installed parameter file (share/<owner>/config of
    :data:`CONFIG_OWNERS`, ament index), laid out as params/: what ``tiltwing launch`` gives its
    nodes in an installed workspace without the sources. FileNotFoundError names a missing file."""
    os.makedirs(dest, exist_ok=True)
    for name in CONFIG_OWNERS:
        src = _installed_config(name)
        if src is None:
            raise FileNotFoundError(f"parameter file {name!r} is not installed (share/{CONFIG_OWNERS[name]}/config)")
        link = os.path.join(dest, name)
        if not os.path.lexists(link):
            os.symlink(os.path.realpath(src), link)
    return os.fspath(dest)


def find_params_dir() -> str:
    """The folder of the parameter files: $TILTWING_PARAMS_DIR, else the source tree's top-level
    ``params/``, else (an installed workspace without its sources) the installed config folder of
    aircraft.yaml's owner. In that last case the other files are in their owners' config folders:
    :func:`find_params_file` finds each one."""
    src = _source_params_dir()
    if src is not None:
        return src
    inst = _installed_config("aircraft.yaml")
    if inst is not None:
        return os.path.dirname(inst)
    raise FileNotFoundError("cannot find the params/ folder; set TILTWING_PARAMS_DIR")
