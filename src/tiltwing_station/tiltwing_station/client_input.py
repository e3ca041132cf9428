"""What a station client may publish into the graph, and what is dropped (counted, never forwarded).

A Foxglove client publishes on a channel it advertised (topic, encoding). Only the pilot-input
topics of :data:`PILOT_INPUTS` are accepted: ``/pilot/hand`` (tiltwing_msgs/PilotHand) and
``/joy`` (sensor_msgs/Joy, which the joy pilot or the station in pilot mode turns into a hand),
by their names as the station node resolves them: under a namespace ``/a1`` the client
publishes on ``/a1/pilot/hand`` and ``/a1/joy`` (:func:`pilot_inputs`), as the graph's nodes name
them, and the root-namespace names are refused there like any other topic.
Each message is parsed into a value (a :class:`~force_feedback.hand.HandInput`, or Joy axes and
buttons) that the node publishes as a new message; client bytes never reach the graph as they
are. A message is dropped and counted under one reason of :data:`REASONS`:

* ``unknown_channel``: a channel the client never advertised, or one on another topic;
* ``encoding``: an encoding other than ``json`` or ``cdr``;
* ``too_large``: more than ``max_bytes``;
* ``rate``: above the channel's token bucket (``rate_max_hz`` sustained, ``burst`` at once);
* ``parse``: not a valid message of the topic's type (JSON fields and ranges, or CDR).

:class:`HandWatch` is the pilot-mode hand: the client's last hand while it keeps sending, the
hand off (the stick returns to its zero point, sec:req requirement 2) once it has been silent for
the timeout. Thread-safe (the WebSocket server calls from its own thread). No rclpy here.
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import dataclass

from force_feedback.hand import MODE_FORCE, MODE_POSITION, HandInput, validate_hand

__all__ = [
    "PILOT_INPUTS",
    "pilot_inputs",
    "REASONS",
    "ClientInputGuard",
    "HandWatch",
    "hand_from_json",
    "joy_from_json",
    "ClientMessageError",
]

HAND_TOPIC, JOY_TOPIC = "/pilot/hand", "/joy"  # root-namespace names: the kinds of pilot input
PILOT_INPUTS = {HAND_TOPIC: "tiltwing_msgs/msg/PilotHand", JOY_TOPIC: "sensor_msgs/msg/Joy"}
REASONS = ("unknown_channel", "encoding", "too_large", "rate", "parse")
ENCODINGS = ("json", "cdr")


class ClientMessageError(ValueError):
    """A client message is not a valid message of its topic's type."""


def _finite_list(obj, key: str, n: int | None, lo: float | None = None, hi: float | None = None) -> list:
    v = obj.get(key)
    if not isinstance(v, list) or (n is not None and len(v) != n):
        raise ClientMessageError(f"{key}: expected a list of {n if n is not None else 'any number of'} numbers")
    out = []
    for i, x in enumerate(v):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise ClientMessageError(f"{key}[{i}] = {x!r} is not a finite number")
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            raise ClientMessageError(f"{key}[{i}] = {x!r} outside [{lo}, {hi}]")
        out.append(float(x))
    return out


def _object(data: bytes, allowed: set[str]) -> dict:
    try:
        obj = json.loads(bytes(data).decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise ClientMessageError(f"not JSON: {exc}") from None
    if not isinstance(obj, dict):
        raise ClientMessageError("expected a JSON object")
    unknown = set(obj) - allowed
    if unknown:
        raise ClientMessageError(f"unknown fields {sorted(unknown)}")
    return obj


def hand_from_json(data: bytes) -> HandInput:
    """A tiltwing_msgs/PilotHand in JSON (its field names; ``header`` ignored, the node stamps)
    -> HandInput. ``hand_on`` (bool) is required; ``mode`` defaults to MODE_POSITION on every
    axis, ``position`` (deflections in [-1, 1]) and ``force_n`` (N) to zeros, ``dh`` to 0 and
    must be -1, 0 or +1 (the three-position heave switch)."""
    obj = _object(data, {"header", "hand_on", "mode", "force_n", "position", "dh"})
    if not isinstance(obj.get("hand_on"), bool):
        raise ClientMessageError("hand_on: expected true or false")
    mode = obj.get("mode", [MODE_POSITION] * 3)
    if (
        not isinstance(mode, list)
        or len(mode) != 3
        or any(isinstance(m, bool) or m not in (MODE_FORCE, MODE_POSITION) for m in mode)
    ):
        raise ClientMessageError("mode: expected 3 values, each 0 (force) or 1 (position)")
    position = _finite_list(obj, "position", 3, -1.0, 1.0) if "position" in obj else [0.0] * 3
    force = _finite_list(obj, "force_n", 3) if "force_n" in obj else [0.0] * 3
    dh = obj.get("dh", 0)
    if isinstance(dh, bool) or dh not in (-1, 0, 1):
        raise ClientMessageError(f"dh = {dh!r}: the heave switch is -1, 0 or +1")
    return HandInput(
        hand_on=obj["hand_on"], mode=[int(m) for m in mode], force_n=force, position=position, dh=float(dh)
    )


def hand_from_cdr(data: bytes) -> HandInput:
    """A serialized tiltwing_msgs/PilotHand -> HandInput, checked as :func:`hand_from_json`."""
    from tiltwing_common.cdr import CdrError, codec
    from tiltwing_msgs.msg import PilotHand

    c = codec(PilotHand)
    try:
        v = c.decode(bytes(data))
    except (CdrError, Exception) as exc:  # noqa: BLE001 - any decode failure is a bad message
        raise ClientMessageError(f"not a PilotHand in CDR: {exc}") from None
    i = c.index("hand_on")
    hand = HandInput(
        hand_on=bool(v[i]),
        mode=list(v[i + 1 : i + 4]),
        force_n=list(v[i + 4 : i + 7]),
        position=list(v[i + 7 : i + 10]),
        dh=float(v[i + 10]),
    )
    try:
        validate_hand(hand)
    except ValueError as exc:
        raise ClientMessageError(str(exc)) from None
    if any(abs(p) > 1.0 for p in hand.position) or hand.dh not in (-1.0, 0.0, 1.0):
        raise ClientMessageError("position outside [-1, 1] or dh not -1, 0, +1")
    return hand


def joy_from_json(data: bytes) -> tuple[list[float], list[int]]:
    """A sensor_msgs/Joy in JSON (``axes`` numbers in [-1, 1], ``buttons`` integers 0/1; at most
    64 and 128 of them) -> (axes, buttons)."""
    obj = _object(data, {"header", "axes", "buttons"})
    axes = _finite_list(obj, "axes", None, -1.0, 1.0)
    buttons = obj.get("buttons", [])
    if (
        not isinstance(buttons, list)
        or len(axes) > 64
        or len(buttons) > 128
        or any(isinstance(b, bool) or b not in (0, 1) for b in buttons)
    ):
        raise ClientMessageError("buttons: expected a list of 0/1 (at most 128), axes at most 64")
    return axes, [int(b) for b in buttons]


def joy_from_cdr(data: bytes) -> tuple[list[float], list[int]]:
    """A serialized sensor_msgs/Joy -> (axes, buttons), checked as :func:`joy_from_json`."""
    from sensor_msgs.msg import Joy

    from tiltwing_common.cdr import codec

    c = codec(Joy)
    try:
        v = c.decode(bytes(data))
    except Exception as exc:  # noqa: BLE001 - any decode failure is a bad message
        raise ClientMessageError(f"not a Joy in CDR: {exc}") from None
    axes, buttons = list(v[c.index("axes")]), list(v[c.index("buttons")])
    return joy_from_json(json.dumps({"axes": axes, "buttons": buttons}).encode())


PARSERS = {
    (HAND_TOPIC, "json"): hand_from_json,
    (HAND_TOPIC, "cdr"): hand_from_cdr,
    (JOY_TOPIC, "json"): joy_from_json,
    (JOY_TOPIC, "cdr"): joy_from_cdr,
}


def pilot_inputs(resolve=lambda name: "/" + name) -> dict[str, str]:
    """{fully qualified topic: kind (HAND_TOPIC or JOY_TOPIC)} of the pilot inputs, each relative
    name (``pilot/hand``, ``joy``) resolved by ``resolve`` (the node's resolve_topic_name, which
    applies its namespace and remappings; the default is the root namespace)."""
    return {resolve(kind.lstrip("/")): kind for kind in PILOT_INPUTS}


@dataclass
class _Channel:
    topic: str
    encoding: str
    tokens: float
    t_last: float


class ClientInputGuard:
    """Client channels, their token buckets and the drop counts (module docstring)."""

    def __init__(
        self,
        rate_max_hz: float = 250.0,
        burst: int = 25,
        max_bytes: int = 4096,
        clock=time.monotonic,
        inputs: dict[str, str] | None = None,
    ):
        """``inputs``: {topic a client may publish on: its kind} (:func:`pilot_inputs`; default
        the root-namespace names)."""
        self.rate_max_hz, self.burst, self.max_bytes, self.clock = rate_max_hz, burst, max_bytes, clock
        self.inputs = dict(inputs) if inputs is not None else pilot_inputs()
        self._channels: dict[tuple, _Channel] = {}
        self._lock = threading.Lock()
        self.dropped = {r: 0 for r in REASONS}
        self.accepted = 0
        self.last_error = ""

    def advertise(self, client_id: int, channel_id: int, topic: str, encoding: str) -> str | None:
        """Record a client channel; returns why its messages will be dropped, or None."""
        with self._lock:
            self._channels[(client_id, channel_id)] = _Channel(topic, encoding, float(self.burst), self.clock())
        if topic not in self.inputs:
            return f"{topic} is not a pilot-input topic ({', '.join(self.inputs)})"
        if encoding not in ENCODINGS:
            return f"encoding {encoding!r} is not one of {', '.join(ENCODINGS)}"
        return None

    def unadvertise(self, client_id: int, channel_id: int) -> None:
        with self._lock:
            self._channels.pop((client_id, channel_id), None)

    def forget_client(self, client_id: int) -> None:
        with self._lock:
            for key in [k for k in self._channels if k[0] == client_id]:
                del self._channels[key]

    def _drop(self, reason: str, why: str = "") -> None:
        self.dropped[reason] += 1
        self.last_error = f"{reason}: {why}" if why else reason

    def accept(self, client_id: int, channel_id: int, data: bytes):
        """(kind, value) of a message to forward (kind: HAND_TOPIC or JOY_TOPIC, whatever name
        the topic resolved to), or None when it is dropped (and counted)."""
        with self._lock:
            ch = self._channels.get((client_id, channel_id))
            if ch is None or ch.topic not in self.inputs:
                self._drop("unknown_channel", ch.topic if ch else f"channel {channel_id}")
                return None
            if ch.encoding not in ENCODINGS:
                self._drop("encoding", ch.encoding)
                return None
            if len(data) > self.max_bytes:
                self._drop("too_large", f"{len(data)} B")
                return None
            now = self.clock()
            ch.tokens = min(float(self.burst), ch.tokens + (now - ch.t_last) * self.rate_max_hz)
            ch.t_last = now
            if ch.tokens < 1.0:
                self._drop("rate", ch.topic)
                return None
            ch.tokens -= 1.0
            topic, kind, encoding = ch.topic, self.inputs[ch.topic], ch.encoding
        try:
            value = PARSERS[(kind, encoding)](data)
        except ClientMessageError as exc:
            with self._lock:
                self._drop("parse", f"{topic}: {exc}")
            return None
        with self._lock:
            self.accepted += 1
        return kind, value

    def counts(self) -> dict:
        """{'accepted': n, 'dropped': {reason: n}, 'last_error': text}: a snapshot."""
        with self._lock:
            return {"accepted": self.accepted, "dropped": dict(self.dropped), "last_error": self.last_error}


class HandWatch:
    """The pilot-mode hand: the last client hand while it is fresher than ``timeout_s`` (wall s),
    else the hand off the stick with the heave switch at hold (sec:req requirement 2)."""

    def __init__(self, timeout_s: float, clock=time.monotonic):
        self.timeout_s, self.clock = timeout_s, clock
        self._hand, self._t = HandInput.off(), -math.inf
        self._lock = threading.Lock()

    def update(self, hand: HandInput) -> None:
        with self._lock:
            self._hand, self._t = hand, self.clock()

    def current(self) -> HandInput:
        with self._lock:
            if self.clock() - self._t > self.timeout_s:
                return HandInput.off(dh=0.0)
            return self._hand
