"""A recorded pilot: the hand of an earlier run (tiltwing_msgs/PilotHand samples), flown again by
simulation time.

The recording is a plain CSV file (one row per /pilot/hand sample, a header naming the columns,
stamps in seconds of simulation time), written by ``tiltwing refly`` from a bag and readable by
any spreadsheet. :class:`RecordedPilot` gives at simulation time t the newest sample stamped at or
before t (zero-order hold, as the stick saw the hand in the recorded run); before the first
sample the hand is off; after the last one the last is held and :attr:`RecordedPilot.done` is
true. No rclpy here.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from force_feedback.hand import HandInput, validate_hand

__all__ = ["COLUMNS", "HandRecording", "RecordedPilot", "RecordingError"]

COLUMNS = (
    "t_s",
    "hand_on",
    "mode_x",
    "mode_y",
    "mode_z",
    "force_x_n",
    "force_y_n",
    "force_z_n",
    "position_x",
    "position_y",
    "position_z",
    "dh",
)
# s: a sample stamped up to this much after t still counts as "at t" (stamps are integer ns; a
# float sum of steps lands within a few ns of the stamp of the same step)
STAMP_SLACK_S = 1e-6


class RecordingError(ValueError):
    """A hand recording that cannot be flown (missing file, bad header, non-finite value, ...)."""


@dataclass
class HandRecording:
    """Hand samples: stamps t_s (n, s, increasing) and the PilotHand fields per sample."""

    t_s: np.ndarray
    hand_on: np.ndarray  # (n,) bool
    mode: np.ndarray  # (n, 3) int: MODE_FORCE / MODE_POSITION per axis x, y, z
    force_n: np.ndarray  # (n, 3) N
    position: np.ndarray  # (n, 3) deflection, [-1, 1]
    dh: np.ndarray  # (n,) heave switch -1 / 0 / +1

    @classmethod
    def from_hands(cls, stamped: list[tuple[float, HandInput]]) -> HandRecording:
        """From (stamp s, HandInput) pairs in any order (sorted by stamp; a repeated stamp keeps
        the later sample)."""
        last: dict[float, HandInput] = {}
        for t, h in stamped:
            last[float(t)] = h
        ts = sorted(last)
        hs = [last[t] for t in ts]
        return cls(
            np.array(ts, dtype=float),
            np.array([bool(h.hand_on) for h in hs], dtype=bool),
            np.array([list(h.mode) for h in hs], dtype=int).reshape(-1, 3),
            np.array([list(h.force_n) for h in hs], dtype=float).reshape(-1, 3),
            np.array([list(h.position) for h in hs], dtype=float).reshape(-1, 3),
            np.array([float(h.dh) for h in hs], dtype=float),
        )

    def __len__(self) -> int:
        return int(self.t_s.size)

    def hand(self, k: int) -> HandInput:
        return HandInput(
            hand_on=bool(self.hand_on[k]),
            mode=[int(m) for m in self.mode[k]],
            force_n=[float(f) for f in self.force_n[k]],
            position=[float(p) for p in self.position[k]],
            dh=float(self.dh[k]),
        )

    def save_csv(self, path: str | Path) -> Path:
        path = Path(path)
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            for k in range(len(self)):
                w.writerow(
                    [
                        repr(float(self.t_s[k])),
                        int(self.hand_on[k]),
                        *map(int, self.mode[k]),
                        *map(repr, map(float, self.force_n[k])),
                        *map(repr, map(float, self.position[k])),
                        repr(float(self.dh[k])),
                    ]
                )
        return path

    @classmethod
    def load_csv(cls, path: str | Path) -> HandRecording:
        """Read a recording written by :meth:`save_csv`; RecordingError naming the file, the row
        and the column for anything that cannot be flown."""
        path = Path(path)
        try:
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        except OSError as exc:
            raise RecordingError(f"{path}: cannot read the hand recording ({exc.strerror})") from None
        if not rows or tuple(rows[0]) != COLUMNS:
            raise RecordingError(f"{path}: first row must name the columns {','.join(COLUMNS)}")
        if len(rows) < 2:
            raise RecordingError(f"{path}: no hand samples")
        stamped = []
        for i, row in enumerate(rows[1:], start=2):
            if len(row) != len(COLUMNS):
                raise RecordingError(f"{path}: row {i} has {len(row)} values, {len(COLUMNS)} expected")
            try:
                v = [float(x) for x in row]
            except ValueError:
                raise RecordingError(f"{path}: row {i}: a value is not a number") from None
            if not all(math.isfinite(x) for x in v):
                bad = COLUMNS[next(j for j, x in enumerate(v) if not math.isfinite(x))]
                raise RecordingError(f"{path}: row {i}, column {bad}: not finite")
            hand = HandInput(
                hand_on=bool(v[1]), mode=[int(m) for m in v[2:5]], force_n=v[5:8], position=v[8:11], dh=v[11]
            )
            try:
                validate_hand(hand)
            except ValueError as exc:
                raise RecordingError(f"{path}: row {i}: {exc}") from None
            stamped.append((v[0], hand))
        times = [t for t, _ in stamped]
        if any(b < a for a, b in zip(times, times[1:])):
            raise RecordingError(f"{path}: stamps (column t_s) must not decrease")
        return cls.from_hands(stamped)


class RecordedPilot:
    """Flies a HandRecording: step(t_s, y) -> HandInput, the newest sample stamped <= t_s."""

    def __init__(self, recording: HandRecording):
        if len(recording) == 0:
            raise RecordingError("hand recording without samples")
        self.recording = recording
        self.done = False

    @property
    def end_s(self) -> float:
        """Stamp of the last sample, s of simulation time."""
        return float(self.recording.t_s[-1])

    def step(self, t_s: float, y=None) -> HandInput:
        k = int(np.searchsorted(self.recording.t_s, t_s + STAMP_SLACK_S, side="right")) - 1
        self.done = t_s >= self.end_s
        if k < 0:
            return HandInput.off()
        return self.recording.hand(k)
