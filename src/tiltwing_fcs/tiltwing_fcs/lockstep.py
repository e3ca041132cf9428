"""Pairing of aircraft states with FcsCommands for the controller node (lockstep protocol). Pure.

The fdm publishes state k (stamp t_k) and waits for the ActuatorCommand with state_seq == k; the
command filter publishes one FcsCommand per state with header.stamp == t_k. The controller computes
for state k as soon as it holds state k and a command with the same stamp, or, once wait_s (wall
clock) has passed since state k arrived, with the latest command it has; if no command ever
arrived, with a hold command: the velocity v^C and heading of the first state answered that way,
wings level (the aircraft holds its flight state). Each state is answered once; a state repeated
with the same seq (the fdm republishes its first state until a command comes) gets the cached
answer again. Stamps are integer nanoseconds.
"""
from __future__ import annotations

from collections import OrderedDict

import numpy as np

from .interfaces import FilterOutput

MATCHED, LATEST, HOLD = "matched", "latest", "hold"


def hold_command(outputs) -> FilterOutput:
    """Hold the current flight state: v^C as it is, wings level, pitch 0, current heading."""
    return FilterOutput(t_s=float(outputs.t_s), v_c_d_mps=np.array(outputs.v_c_mps, float),
                        euler_d_rad=np.array([0.0, 0.0, float(outputs.euler_rad[2])]))


class LockstepPairing:
    """Which (state, command) pair to compute next (module docstring)."""

    def __init__(self, wait_s: float, keep: int = 64):
        self.wait_s = float(wait_s)
        self.keep = int(keep)
        self.commands: OrderedDict[int, FilterOutput] = OrderedDict()
        self.latest: FilterOutput | None = None
        self.hold: FilterOutput | None = None
        self.pending = None          # (stamp_ns, outputs, wall arrival time)
        self.answered_seq = None

    def on_command(self, stamp_ns: int, cmd: FilterOutput) -> None:
        self.commands[stamp_ns] = cmd
        while len(self.commands) > self.keep:
            self.commands.popitem(last=False)
        self.latest = cmd

    def on_state(self, stamp_ns: int, outputs, wall_s: float) -> bool:
        """Store a state; False if its seq was already answered (resend the cached answer)."""
        if self.answered_seq is not None and int(outputs.seq) == self.answered_seq:
            return False
        self.pending = (stamp_ns, outputs, wall_s)
        return True

    def ready(self, wall_s: float):
        """(outputs, command, how) to compute now, or None to keep waiting."""
        if self.pending is None:
            return None
        stamp_ns, outputs, t_arr = self.pending
        cmd = self.commands.get(stamp_ns)
        how = MATCHED
        if cmd is None:
            if wall_s - t_arr < self.wait_s:
                return None
            if self.latest is not None:
                cmd, how = self.latest, LATEST
            else:
                if self.hold is None:
                    self.hold = hold_command(outputs)
                cmd, how = self.hold, HOLD
        self.pending = None
        self.answered_seq = int(outputs.seq)
        return outputs, cmd, how
