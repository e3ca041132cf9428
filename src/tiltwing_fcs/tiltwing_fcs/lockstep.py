"""The controller's side of the lockstep protocol (tiltwing_common.lockstep, rules 2 and 5). Pure.

State k (stamp t_k) is computed with the FcsCommand stamped t_k, or, once ``wait_s`` (wall
clock) has passed since state k arrived, with the latest command; if no command ever arrived,
with a hold command: the velocity v^C and heading of the first state answered that way, wings
level (the aircraft holds its flight state). Each state is answered once; a state repeated with
the same seq (the fdm republishes its first state until a command comes) gets the cached answer
again. Stamps are integer nanoseconds.
"""

from __future__ import annotations

import numpy as np

from tiltwing_common.lockstep import HOLD, LATEST, MATCHED, StampPairing

from .interfaces import FilterOutput

__all__ = ["HOLD", "LATEST", "MATCHED", "LockstepPairing", "hold_command"]


def hold_command(outputs) -> FilterOutput:
    """Hold the current flight state: v^C as it is, wings level, pitch 0, current heading."""
    return FilterOutput(
        t_s=float(outputs.t_s),
        v_c_d_mps=np.array(outputs.v_c_mps, float),
        euler_d_rad=np.array([0.0, 0.0, float(outputs.euler_rad[2])]),
    )


class LockstepPairing(StampPairing):
    """Which (state, command) pair to compute next (module docstring)."""

    def __init__(self, wait_s: float, keep: int = 64):
        super().__init__(wait_s, fallback=hold_command, keep=keep)

    def on_command(self, stamp_ns: int, cmd: FilterOutput) -> None:
        self.on_partner(stamp_ns, cmd)

    def on_state(self, stamp_ns: int, outputs, wall_s: float) -> bool:  # type: ignore[override]
        """Store a state; False if its seq was already answered (resend the cached answer)."""
        return super().on_state(stamp_ns, outputs, int(outputs.seq), wall_s)
