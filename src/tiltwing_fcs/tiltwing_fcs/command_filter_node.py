"""command_filter node: /pilot/stick + /fdm/state -> /fcs/command (sec:pilotcontrol).

Thin wrapper around tiltwing_fcs.command_filter: the InceptorGuard applies the bad-input rules
(NaN/inf -> released and counted, out of [-1, 1] -> clipped, older than stick.timeout_s on this
node's clock -> released), the CommandFilter computes the command. One FcsCommand is published per
received AircraftState, stamped with that state's stamp (the controller pairs them in lockstep).
With use_sim_time the node's clock follows the state stamps (tiltwing_common.ros.clock_from_stamps),
so stick age is simulation time. With stick_wait_s > 0 (lockstep, where the active stick steps once
per state and stamps its sample with the state's stamp) the answer to a state waits until the stick
sample with the same stamp has arrived, at most stick_wait_s of wall time, then takes the latest
(tiltwing_common.lockstep, rules 2 and 5, StampPairing): the command for state k then uses the
stick of state k, as in the in-process chain. State 0 is answered at once, stick released: the stick
steps from state 1 on (it has no time step before), so no sample of state 0 ever comes; the same
state 0 again (the fdm republishes it until its first command) gets the same command again.
Every message is taken and published serialized (command_filter.convert *_cdr; tiltwing_common.cdr
says why). Parameters: params/command_filter.yaml (COMMAND_FILTER_SCHEMA) and stick_wait_s; the
feedback gains of command_filter.filter.LIVE_GAINS may be set while the node runs, the rest is
read-only.
"""

from __future__ import annotations

import time

from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from tiltwing_common.cdr import CdrError
from tiltwing_common.lockstep import MATCHED, PARTNER_PARAMS, StampPairing, stamp_ns
from tiltwing_common.params import Param, Schema
from tiltwing_common.ros import clock_from_stamps, declare_and_validate, hold_for_partners, publisher_qos, run_node
from tiltwing_common.state_convert import state_cdr_to_outputs
from tiltwing_msgs.msg import AircraftState, FcsCommand, Inceptor

from .command_filter import COMMAND_FILTER_SCHEMA, CommandFilter, InceptorGuard
from .command_filter.convert import filter_output_to_cdr, inceptor_from_cdr
from .command_filter.filter import LIVE_GAINS
from .command_filter.guard import NO_SAMPLE, NONFINITE, STALE

WARN_PERIOD_S = 2.0
NODE_SCHEMA = Schema(
    "command_filter",
    COMMAND_FILTER_SCHEMA.params
    + [
        Param(
            "stick_wait_s",
            0.0,
            0.0,
            10.0,
            "s",
            "lockstep: wall time a state waits for the stick "
            "sample with its stamp before the latest sample is used; 0 = answer at once",
        ),
        *PARTNER_PARAMS,
    ],
)


def _ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class CommandFilterNode(Node):
    def __init__(self, **node_options):
        super().__init__("command_filter", **node_options)
        p = declare_and_validate(
            self, NODE_SCHEMA, live=tuple(LIVE_GAINS), apply=lambda changes: self.core.set_gains(changes)
        )
        self.core = CommandFilter({k: p[k] for k in COMMAND_FILTER_SCHEMA.names()})
        self.guard = InceptorGuard(p["stick.timeout_s"])
        self.wait_s = p["stick_wait_s"]
        self.set_time = clock_from_stamps(self)
        # states wait for the stick sample of their stamp; every state is answered (no dedupe)
        self.pairing = StampPairing(self.wait_s, keep=8, answer_once=False)
        self.first = None  # (serialized state 0, its serialized command): a repeat gets it again
        self.pub = self.create_publisher(FcsCommand, "fcs/command", publisher_qos())
        # serialized in and out on the lockstep chain (tiltwing_common.cdr says why)
        self.create_subscription(Inceptor, "pilot/stick", self.on_stick, 10, raw=True)
        # lockstep: the state once the loop\'s edges are matched (rule 6)
        hold_for_partners(
            self, p, lambda: self.create_subscription(AircraftState, "fdm/state", self.on_state, 10, raw=True)
        )
        if self.wait_s > 0:
            self.create_timer(0.01, self.on_wait_timer, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info("command_filter ready: /pilot/stick + /fdm/state -> /fcs/command")

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_stick(self, data: bytes) -> None:
        """A serialized Inceptor (raw subscription, command_filter.convert.inceptor_from_cdr)."""
        try:
            sec, nanosec, deflection, hand_on = inceptor_from_cdr(data)
        except CdrError as exc:
            self.get_logger().warn(f"/pilot/stick ignored: {exc}", throttle_duration_sec=WARN_PERIOD_S)
            return
        kind, warning = self.guard.accept(deflection, hand_on, self._now_s())
        if kind == NONFINITE:  # one call site per kind: each kind has its own throttle
            self.get_logger().warn(warning, throttle_duration_sec=WARN_PERIOD_S)
        elif kind:
            self.get_logger().warn(warning, throttle_duration_sec=WARN_PERIOD_S)
        self.pairing.on_partner(stamp_ns(sec, nanosec), True)
        ready = self.pairing.ready(time.monotonic())
        if ready is not None:
            self.answer(*ready[0])

    def on_state(self, data: bytes) -> None:
        """A serialized AircraftState (raw subscription: decoded straight to AircraftOutputs)."""
        ready = self.pairing.ready(time.monotonic(), force=True)
        if ready is not None:  # a newer state: answer the waiting one now
            self.answer(*ready[0])
        sec, nanosec, outputs = state_cdr_to_outputs(data)
        stamp = Time(sec=sec, nanosec=nanosec)
        self.set_time(stamp)
        if outputs.seq == 0:  # the stick steps from state 1 on (no dt before): at once
            if self.first is not None and self.first[0] == bytes(data):
                self.pub.publish(self.first[1])  # the fdm's republish (rule 6): the same answer again
            else:
                cdr = self.answer(stamp, outputs)
                self.first = None if cdr is None else (bytes(data), cdr)
            return
        if self.wait_s <= 0:
            self.answer(stamp, outputs)
            return
        self.pairing.on_state(stamp_ns(sec, nanosec), (stamp, outputs), outputs.seq, time.monotonic())
        ready = self.pairing.ready(time.monotonic())
        if ready is not None:
            self.answer(*ready[0])

    def on_wait_timer(self) -> None:
        ready = self.pairing.ready(time.monotonic())
        if ready is None:
            return
        (stamp, outputs), _, how = ready
        if how != MATCHED:
            self.get_logger().warn(
                f"no stick sample for the state at {_ns(stamp) * 1e-9:.2f} s "
                f"within {self.wait_s:g} s: using the latest (the run is no longer "
                "repeatable)",
                throttle_duration_sec=WARN_PERIOD_S,
            )
        self.answer(stamp, outputs)

    def answer(self, stamp, outputs):
        """Step the core on this state, publish the command; the serialized command, or None."""
        g = self.guard.evaluate(self._now_s())
        if g.kind == STALE:  # NONFINITE was reported on receipt
            self.get_logger().warn(f"{g.reason}: stick released", throttle_duration_sec=WARN_PERIOD_S)
        elif g.kind == NO_SAMPLE and outputs.seq > 0:  # state 0 has no stick sample by design
            self.get_logger().warn(f"{g.reason}: stick released", throttle_duration_sec=WARN_PERIOD_S)
        try:
            out = self.core.step(g.stick, outputs, released=g.released)
        except ValueError as exc:
            self.get_logger().warn(f"state skipped: {exc}", throttle_duration_sec=WARN_PERIOD_S)
            return None
        cdr = filter_output_to_cdr(out, stamp.sec, stamp.nanosec)
        self.pub.publish(cdr)
        return cdr


def main(args=None) -> int:
    return run_node(CommandFilterNode, args, executor="events")


if __name__ == "__main__":
    raise SystemExit(main())
