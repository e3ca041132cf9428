"""recorded_pilot node: flies the hand of an earlier run (pilot_interface.recorded_pilot) on sim time.

Like scripted_pilot: subscribes /fdm/state, takes simulation time from its stamps, and publishes
/pilot/hand on the first state and then at rate_hz, in the state's callback (as scripted_pilot,
which says why): the recorded hand sample stamped at or
before that time. With exit_when_done the process exits 0 once the simulation time has passed the
last sample (so a launch ends with the recording). ``tiltwing refly`` writes the recording from a
bag and starts this node through ``tiltwing launch --pilot recorded --hand FILE``.
"""

from __future__ import annotations

import sys

from builtin_interfaces.msg import Time
from rclpy.node import Node

from tiltwing_common.lockstep import StateRate, stamp_ns
from tiltwing_common.params import ParamError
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
from .pilot_schema import RECORDED_SCHEMA
from .recorded_pilot import HandRecording, RecordedPilot, RecordingError


class RecordedPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("recorded_pilot", **node_options)
        self.p = p = declare_and_validate(self, RECORDED_SCHEMA)
        if not p["hand_path"]:
            raise ParamError(
                "recorded_pilot: parameter hand_path is empty; give the hand recording "
                "(CSV, written by `tiltwing refly`) with -p hand_path:=FILE"
            )
        try:
            self.pilot = RecordedPilot(HandRecording.load_csv(p["hand_path"]))
        except RecordingError as exc:
            raise ParamError(str(exc)) from None
        self.have_state = False
        self.rate = StateRate(p["rate_hz"])
        self.set_time = clock_from_stamps(self)  # sim time from the state stamps, not /clock
        self.pub = self.create_publisher(PilotHand, "pilot/hand", publisher_qos())
        # lockstep: the state once the loop\'s edges are matched (rule 6)
        hold_for_partners(
            self, p, lambda: self.create_subscription(AircraftState, "fdm/state", self.on_state, 10, raw=True)
        )
        self.get_logger().info(
            f"{len(self.pilot.recording)} hand samples to {self.pilot.end_s:.2f} s "
            f"from {p['hand_path']}; waiting for /fdm/state"
        )

    def on_state(self, data: bytes) -> None:
        sec, nanosec, _ = state_cdr_to_outputs(data)
        self.have_state = True
        self.set_time(Time(sec=sec, nanosec=nanosec))
        if self.rate.due(stamp_ns(sec, nanosec)):  # the first state, then at rate_hz
            self.tick()

    def tick(self) -> None:
        if not self.have_state:
            return
        now = self.get_clock().now()
        hand = self.pilot.step(now.nanoseconds * 1e-9)
        sec, nanosec = divmod(now.nanoseconds, 1_000_000_000)
        self.pub.publish(hand_to_cdr(hand, sec, nanosec))
        if self.pilot.done and self.p["exit_when_done"]:
            self.get_logger().info(f"recording flown to its end at {self.pilot.end_s:.2f} s")
            request_exit(self, 0)


def main(argv=None) -> int:
    return run_node(RecordedPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
