"""command_filter node: /pilot/stick + /fdm/state -> /fcs/command (sec:pilotcontrol).

Thin wrapper around tiltwing_fcs.command_filter: the InceptorGuard applies the bad-input rules
(NaN/inf -> released and counted, out of [-1, 1] -> clipped, older than stick.timeout_s on this
node's clock -> released), the CommandFilter computes the command. One FcsCommand is published per
received AircraftState, stamped with that state's stamp (the controller pairs them in lockstep).
Parameters: params/command_filter.yaml (COMMAND_FILTER_SCHEMA).
"""
from __future__ import annotations

from rclpy.node import Node

from tiltwing_common.ros import declare_and_validate, run_node
from tiltwing_fdm.convert import state_msg_to_outputs
from tiltwing_msgs.msg import AircraftState, FcsCommand, Inceptor

from .command_filter import COMMAND_FILTER_SCHEMA, CommandFilter, InceptorGuard
from .command_filter.convert import filter_output_to_msg
from .command_filter.guard import NO_SAMPLE, NONFINITE, STALE

WARN_PERIOD_S = 2.0


class CommandFilterNode(Node):
    def __init__(self, **node_options):
        super().__init__("command_filter", **node_options)
        p = declare_and_validate(self, COMMAND_FILTER_SCHEMA)
        self.core = CommandFilter(p)
        self.guard = InceptorGuard(p["stick.timeout_s"])
        self.pub = self.create_publisher(FcsCommand, "/fcs/command", 10)
        self.create_subscription(Inceptor, "/pilot/stick", self.on_stick, 10)
        self.create_subscription(AircraftState, "/fdm/state", self.on_state, 10)
        self.get_logger().info("command_filter ready: /pilot/stick + /fdm/state -> /fcs/command")

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_stick(self, msg: Inceptor) -> None:
        kind, warning = self.guard.accept((msg.dx, msg.dy, msg.dz, msg.dh), msg.hand_on, self._now_s())
        if kind == NONFINITE:   # one call site per kind: each kind has its own throttle
            self.get_logger().warn(warning, throttle_duration_sec=WARN_PERIOD_S)
        elif kind:
            self.get_logger().warn(warning, throttle_duration_sec=WARN_PERIOD_S)

    def on_state(self, msg: AircraftState) -> None:
        g = self.guard.evaluate(self._now_s())
        if g.kind == STALE:     # NONFINITE was reported on receipt
            self.get_logger().warn(f"{g.reason}: stick released", throttle_duration_sec=WARN_PERIOD_S)
        elif g.kind == NO_SAMPLE:
            self.get_logger().warn(f"{g.reason}: stick released", throttle_duration_sec=WARN_PERIOD_S)
        try:
            out = self.core.step(g.stick, state_msg_to_outputs(msg), released=g.released)
        except ValueError as exc:
            self.get_logger().warn(f"state skipped: {exc}", throttle_duration_sec=WARN_PERIOD_S)
            return
        cmd = filter_output_to_msg(out)
        cmd.header.stamp = msg.header.stamp
        self.pub.publish(cmd)


def main(args=None) -> int:
    return run_node(CommandFilterNode, args, executor="events")


if __name__ == "__main__":
    raise SystemExit(main())
