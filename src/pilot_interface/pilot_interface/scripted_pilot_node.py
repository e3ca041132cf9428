"""scripted_pilot node: flies a mission script (default: the sec:res:sim mission) on sim time.

Subscribes /fdm/state (AircraftState), publishes /pilot/hand (PilotHand) on the first state and then
at rate_hz, in the state's own callback: on each state stamped at least 1/rate_hz after the last
hand, flying that state and stamped with it (tiltwing_common.lockstep, rule 7: the stick waits for
it in lockstep; a sim-time timer answered some states late). With use_sim_time its clock
follows the state stamps, see
tiltwing_common.ros.clock_from_stamps), logs each segment started / reached / timed out. With exit_when_done the
process exits 0 when the script completes and 1 (segment named) when a segment timed out. State
and hand are taken and published serialized (tiltwing_common.cdr says why).
"""

from __future__ import annotations

import sys

from builtin_interfaces.msg import Time
from rclpy.node import Node

from tiltwing_common.lockstep import StateRate, stamp_ns
from tiltwing_common.params import ParamError, find_params_file
from tiltwing_common.ros import (
    clock_from_stamps,
    declare_and_validate,
    hold_for_partners,
    publisher_qos,
    request_exit,
    run_node,
)
from tiltwing_common.state_convert import state_cdr_to_outputs
from tiltwing_msgs.msg import AircraftState, PilotHand

from .messages import hand_to_cdr
from .mission_script import MissionError, ScriptedPilot, load_mission
from .pilot_schema import SCRIPTED_SCHEMA


class ScriptedPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("scripted_pilot", **node_options)
        self.p = p = declare_and_validate(self, SCRIPTED_SCHEMA)
        path = p["script_path"] or find_params_file("missions/paper_mission.yaml")
        try:
            self.pilot = ScriptedPilot(load_mission(path))
        except MissionError as exc:
            raise ParamError(str(exc)) from None
        self.state = None
        self.rate = StateRate(p["rate_hz"])
        self.set_time = clock_from_stamps(self)  # sim time from the state stamps, not /clock
        self.pub = self.create_publisher(PilotHand, "pilot/hand", publisher_qos())
        # lockstep: the state once the loop\'s edges are matched (rule 6)
        hold_for_partners(
            self, p, lambda: self.create_subscription(AircraftState, "fdm/state", self.on_state, 10, raw=True)
        )
        self.get_logger().info(
            f"mission {self.pilot.script.name!r} from {path}: "
            f"{len(self.pilot.script.segments)} segments; waiting for /fdm/state"
        )

    def on_state(self, data: bytes) -> None:
        """A serialized AircraftState (raw subscription, state_convert.state_cdr_to_outputs)."""
        sec, nanosec, self.state = state_cdr_to_outputs(data)
        self.set_time(Time(sec=sec, nanosec=nanosec))  # after the state: a tick at t_k flies y_k
        if self.rate.due(stamp_ns(sec, nanosec)):  # the first state, then at rate_hz
            self.tick()

    def tick(self) -> None:
        if self.state is None:
            return
        now = self.get_clock().now()
        hand = self.pilot.step(now.nanoseconds * 1e-9, self.state)
        sec, nanosec = divmod(now.nanoseconds, 1_000_000_000)
        self.pub.publish(hand_to_cdr(hand, sec, nanosec))
        for event in self.pilot.events():
            if "timed out" in event:  # rclpy wants one severity per call site
                self.get_logger().error(event)
            else:
                self.get_logger().info(event)
        prog = self.pilot.progress
        if prog.done and self.p["exit_when_done"]:
            if prog.failed:
                print(f"error: {prog.timeouts[0] if prog.timeouts else prog.message}", file=sys.stderr, flush=True)
            request_exit(self, 1 if prog.failed else 0)


def main(argv=None) -> int:
    return run_node(ScriptedPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
