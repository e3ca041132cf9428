"""tiltwing_common.cdr against rclpy's own serialization (rmw_fastrtps), for every graph message.

rclpy serializes a message with random values; the codec must decode exactly those values, and
rclpy must deserialize what the codec encodes back to an equal message. Strings of every length
shift the alignment of the fields after them, so the headers carry frame ids of 0 to 9 characters.
"""

from __future__ import annotations

import math
import random

import pytest
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Joy

from tiltwing_common.cdr import CdrError, MessageCodec, codec
from tiltwing_msgs.msg import (
    ActuatorCommand,
    AircraftState,
    ControllerStatus,
    FcsCommand,
    ForceFeedbackCue,
    Inceptor,
    PilotHand,
)

TYPES = [
    ActuatorCommand,
    AircraftState,
    ControllerStatus,
    FcsCommand,
    ForceFeedbackCue,
    Inceptor,
    PilotHand,
    Clock,
    Joy,
    Odometry,
]  # Joy: sequences of float32 and int32; Odometry: float64[36]
_INT_RANGE = {
    "octet": (0, 255),
    "uint8": (0, 255),
    "char": (0, 255),
    "int8": (-128, 127),
    "uint16": (0, 65535),
    "int16": (-32768, 32767),
    "uint32": (0, 2**32 - 1),
    "int32": (-(2**31), 2**31 - 1),
    "uint64": (0, 2**64 - 1),
    "int64": (-(2**63), 2**63 - 1),
}


def _value(t: str, rng: random.Random):
    if t in ("double", "float"):
        v = rng.uniform(-1e3, 1e3)
        return v if t == "double" else float(struct_f32(v))
    if t == "boolean":
        return rng.random() < 0.5
    if t.startswith("string"):
        return "".join(rng.choice("abc_xyz0123") for _ in range(rng.randint(0, 9)))
    lo, hi = _INT_RANGE[t]
    return rng.randint(lo, hi)


def struct_f32(v: float) -> float:
    import struct

    return struct.unpack("<f", struct.pack("<f", v))[0]


def random_message(cls, rng: random.Random):
    """A message of ``cls`` with every field random, and its values flat in field order."""
    msg, flat = cls(), []
    for field, t in cls.get_fields_and_field_types().items():
        if t.startswith("sequence<"):
            inner = t[len("sequence<") : -1].split(",")[0]
            v = [_value(inner, rng) for _ in range(rng.randint(0, 4))]
            setattr(msg, field, v)
            flat.append(tuple(v))
        elif "/" in t:
            sub_cls = type(getattr(msg, field))
            sub, sub_flat = random_message(sub_cls, rng)
            setattr(msg, field, sub)
            flat += sub_flat
        elif t.endswith("]"):
            base, n = t[:-1].split("[")
            v = [_value(base, rng) for _ in range(int(n))]
            setattr(msg, field, v)
            flat += v
        else:
            v = _value(t, rng)
            setattr(msg, field, v)
            flat.append(v)
    return msg, flat


def _same(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    return a == b


@pytest.mark.parametrize("cls", TYPES, ids=lambda c: c.__name__)
def test_codec_decodes_what_rclpy_serializes_and_rclpy_reads_what_it_encodes(cls):
    rng = random.Random(hash(cls.__name__) & 0xFFFF)
    c = codec(cls)
    for _ in range(40):
        msg, flat = random_message(cls, rng)
        data = serialize_message(msg)
        values = c.decode(data)
        assert len(values) == c.size == len(flat)
        bad = [(c.names[i], a, b) for i, (a, b) in enumerate(zip(values, flat)) if not _same(a, b)]
        assert not bad, bad[:3]
        encoded = c.encode(values)
        assert len(encoded) == len(data)  # same layout, no trailing padding
        assert deserialize_message(encoded, cls) == msg


def test_names_and_index_follow_the_msg_file():
    c = MessageCodec(ActuatorCommand)
    assert c.names[:3] == ["header.stamp.sec", "header.stamp.nanosec", "header.frame_id"]
    assert c.index("thrust_n") == 3 and c.names[10] == "thrust_n[7]"
    assert c.index("airbrake_rad") == 17 and c.index("state_seq") == 18 and c.size == 19
    with pytest.raises(KeyError):
        c.index("thrust")
    assert codec("tiltwing_msgs/msg/ActuatorCommand").names == c.names  # by type name


def test_big_endian_buffer_is_decoded():
    msg = Inceptor(dx=0.25, dy=-0.5, dz=1.0, dh=-1.0, hand_on=True)
    msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id = 7, 123, "ab"
    # big-endian XCDR1 written by hand: sec, nanosec, string "ab\0" (length 3), pad to 8, 4 doubles, bool
    import struct

    body = struct.pack(">iII", 7, 123, 3) + b"ab\0" + b"\0" * 1 + struct.pack(">4d?", 0.25, -0.5, 1.0, -1.0, True)
    assert codec(Inceptor).decode(b"\x00\x00\x00\x00" + body) == (7, 123, "ab", 0.25, -0.5, 1.0, -1.0, True)


@pytest.mark.parametrize("cut", [0, 3, 10, 20, 52])
def test_truncated_or_foreign_buffer_is_a_clear_error(cut):
    data = serialize_message(Inceptor(dx=0.5))
    assert len(data) == 53
    with pytest.raises(CdrError, match="Inceptor"):
        codec(Inceptor).decode(data[:cut])
    with pytest.raises(CdrError, match="not a CDR buffer"):
        codec(Inceptor).decode(b"\x07\x07" + data[2:])


def test_invalid_utf8_in_a_string_is_a_clear_error():
    data = bytearray(serialize_message(Inceptor(dx=0.5)))
    assert data[12:17] == b"\x01\x00\x00\x00\x00"  # frame_id "": length 1, the NUL
    data[12:16] = (2).to_bytes(4, "little")  # one byte and the NUL: same layout after
    data[16], data[17] = 0xFF, 0  # 0xFF is not UTF-8
    with pytest.raises(CdrError, match="Inceptor: truncated or malformed.*utf-8"):
        codec(Inceptor).decode(bytes(data))
    data[16] = ord("a")
    assert codec(Inceptor).decode(bytes(data))[2:4] == ("a", 0.5)


def test_encode_checks_the_number_of_values():
    with pytest.raises(ValueError, match="8 values expected"):
        codec(Inceptor).encode((0, 0, "", 0.0))
