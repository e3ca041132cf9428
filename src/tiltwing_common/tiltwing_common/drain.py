"""DrainingExecutor: a lean executor for a node that only takes messages (the recorder).

rclpy's SingleThreadedExecutor builds a new wait set and runs a coroutine for every single
message; the EventsExecutor is cheaper but calls subscription
callbacks with the message only, so a raw subscription cannot see its message info (receive and
source timestamps), which a recorder needs. This executor waits on one wait set of every
subscription and timer of its nodes and, on each wake-up, takes *every* queued message of every
ready subscription (at most ``max_take`` per subscription), hands them to their callbacks in
receive-time order (message and info for a two-argument callback, the message alone otherwise),
then runs the due timers. Services, clients, guard conditions and QoS-event handlers are not
served: a node spun by it is created with ``start_parameter_services=False`` and says so.

Driven like the EventsExecutor by :func:`tiltwing_common.ros.spin` (a loop of ``spin_once``);
after a stop, :func:`tiltwing_common.ros.run_nodes` calls ``drain_pending`` once, so messages that
had arrived before the signal are still handed over (and written) before the node closes.
"""

from __future__ import annotations

import time


class DrainingExecutor:
    """Subscriptions and timers only; drains each ready subscription per wake-up (module doc)."""

    def __init__(self, context=None, max_take: int = 1000, min_wake_period_s: float = 0.0):
        """``min_wake_period_s`` > 0: a wake-up comes at least that long after the previous one, so
        messages that arrive in between are taken together (fewer wake-ups, each about as costly
        as one message; the subscriptions' queues must hold a period's worth)."""
        from rclpy.utilities import get_default_context

        self._context = context or get_default_context()
        self._min_period_s = max(0.0, float(min_wake_period_s))
        self._last_wake = None
        self._nodes: list = []
        self._max_take = int(max_take)
        self._wait_set = None
        self._key = None

    def add_node(self, node) -> bool:
        if node in self._nodes:
            return False
        self._nodes.append(node)
        return True

    def remove_node(self, node) -> None:
        if node in self._nodes:
            self._nodes.remove(node)

    def get_nodes(self) -> list:
        return list(self._nodes)

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        self._nodes.clear()
        self._wait_set = None
        return True

    def _wait(self, subs: list, timers: list, timeout_sec: float | None):
        """Wait until a subscription or timer is ready (or the timeout): the ready handles."""
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

        key = (tuple(map(id, subs)), tuple(map(id, timers)))
        if key != self._key:
            self._wait_set = _rclpy.WaitSet(len(subs), 0, len(timers), 0, 0, 0, self._context.handle)
            self._key = key
        ws = self._wait_set
        ws.clear_entities()
        for sub in subs:
            ws.add_subscription(sub.handle)
        for tmr in timers:
            ws.add_timer(tmr.handle)
        ws.wait(-1 if timeout_sec is None else int(timeout_sec * 1e9))
        return set(ws.get_ready_entities("subscription")), set(ws.get_ready_entities("timer"))

    def drain_pending(self, max_rounds: int = 1000) -> int:
        """Take what is still queued, without waiting (at shutdown: nothing received is lost);
        the number of messages handed over."""
        total = 0
        for _ in range(max_rounds):
            n = self.spin_once(timeout_sec=0.0)
            total += n
            if n == 0:
                return total
        return total

    def spin_once(self, timeout_sec: float | None = None) -> int:
        """One wake-up: take every queued message of the ready subscriptions, then due timers;
        the number of messages handed over."""
        from rclpy.executors import ExternalShutdownException

        from .private_api import subscription_takes_info

        subs = [s for n in self._nodes for s in n.subscriptions]
        timers = [t for n in self._nodes for t in n.timers]
        if not subs and not timers:
            time.sleep(timeout_sec or 0.0)
            return 0
        if self._min_period_s > 0.0 and self._last_wake is not None:
            rest = self._last_wake + self._min_period_s - time.monotonic()
            if rest > 0.0:
                time.sleep(min(rest, self._min_period_s))
        subs_ready, timers_ready = self._wait(subs, timers, timeout_sec)
        if self._min_period_s > 0.0:
            self._last_wake = time.monotonic()
        if not self._context.ok():
            raise ExternalShutdownException()
        batch = []
        for sub in subs:
            if sub.handle.pointer not in subs_ready:
                continue
            with_info = subscription_takes_info(sub)
            for _ in range(self._max_take):
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
                if taken is None:
                    break
                batch.append((taken[1]["received_timestamp"], len(batch), sub.callback, with_info, taken))
        batch.sort()
        for _, _, callback, with_info, (msg, info) in batch:
            if with_info:
                callback(msg, info)
            else:
                callback(msg)
        for tmr in timers:
            if tmr.handle.pointer in timers_ready and tmr.handle.is_timer_ready():
                tmr.handle.call_timer()
                tmr.callback()
        return len(batch)
