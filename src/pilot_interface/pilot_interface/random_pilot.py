"""A pilot that flies a given sequence of stick and heave pieces (for property-based envelope tests).

Each piece holds for ``duration_s`` and sets the hand on the three stick axes x, y, z (deflection in
[-1, 1], hand holding the position, MODE_POSITION) and the heave switch (-1 sink, 0 hold, +1 climb):

* ``step``: jump to ``target`` and hold it (a full deflection is a step to +-1);
* ``ramp``: move linearly from where the previous piece ended to ``target`` over the piece;
* ``reversal``: rapid reversals, a square wave between +target and -target with period
  ``period_s`` (first half +target).

The heave switch is set at the start of each piece. After the last piece the hand holds the last
value. Times are relative to the pilot's first step. Which sequences to fly is the caller's
choice (test/mission draws them with hypothesis). No rclpy here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from force_feedback.hand import HandInput

KINDS = ("step", "ramp", "reversal")


@dataclass(frozen=True)
class Piece:
    """One piece of a stick sequence (module docstring). target = (x, y, z) deflections."""

    kind: str
    duration_s: float
    target: tuple
    heave: int = 0
    period_s: float = 1.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"piece kind {self.kind!r} is not one of {KINDS}")
        if not (math.isfinite(self.duration_s) and self.duration_s > 0.0):
            raise ValueError(f"piece duration_s = {self.duration_s} must be > 0")
        if len(self.target) != 3 or not all(math.isfinite(v) and -1.0 <= v <= 1.0 for v in self.target):
            raise ValueError(f"piece target {self.target} must be three deflections in [-1, 1]")
        if self.heave not in (-1, 0, 1):
            raise ValueError(f"piece heave {self.heave} must be -1, 0 or 1")
        if not (math.isfinite(self.period_s) and self.period_s > 0.0):
            raise ValueError(f"piece period_s = {self.period_s} must be > 0")

    def describe(self) -> str:
        x, y, z = self.target
        extra = f" period {self.period_s:.2f} s" if self.kind == "reversal" else ""
        return f"{self.kind} to ({x:+.2f}, {y:+.2f}, {z:+.2f}) heave {self.heave:+d} for {self.duration_s:.1f} s{extra}"


class SequencePilot:
    """step(t_s, outputs) -> HandInput flying ``pieces`` in order (module docstring)."""

    def __init__(self, pieces):
        self.pieces = list(pieces)
        if not self.pieces:
            raise ValueError("a stick sequence needs at least one piece")
        self._t0: float | None = None
        starts, prev, t = [], (0.0, 0.0, 0.0), 0.0
        for p in self.pieces:
            starts.append((t, prev))
            t += p.duration_s
            prev = (
                p.target
                if p.kind != "reversal"
                else tuple(-v if _second_half(p, p.duration_s) else v for v in p.target)
            )
        self._starts = starts
        self.total_s = t

    def deflection(self, t_rel_s: float) -> tuple[tuple, int]:
        """(x, y, z) deflection and heave at time t_rel_s after the first step."""
        for p, (t_start, prev) in zip(reversed(self.pieces), reversed(self._starts)):
            if t_rel_s >= t_start:
                tau = min(t_rel_s - t_start, p.duration_s)
                if p.kind == "step":
                    return p.target, p.heave
                if p.kind == "ramp":
                    f = tau / p.duration_s
                    return tuple(a + f * (b - a) for a, b in zip(prev, p.target)), p.heave
                sign = -1.0 if _second_half(p, tau) else 1.0
                return tuple(sign * v for v in p.target), p.heave
        return (0.0, 0.0, 0.0), 0

    def step(self, t_s: float, outputs) -> HandInput:
        if self._t0 is None:
            self._t0 = t_s
        (x, y, z), heave = self.deflection(t_s - self._t0)
        return HandInput.holding(x, y, z, float(heave))


def _second_half(p: Piece, tau: float) -> bool:
    return (tau % p.period_s) >= 0.5 * p.period_s
