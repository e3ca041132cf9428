"""Deterministic, distinctive field values for any ROS message type (every field set, nested too),
and a comparison that names the first differing field. Used by the two-process interface test."""

from __future__ import annotations

import importlib
import re

import numpy as np

TILTWING_TYPES = [
    "Inceptor",
    "PilotHand",
    "ForceFeedbackCue",
    "FcsCommand",
    "ActuatorCommand",
    "ActuatorState",
    "AircraftState",
    "ControllerStatus",
]

_SCALARS = {
    "double": lambda k: 0.125 * k - 3.0,
    "float": lambda k: 0.5 * k,
    "boolean": lambda k: k % 2 == 1,
    "octet": lambda k: k % 256,
    "uint8": lambda k: (7 * k) % 256,
    "int8": lambda k: (k % 100) - 50,
    "uint16": lambda k: 300 + k,
    "int16": lambda k: -300 - k,
    "uint32": lambda k: 70000 + k,
    "int32": lambda k: -70000 - k,
    "uint64": lambda k: 2**40 + k,
    "int64": lambda k: -(2**40) - k,
    "string": lambda k: f"s{k}",
}


def message_class(type_name: str):
    """'pkg/Name' or 'pkg/msg/Name' -> the Python message class."""
    pkg, *_, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def fill(msg, seed: int = 1):
    """Set every field of ``msg`` (recursively) to a value derived from ``seed``; returns msg."""
    k = seed
    for field, ftype in msg.get_fields_and_field_types().items():
        k += 1
        m = re.fullmatch(r"(sequence<)?([\w/]+?)(?:, \d+)?(>)?(\[(\d+)\])?", ftype)
        base, is_seq, arr = m.group(2), bool(m.group(1)), m.group(5)
        if field == "stamp" or base == "builtin_interfaces/Time":
            value = type(getattr(msg, field))(sec=1000 + k, nanosec=123 + k)
        elif base in _SCALARS and (is_seq or arr):
            n = int(arr) if arr else 3
            value = [_SCALARS[base](k + i) for i in range(n)]
        elif base in _SCALARS:
            value = _SCALARS[base](k)
        elif is_seq or arr:
            cls = message_class(base)
            value = [fill(cls(), k + i) for i in range(int(arr) if arr else 2)]
        else:
            value = fill(getattr(msg, field), k * 10)
        setattr(msg, field, value)
    return msg


def to_plain(msg):
    """Nested dict/list form of a message, arrays as lists, for comparison."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {f: to_plain(getattr(msg, f)) for f in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple, np.ndarray)) or type(msg).__name__ == "array":
        return [to_plain(v) for v in msg]
    if isinstance(msg, np.generic):
        return msg.item()
    return msg


def first_difference(a, b, path: str = "") -> str | None:
    """Dotted path and values of the first difference between two plain forms, or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return f"{path}: fields {sorted(a)} != {sorted(b)}"
        for key in a:
            d = first_difference(a[key], b[key], f"{path}.{key}" if path else key)
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"
