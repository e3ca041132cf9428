"""CDR codecs of ROS 2 message types, compiled to ``struct`` formats from the message classes.

A node on the lockstep chain takes and publishes serialized messages (raw subscriptions and
``publish(bytes)``) and converts them with a :class:`MessageCodec` instead of letting rclpy build
Python message objects: in the running no-work graph (``python bench/dds_graph_floor.py
--compare-take``) a delivery decoded by this codec costs about a third of the CPU of one that rclpy
builds into a message object, and less than one decoded by a rosbags typestore (figures in
docs/decisions.md). rosbags (already used to read bags back in the tests) would
also need its nested message objects built before it can serialize; a flat tuple maps straight
onto the cores' arrays. Hence this small codec rather than the library.

The layout is read from the rosidl-generated class (``get_fields_and_field_types()``), so it follows
the ``.msg`` files. The wire format is XCDR1 as rmw_fastrtps writes it: a 4-byte encapsulation
header (``00 01`` little endian, ``00 00`` big endian, then two option bytes), then the fields in
order, each primitive aligned to its size (at most 8) counted from the end of that header; a string
is a uint32 length including its NUL, the bytes and the NUL; a sequence a uint32 count and its
elements. Nothing is padded after the last field.

Values are flat: :meth:`MessageCodec.decode` returns one tuple of every primitive in field order,
nested messages inlined and fixed arrays spread out (``header.stamp.sec, header.stamp.nanosec,
header.frame_id, thrust_n[0], ..., thrust_n[7], ...``); a string is a ``str``, an unbounded or
bounded sequence one ``tuple``. :meth:`MessageCodec.encode` takes the same values (little endian).
:meth:`MessageCodec.index` gives the position of a field in that tuple. No rclpy import here.

Each codec compiles its decoder once, from the layout, into straight-line Python (one
``struct.unpack_from`` per run of primitives, constant offsets up to the first string): this is
the one decoding path of every serialized message, /fdm/state included
(tiltwing_common.state_convert.state_cdr_to_outputs), and costs what a decoder written by hand for
one message type costs (``python bench/bench_state_cdr.py``).
"""

from __future__ import annotations

import importlib
import re
import struct
from functools import cache

__all__ = ["CdrError", "MessageCodec", "codec"]

_PRIMITIVES = {  # rosidl Python type name -> struct code
    "boolean": "?",
    "octet": "B",
    "char": "B",
    "uint8": "B",
    "int8": "b",
    "uint16": "H",
    "int16": "h",
    "uint32": "I",
    "int32": "i",
    "uint64": "Q",
    "int64": "q",
    "float": "f",
    "double": "d",
}
_ENCAPSULATION_LE = b"\x00\x01\x00\x00"
_U32 = {"<": struct.Struct("<I"), ">": struct.Struct(">I")}


class CdrError(ValueError):
    """A serialized message is truncated or not of the codec's type."""


def _align(p: int, n: int) -> int:
    return (p + n - 1) & -n


class _Fixed:
    """A run of primitives (fields and fixed arrays) with no string or sequence in between:
    one struct format per start offset modulo 8 and byte order."""

    def __init__(self):
        self.items: list[tuple[str, int]] = []  # (struct code, count)
        self.count = 0  # number of values
        self._formats: dict = {}

    def fmt(self, endian: str, start: int) -> struct.Struct:
        key = (endian, start & 7)
        s = self._formats.get(key)
        if s is None:
            parts, p = [endian], start & 7
            for code, n in self.items:
                size = struct.calcsize(code)
                pad = _align(p, size) - p
                if pad:
                    parts.append(f"{pad}x")
                parts.append(f"{n}{code}" if n > 1 else code)
                p += pad + size * n
            s = self._formats[key] = struct.Struct("".join(parts))
        return s


class _String:
    pass


class _Sequence:
    def __init__(self, code: str | None):
        self.code = code  # struct code of the elements; None: strings


def _parse(type_name: str):
    """('prim', code, n) | ('string',) | ('seq', code or None) | ('msg', class, n) of a rosidl type."""
    m = re.fullmatch(r"sequence<([^,>]+)(?:,\s*\d+)?>", type_name)
    if m:
        inner = m.group(1)
        if inner.startswith("string"):
            return ("seq", None)
        if inner in _PRIMITIVES:
            return ("seq", _PRIMITIVES[inner])
        raise NotImplementedError(f"sequence of {inner!r} is not supported")
    m = re.fullmatch(r"(.+?)\[(\d+)\]", type_name)
    base, n = (m.group(1), int(m.group(2))) if m else (type_name, 1)
    if base in _PRIMITIVES:
        return ("prim", _PRIMITIVES[base], n)
    if re.fullmatch(r"string(<\d+>)?", base):
        if n != 1:
            raise NotImplementedError(f"fixed array of strings {type_name!r} is not supported")
        return ("string",)
    if "/" in base:
        pkg, name = base.split("/")
        return ("msg", getattr(importlib.import_module(f"{pkg}.msg"), name), n)
    raise NotImplementedError(f"field type {type_name!r} is not supported")


def _decode_sequence(code: str | None, e: str, data, p: int) -> tuple[tuple, int]:
    """(elements, offset after them) of a sequence whose count (uint32) sits at offset p (aligned
    to 4); code: struct code of its elements, None for strings."""
    (n,) = _U32[e].unpack_from(data, 4 + p)
    p += 4
    if code is None:
        items = []
        for _ in range(n):
            p = _align(p, 4)
            (k,) = _U32[e].unpack_from(data, 4 + p)
            if 7 + p + k > len(data):
                raise struct.error("string past the end")
            items.append(bytes(data[8 + p : 7 + p + k]).decode("utf-8"))
            p += 4 + k
        return tuple(items), p
    s = struct.Struct(f"{e}{n}{code}")
    p = _align(p, s.size // n) if n else p
    return s.unpack_from(data, 4 + p), p + s.size


class MessageCodec:
    """Encode and decode one message type (module docstring); ``MessageCodec(AircraftState)``."""

    def __init__(self, msg_class):
        self.msg_class = msg_class
        self.names: list[str] = []
        self._segments: list = []
        self._flatten(msg_class, "")
        self.size = len(self.names)  # number of values of decode()/encode()
        # decode(data) -> tuple: every primitive value of a serialized message, flat, in field
        # order (module docstring); raises CdrError for a truncated buffer or an unknown
        # encapsulation
        self.decode = self._compile_decoder()

    def _flatten(self, cls, prefix: str) -> None:
        for field, type_name in cls.get_fields_and_field_types().items():
            kind = _parse(type_name)
            path = prefix + field
            if kind[0] == "msg":
                for i in range(kind[2]):
                    self._flatten(kind[1], f"{path}[{i}]." if kind[2] > 1 else path + ".")
            elif kind[0] == "prim":
                if not self._segments or not isinstance(self._segments[-1], _Fixed):
                    self._segments.append(_Fixed())
                self._segments[-1].items.append((kind[1], kind[2]))
                self._segments[-1].count += kind[2]
                self.names += [path] if kind[2] == 1 else [f"{path}[{i}]" for i in range(kind[2])]
            else:
                self._segments.append(_String() if kind[0] == "string" else _Sequence(kind[1]))
                self.names.append(path)

    def index(self, name: str) -> int:
        """Position of a field in the value tuple (the first element for an array: 'thrust_n')."""
        if name in self.names:
            return self.names.index(name)
        if name + "[0]" in self.names:
            return self.names.index(name + "[0]")
        raise KeyError(f"{self.msg_class.__name__} has no field {name!r}")

    def _compile_decoder(self):
        """A decode function for this type, generated once as straight-line Python: one
        ``struct.unpack_from`` per run of primitives with the layout precompiled from the message
        class. Offsets up to the first string or sequence are constants; after it, the run's
        format is picked by the offset modulo 8 (its padding depends on nothing else)."""
        ns = {"CdrError": CdrError, "struct": struct, "_decode_sequence": _decode_sequence}
        name = self.msg_class.__name__
        src = [
            "def decode(data):",
            "    if len(data) < 4 or data[0] != 0 or data[1] > 1:",
            f"        raise CdrError('{name}: not a CDR buffer (encapsulation ' + bytes(data[:4]).hex() + ')')",
            "    try:",
            "        if data[1] == 1:",
        ]
        src += self._decoder_body("<", "L", ns, " " * 12)
        src += ["        else:"]
        src += self._decoder_body(">", "B", ns, " " * 12)
        src += [
            "    except (struct.error, UnicodeDecodeError) as exc:",
            f"        raise CdrError('{name}: truncated or malformed buffer (' + str(exc) + ')') from None",
        ]
        exec(compile("\n".join(src), f"<cdr decoder of {name}>", "exec"), ns)
        decode = ns["decode"]
        decode.__doc__ = (
            f"Every primitive value of a serialized {name}, flat, in field order "
            "(tiltwing_common.cdr); raises CdrError for a truncated buffer or an "
            "unknown encapsulation."
        )
        return decode

    def _decoder_body(self, e: str, tag: str, ns: dict, ind: str) -> list[str]:
        """Source lines decoding the fields in byte order e; constants go into ns."""
        lines, parts = [], []
        p: int | None = 0  # offset after the encapsulation header, if constant
        ns[f"U32{tag}"] = _U32[e]
        for i, seg in enumerate(self._segments):
            if type(seg) is _Fixed:
                if p is not None:
                    st = ns[f"F{i}{tag}"] = seg.fmt(e, p)
                    lines.append(f"v{i} = F{i}{tag}.unpack_from(data, {4 + p})")
                    p += st.size
                else:
                    ns[f"F{i}{tag}"] = tuple(seg.fmt(e, k) for k in range(8))
                    lines += [f"s = F{i}{tag}[p & 7]", f"v{i} = s.unpack_from(data, 4 + p)", "p += s.size"]
                parts.append(f"*v{i}")
                continue
            if p is not None:
                lines.append(f"p = {_align(p, 4)}")
                p = None
            else:
                lines.append("p = (p + 3) & -4")
            if type(seg) is _String:
                # a string running past the end fails the next unpack or the final length check
                lines += [
                    f"(n,) = U32{tag}.unpack_from(data, 4 + p)",
                    f"x{i} = str(data[8 + p:7 + p + n], 'utf-8')",
                    "p += 4 + n",
                ]
            else:
                ns[f"C{i}"] = seg.code
                lines.append(f"x{i}, p = _decode_sequence(C{i}, '{e}', data, p)")
            parts.append(f"x{i}")
        end = f"{p + 4} > len(data)" if p is not None else "p + 4 > len(data)"
        lines += [
            f"if {end}:",
            f"    raise CdrError('{self.msg_class.__name__}: truncated buffer')",
            "return (" + "".join(f"{x}, " for x in parts) + ")",
        ]
        return [ind + ln for ln in lines]

    def encode(self, values) -> bytes:
        """Serialized message (little endian) of flat values in field order (module docstring)."""
        if len(values) != self.size:
            raise ValueError(f"{self.msg_class.__name__}: {self.size} values expected, got {len(values)}")
        chunks = [_ENCAPSULATION_LE]
        p = i = 0
        for seg in self._segments:
            if type(seg) is _Fixed:
                s = seg.fmt("<", p)
                chunks.append(s.pack(*values[i : i + seg.count]))
                p += s.size
                i += seg.count
                continue
            v = values[i]
            i += 1
            pad = _align(p, 4) - p
            if type(seg) is _String:
                b = v.encode("utf-8")
                chunks.append(b"\0" * pad + struct.pack("<I", len(b) + 1) + b + b"\0")
                p += pad + 5 + len(b)
            elif seg.code is None:
                parts, q = [b"\0" * pad, struct.pack("<I", len(v))], p + pad + 4
                for item in v:
                    b = item.encode("utf-8")
                    k = _align(q, 4) - q
                    parts.append(b"\0" * k + struct.pack("<I", len(b) + 1) + b + b"\0")
                    q += k + 5 + len(b)
                chunks.append(b"".join(parts))
                p = q
            else:
                size = struct.calcsize(seg.code)
                q = p + pad + 4
                k = _align(q, size) - q if v else 0
                chunks.append(
                    b"\0" * pad + struct.pack("<I", len(v)) + b"\0" * k + struct.pack(f"<{len(v)}{seg.code}", *v)
                )
                p = q + k + size * len(v)
        return b"".join(chunks)


@cache
def codec(msg_type) -> MessageCodec:
    """The (cached) codec of a message class or of a type name ``'pkg/msg/Name'`` (imported on
    first use, so a converter module need not import the message package at load time)."""
    if isinstance(msg_type, str):
        pkg, _, name = msg_type.split("/")
        msg_type = getattr(importlib.import_module(f"{pkg}.msg"), name)
    return MessageCodec(msg_type)
