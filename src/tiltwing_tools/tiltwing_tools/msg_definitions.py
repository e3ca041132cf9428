"""Full ``ros2msg`` message definitions, concatenated the way rosbag2 stores them in MCAP schemas.

A ROS 2 MCAP schema with encoding ``ros2msg`` holds the type's own ``.msg`` text followed by every
type it depends on, each exactly once, depth-first with the dependencies of one type in sorted
order, each preceded by a newline, a line of 80 ``=`` and ``MSG: <pkg>/<Name>``. Readers such as
``mcap-ros2-support``, ``rosbags`` and Foxglove decode CDR messages from that text alone.

The ``.msg`` files are found through the ament index (``<prefix>/share/<pkg>/msg/<Name>.msg``);
the venv prefix is added to ``AMENT_PREFIX_PATH`` by ``scripts/env.sh``. No rclpy import here.
"""

from __future__ import annotations

import os
import re
from functools import cache

__all__ = ["DefinitionError", "normalize_type", "msg_text", "dependencies", "full_definition", "PRIMITIVES"]

SEPARATOR = "=" * 80

PRIMITIVES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
        "time",
        "duration",  # ROS 1 built-ins, still accepted by parsers
    }
)


class DefinitionError(LookupError):
    """A message type's .msg file cannot be found or read."""


def normalize_type(type_name: str) -> tuple[str, str]:
    """``'pkg/msg/Name'`` or ``'pkg/Name'`` -> ``('pkg', 'Name')``; raises DefinitionError."""
    parts = type_name.strip().split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise DefinitionError(f"not a message type name: {type_name!r} (expected pkg/msg/Name)")


@cache
def _share_dir(pkg: str) -> str:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        return get_package_share_directory(pkg)
    except (PackageNotFoundError, ValueError, LookupError) as exc:
        raise DefinitionError(
            f"message package {pkg!r} not found in the ament index "
            f"(AMENT_PREFIX_PATH={os.environ.get('AMENT_PREFIX_PATH', '')!r})"
        ) from exc


@cache
def msg_text(type_name: str) -> str:
    """The text of one type's installed ``.msg`` file, unchanged."""
    pkg, name = normalize_type(type_name)
    path = os.path.join(_share_dir(pkg), "msg", name + ".msg")
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except OSError as exc:
        raise DefinitionError(f"cannot read the definition of {pkg}/msg/{name}: {path}: {exc.strerror}") from exc


_ARRAY = re.compile(r"\[[^\]]*\]$")
_BOUND = re.compile(r"<=\d+$")


def dependencies(type_name: str) -> list[str]:
    """Sorted names (``pkg/Name``) of the message types one type's fields use directly.

    A field type without a package (``ActuatorState``) belongs to the type's own package;
    ``Header`` alone means ``std_msgs/Header`` (ROS convention).
    """
    pkg, _ = normalize_type(type_name)
    deps = set()
    for line in msg_text(type_name).splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        ftype = line.split()[0]
        ftype = _BOUND.sub("", _ARRAY.sub("", ftype))
        if ftype in PRIMITIVES:
            continue
        if "/" in ftype:
            dpkg, dname = normalize_type(ftype)
        elif ftype == "Header":
            dpkg, dname = "std_msgs", "Header"
        else:
            dpkg, dname = pkg, ftype
        deps.add(f"{dpkg}/{dname}")
    return sorted(deps)


@cache
def full_definition(type_name: str) -> str:
    """The concatenated ``ros2msg`` definition of ``type_name`` (rosbag2's MCAP schema data)."""
    pkg, name = normalize_type(type_name)
    parts = [msg_text(type_name)]
    seen = {f"{pkg}/{name}"}

    def visit(t: str) -> None:
        for dep in dependencies(t):
            if dep in seen:
                continue
            seen.add(dep)
            parts.append(f"\n{SEPARATOR}\nMSG: {dep}\n{msg_text(dep)}")
            visit(dep)

    visit(f"{pkg}/{name}")
    return "".join(parts)
