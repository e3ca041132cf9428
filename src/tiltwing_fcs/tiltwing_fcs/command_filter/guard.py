"""Inceptor guard: the command_filter node's bad-input rules as a pure class (requirement 2 of
sec:req: absence of valid input continues the current flight state).

* a sample with NaN or infinite deflections counts as released, and is counted;
* deflections outside [-1, 1] are clipped to it, with a reason, and counted;
* a sample older than the timeout (s, on the caller's clock), or no sample yet, count as released.
Released means the command filter sees a centred stick.

A valid sample with hand_on false is used as it is: an active stick with the hand off rests at its
zero point delta_0, and that deflection is an input the force feedback gives on purpose (case 2c
of sec:res:ocp). The flag is kept for information only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

AXES = ("dx", "dy", "dz", "dh")
NONFINITE, CLIPPED, STALE, NO_SAMPLE = "nonfinite", "clipped", "stale", "no_sample"


@dataclass
class GuardResult:
    stick: np.ndarray  # dx, dy, dz, dh in [-1, 1] (zeros when released)
    released: bool
    reason: str  # why released, for a warning ("" when valid)
    kind: str = ""  # NO_SAMPLE, STALE, NONFINITE or "" (valid)


class InceptorGuard:
    def __init__(self, timeout_s: float = 0.5):
        self.timeout_s = float(timeout_s)
        self.n_nonfinite = 0
        self.n_clipped = 0
        self.n_stale = 0
        self._stick = np.zeros(4)
        self._valid = False
        self._t_s: float | None = None
        self._stale = False

    def accept(self, values, hand_on: bool, t_s: float) -> tuple[str, str]:
        """Take one inceptor sample received at t_s (s); returns (kind, warning text): kind is
        NONFINITE, CLIPPED or "" (valid sample, empty text)."""
        v = np.asarray(values, dtype=float).reshape(4)
        self._t_s = float(t_s)  # hand_on is information only (module docstring)
        if not np.all(np.isfinite(v)):
            self.n_nonfinite += 1
            self._valid = False
            bad = ", ".join(f"{a}={x}" for a, x in zip(AXES, v) if not math.isfinite(x))
            return NONFINITE, f"inceptor sample with {bad} counted as released ({self.n_nonfinite} so far)"
        self._valid = True
        clipped = np.clip(v, -1.0, 1.0)
        self._stick = clipped
        if np.any(clipped != v):
            self.n_clipped += 1
            bad = ", ".join(f"{a}={x:g}" for a, x, c in zip(AXES, v, clipped) if x != c)
            return CLIPPED, f"inceptor {bad} outside [-1, 1]: clipped ({self.n_clipped} so far)"
        return "", ""

    def evaluate(self, now_s: float) -> GuardResult:
        """The stick to use at now_s (s, same clock as accept)."""
        if self._t_s is None:
            return GuardResult(np.zeros(4), True, "no inceptor sample yet", NO_SAMPLE)
        age = now_s - self._t_s
        if age > self.timeout_s:
            if not self._stale:
                self.n_stale += 1
            self._stale = True
            return GuardResult(
                np.zeros(4), True, f"inceptor stale: last sample {age:.2f} s old (timeout {self.timeout_s:g} s)", STALE
            )
        self._stale = False
        if not self._valid:
            return GuardResult(np.zeros(4), True, "last inceptor sample not finite", NONFINITE)
        return GuardResult(self._stick.copy(), False, "")
