"""Log times in simulation time for the recorder's ``--use-sim-time``. Pure (no rclpy).

rosbag2's recorder with ``--use-sim-time`` stamps each message with its node clock at receipt,
i.e. the last /clock it has received. Here a message gets the simulation time *at which it was
sent*: the value of the last /clock message whose send (source) time is not later than the
message's own send time. Both send times are wall clock (ns) of processes on one machine, and
the recorder can lag behind the graph by many steps (it runs niced and takes its queues in
bursts), so receive order would mix steps up; send order does not. The fdm publishes /clock
before the state of that time and the loop answers each state before the next /clock
(tiltwing_common.lockstep, rules 1 and 3), so in a lockstep bag every loop message's log time
equals its header stamp.

A message is resolved once a /clock sent after it has arrived (the /clock topic has one
publisher and arrives in order, so no earlier /clock can still come), or after ``hold_s`` of
wall time with the last /clock known (the end of a run, a stalled graph). A message sent before
the first /clock is logged at the first /clock's time: the latched topics (/tf_static,
robot_description, transient local) are sent once at start-up, before time starts, and a bag
without them shows no robot. A message of a run that never sent a /clock is not recorded; the
count is kept in ``dropped``.
"""

from __future__ import annotations

import bisect
from typing import Any

__all__ = ["SimTimeLog"]


class SimTimeLog:
    """Assigns simulation log times to messages by their send time (module docstring).

    ``on_clock(source_ns, sim_ns)`` and ``on_message(source_ns, item, wall_s)`` each return the
    ``(item, log_time_ns)`` pairs resolved by that call, in arrival order; ``due(wall_s)`` those
    pending longer than ``hold_s``; ``flush()`` all that are left."""

    def __init__(self, hold_s: float = 1.0, keep: int = 100_000) -> None:
        self.hold_s = float(hold_s)
        self.keep = int(keep)  # /clock history kept for late messages (100 s at 1 kHz)
        self._src: list[int] = []  # send times of the /clock messages, increasing
        self._sim: list[int] = []  # their simulation times
        self._pending: list[tuple[int, Any, float]] = []
        self.dropped = 0
        self._pruned = False

    @property
    def started(self) -> bool:
        return bool(self._src)

    def on_clock(self, source_ns: int, sim_ns: int) -> list[tuple[Any, int]]:
        source_ns = int(source_ns)
        if self._src and source_ns < self._src[-1]:
            return []  # out of order (a second /clock publisher): ignored
        self._src.append(source_ns)
        self._sim.append(int(sim_ns))
        if len(self._src) > self.keep:
            del self._src[: len(self._src) - self.keep]
            del self._sim[: len(self._sim) - self.keep]
            self._pruned = True
        return self._resolve(lambda s: s <= source_ns)

    def on_message(self, source_ns: int, item: Any, wall_s: float) -> list[tuple[Any, int]]:
        source_ns = int(source_ns)
        if self._src and source_ns <= self._src[-1]:
            log = self._lookup(source_ns)
            if log is None:
                self.dropped += 1
                return []
            return [(item, log)]
        self._pending.append((source_ns, item, wall_s))
        return []

    def due(self, wall_s: float) -> list[tuple[Any, int]]:
        """Messages pending longer than hold_s, with the last /clock known; before the first
        /clock nothing is due (a graph that has not started its time yet: the latched start-up
        messages wait for it however long the start takes)."""
        if not self._sim:
            return []
        return self._resolve(lambda s: True, older_than=wall_s - self.hold_s)

    def flush(self) -> list[tuple[Any, int]]:
        return self._resolve(lambda s: True)

    def _lookup(self, source_ns: int) -> int | None:
        """Simulation time of the last /clock sent at or before ``source_ns``; the first /clock's
        (the oldest kept) for a message sent before it; None while there is no /clock at all."""
        if not self._sim:
            return None
        i = bisect.bisect_right(self._src, source_ns) - 1
        return self._sim[max(i, 0)]

    def _resolve(self, known, older_than: float | None = None) -> list[tuple[Any, int]]:
        out, keep = [], []
        for source_ns, item, wall_s in self._pending:
            if known(source_ns) and (older_than is None or wall_s <= older_than):
                log = self._lookup(source_ns)
                if log is None:
                    self.dropped += 1
                else:
                    out.append((item, log))
            else:
                keep.append((source_ns, item, wall_s))
        self._pending = keep
        return out
