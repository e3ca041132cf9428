"""Mission scripts (YAML) and the scripted pilot that flies them (sec:res:sim mission by default).

A script is a list of segments flown in order. Each segment holds the hand on the active stick and
the heave switch, and ends after a time or on a condition on the aircraft state::

    name: paper_mission
    default_timeout_s: 120        # for segments that end on a condition and give no timeout_s
    on_timeout: abort             # abort (hand off, script failed) or continue with the next segment
    segments:
      - name: hover_climb
        hand: {x: 0.0, y: 0.0}    # held deflections per axis x, y, z in [-1, 1] (MODE_POSITION);
                                  # axes not listed rest in the hand (MODE_FORCE with 0 N), so they
                                  # follow the stick's zero point. "hand: off" = hand off the stick.
        force: {z: 2.0}           # optional: hand force per axis in N (MODE_FORCE), not with hand: off
        heave: 1                  # heave switch -1 sink, 0 hold, +1 climb (default 0)
        until: "h > 30 m"         # condition (pilot_interface.conditions), or duration_s: 5.0
        hold_s: 0.0               # optional: the condition must hold this long
        timeout_s: 60             # optional: give up after this long (condition segments)

Units: s, N, deflections normalised. Validation errors name the file and the segment.
No rclpy here.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from force_feedback.hand import MODE_FORCE, MODE_POSITION, HandInput
from tiltwing_common.params import read_yaml_file

from .conditions import Condition, ConditionError

__all__ = ["MissionError", "Segment", "MissionScript", "Progress", "ScriptedPilot", "parse_mission", "load_mission"]

AXES = ("x", "y", "z")
SEGMENT_KEYS = {"name", "hand", "force", "heave", "until", "duration_s", "hold_s", "timeout_s", "note"}
TOP_KEYS = {"name", "default_timeout_s", "on_timeout", "segments", "description"}


class MissionError(ValueError):
    """A mission script is malformed; the message names the file and the segment."""


@dataclass
class Segment:
    """One validated segment: the hand input it holds and how it ends."""

    name: str
    hand: HandInput
    until: Condition | None = None
    duration_s: float | None = None
    hold_s: float = 0.0
    timeout_s: float = math.inf


@dataclass
class MissionScript:
    name: str
    segments: list
    on_timeout: str = "abort"


def _number(v: Any, where: str, key: str, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise MissionError(f"{where}: {key} = {v!r} is not a finite number")
    if not lo <= v <= hi:
        raise MissionError(f"{where}: {key} = {v!r} is outside [{lo:g}, {hi:g}]")
    return float(v)


def _segment(raw: Any, i: int, src: str, default_timeout: float) -> Segment:
    if not isinstance(raw, Mapping):
        raise MissionError(f"{src}: segment {i + 1}: expected a mapping, got {raw!r}")
    name = raw.get("name", f"segment_{i + 1}")
    where = f"{src}: segment {i + 1} {name!r}"
    if not isinstance(name, str) or not name:
        raise MissionError(f"{where}: name must be a non-empty text")
    unknown = set(raw) - SEGMENT_KEYS
    if unknown:
        raise MissionError(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(SEGMENT_KEYS)}")
    hand = HandInput(hand_on=True, mode=[MODE_FORCE] * 3)
    h = raw.get("hand", {})
    if h == "off" or h is False:
        hand = HandInput(hand_on=False)
        if raw.get("force"):
            raise MissionError(f"{where}: 'force' needs the hand on the stick, but hand is off")
    elif isinstance(h, Mapping):
        for axis, value in h.items():
            if axis not in AXES:
                raise MissionError(f"{where}: hand: unknown axis {axis!r}; axes are x, y, z")
            k = AXES.index(axis)
            hand.mode[k] = MODE_POSITION
            hand.position[k] = _number(value, where, f"hand.{axis}", -1.0, 1.0)
    else:
        raise MissionError(f"{where}: hand must be 'off' or a mapping of axes x, y, z to deflections")
    f = raw.get("force") or {}
    if not isinstance(f, Mapping):
        raise MissionError(f"{where}: force must be a mapping of axes x, y, z to forces in N")
    for axis, value in f.items():
        if axis not in AXES:
            raise MissionError(f"{where}: force: unknown axis {axis!r}; axes are x, y, z")
        if isinstance(h, Mapping) and axis in h:
            raise MissionError(f"{where}: axis {axis!r} is given both a hand position and a force")
        hand.force_n[AXES.index(axis)] = _number(value, where, f"force.{axis}", -1e3, 1e3)
    heave = raw.get("heave", 0)
    if heave not in (-1, 0, 1) or isinstance(heave, bool):
        raise MissionError(f"{where}: heave = {heave!r} must be -1 (sink), 0 (hold) or 1 (climb)")
    hand.dh = float(heave)
    has_until, has_dur = "until" in raw, "duration_s" in raw
    if has_until == has_dur:
        raise MissionError(f"{where}: give exactly one of 'until' (a condition) or 'duration_s'")
    seg = Segment(name=name, hand=hand)
    if has_dur:
        seg.duration_s = _number(raw["duration_s"], where, "duration_s", 0.0, 1e6)
    else:
        try:
            seg.until = Condition(raw["until"])
        except ConditionError as exc:
            raise MissionError(f"{where}: until: {exc}") from None
        seg.timeout_s = default_timeout
    if "hold_s" in raw:
        if not has_until:
            raise MissionError(f"{where}: hold_s applies to 'until' conditions only")
        seg.hold_s = _number(raw["hold_s"], where, "hold_s", 0.0, 1e6)
    if "timeout_s" in raw:
        seg.timeout_s = _number(raw["timeout_s"], where, "timeout_s", 1e-3, 1e6)
        if has_dur and seg.timeout_s < seg.duration_s:
            raise MissionError(f"{where}: timeout_s {seg.timeout_s:g} is shorter than duration_s {seg.duration_s:g}")
    return seg


def parse_mission(doc: Any, src: str = "mission") -> MissionScript:
    """MissionScript from a parsed YAML document (``src`` names it in errors)."""
    if not isinstance(doc, Mapping):
        raise MissionError(f"{src}: a mission script is a mapping with a 'segments' list")
    unknown = set(doc) - TOP_KEYS
    if unknown:
        raise MissionError(f"{src}: unknown key(s) {sorted(unknown)}; allowed: {sorted(TOP_KEYS)}")
    segs = doc.get("segments")
    if not isinstance(segs, list) or not segs:
        raise MissionError(f"{src}: 'segments' must be a non-empty list")
    default_timeout = _number(doc.get("default_timeout_s", 120.0), src, "default_timeout_s", 1e-3, 1e6)
    on_timeout = doc.get("on_timeout", "abort")
    if on_timeout not in ("abort", "continue"):
        raise MissionError(f"{src}: on_timeout = {on_timeout!r} must be 'abort' or 'continue'")
    segments = [_segment(raw, i, src, default_timeout) for i, raw in enumerate(segs)]
    names = [s.name for s in segments]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise MissionError(f"{src}: segment names must be unique; repeated: {dup}")
    return MissionScript(name=str(doc.get("name", os.path.basename(src))), segments=segments, on_timeout=on_timeout)


def load_mission(path: str | os.PathLike) -> MissionScript:
    """MissionScript from a YAML file (MissionError naming the file when unreadable or malformed)."""
    path = os.fspath(path)
    return parse_mission(read_yaml_file(path, "mission script", MissionError), path)


@dataclass
class Progress:
    """Where the scripted pilot is: current segment, segments reached (name, end time in s), outcome."""

    index: int = 0
    name: str = ""
    segment_start_s: float = 0.0
    reached: list = field(default_factory=list)
    timeouts: list = field(default_factory=list)  # messages of segments that timed out
    done: bool = False
    failed: bool = False
    message: str = ""


class ScriptedPilot:
    """Flies a MissionScript: step(t_s, outputs) -> HandInput at the caller's (simulation) time.

    ``outputs`` is an AircraftOutputs (tiltwing_common.aircraft_state). At most one segment ends per step;
    a condition true at a segment's start ends it at the next step. Events (segment reached,
    timed out, script done) are queued as texts; events() returns and clears them.
    """

    def __init__(self, script: MissionScript):
        self.script = script
        self.progress = Progress(name=script.segments[0].name)
        self._started = False
        self._held_since: float | None = None
        self._events: list[str] = []

    def events(self) -> list[str]:
        out, self._events = self._events, []
        return out

    def _start(self, i: int, t_s: float, outputs) -> None:
        p = self.progress
        p.index, p.name, p.segment_start_s = i, self.script.segments[i].name, t_s
        self._held_since = None
        seg = self.script.segments[i]
        if seg.until is not None:
            seg.until.reset(outputs)
        self._events.append(
            f"segment {i + 1} {seg.name!r} started at t={t_s:.2f} s ({i + 1} of {len(self.script.segments)})"
        )

    def _finish(self, t_s: float, outputs, timed_out: bool) -> None:
        p, seg = self.progress, self.script.segments[self.progress.index]
        if timed_out:
            cond = f"condition {seg.until.text!r} not met ({seg.until.status(outputs)})" if seg.until else "time"
            msg = f"segment {p.index + 1} {seg.name!r} timed out at t={t_s:.2f} s after {seg.timeout_s:g} s: {cond}"
            p.timeouts.append(msg)
            self._events.append(msg)
            if self.script.on_timeout == "abort":
                p.done, p.failed, p.message = True, True, msg
                return
        else:
            p.reached.append((seg.name, t_s))
            self._events.append(
                f"segment {p.index + 1} {seg.name!r} reached at t={t_s:.2f} s"
                + (f" ({seg.until.status(outputs)})" if seg.until else "")
            )
        if p.index + 1 < len(self.script.segments):
            self._start(p.index + 1, t_s, outputs)
        else:
            p.done = True
            p.failed = bool(p.timeouts)
            p.message = f"mission {self.script.name!r} complete at t={t_s:.2f} s" + (
                f" with {len(p.timeouts)} timed-out segment(s)" if p.timeouts else ""
            )
            self._events.append(p.message)

    def step(self, t_s: float, outputs) -> HandInput:
        """The hand input for time t_s (s) given the aircraft state; advances the script."""
        if not self._started:
            self._started = True
            self._start(0, t_s, outputs)
        p = self.progress
        if not p.done:
            seg = self.script.segments[p.index]
            elapsed = t_s - p.segment_start_s
            if seg.duration_s is not None:
                if elapsed >= seg.duration_s - 1e-9:
                    self._finish(t_s, outputs, timed_out=False)
            elif seg.until.met(outputs):
                if self._held_since is None:
                    self._held_since = t_s
                if t_s - self._held_since >= seg.hold_s - 1e-9:
                    self._finish(t_s, outputs, timed_out=False)
                elif elapsed >= seg.timeout_s - 1e-9:
                    self._finish(t_s, outputs, timed_out=True)
            else:
                self._held_since = None
                if elapsed >= seg.timeout_s - 1e-9:
                    self._finish(t_s, outputs, timed_out=True)
        if p.done and p.failed and self.script.on_timeout == "abort":
            return HandInput.off()
        return _copy(self.script.segments[p.index].hand)


def _copy(h: HandInput) -> HandInput:
    """A copy of the segment's hand input that the caller may change (positional: the cheapest call)."""
    return HandInput(h.hand_on, h.mode[:], h.force_n[:], h.position[:], h.dh)
