"""controller node: the inner flight controller (tiltwing_fcs.controller) in the ROS graph.

Sub /fdm/state (tiltwing_msgs/AircraftState), /fcs/command (tiltwing_msgs/FcsCommand). Pub
/fcs/actuator_command (ActuatorCommand, state_seq = the state's seq) and /fcs/status
(ControllerStatus), exactly one per state; every message taken and published serialized
(tiltwing_common.cdr says why). Which command goes with which state: lockstep.py; the status
goes out before the actuator command, which releases the fdm's next step
(tiltwing_common.lockstep, rule 3).
Parameters (NODE_SCHEMA): CONTROLLER_SCHEMA (params/controller.yaml), the onboard model's
ONBOARD_MODEL_SCHEMA (``model.*``, params/onboard_model.yaml) and rate_hz, the control step rate,
which must be the fdm's (tiltwing launch passes both files and the fdm's rate). The node reads no
file of its own: what it knows of the aircraft are these parameters. The NDI gains (LIVE_GAINS)
may be set while the node runs (`ros2 param set controller ndi.k_v_per_s "[1.5, 1.0, 1.5]"`); the
rest is read-only.
"""

from __future__ import annotations

import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from tiltwing_common.cdr import CdrError
from tiltwing_common.lockstep import PARTNER_PARAMS
from tiltwing_common.params import Param, Schema
from tiltwing_common.ros import clock_from_stamps, declare_and_validate, hold_for_partners, publisher_qos, run_node

from .controller import CONTROLLER_SCHEMA, LIVE_GAINS, Controller
from .controller_convert import stamp_ns, status_to_cdr
from .lockstep import HOLD, LATEST, LockstepPairing, hold_command
from .onboard_model import ONBOARD_MODEL_SCHEMA, OnboardModel

NODE_SCHEMA = Schema(
    "controller",
    CONTROLLER_SCHEMA.params
    + ONBOARD_MODEL_SCHEMA.params
    + [
        Param(
            "rate_hz",
            100.0,
            10.0,
            1000.0,
            "Hz",
            "control step rate: the fdm's rate_hz (tiltwing launch passes its --rate-hz to both)",
        ),
        *PARTNER_PARAMS,
    ],
)


class ControllerNode(Node):
    def __init__(self, **node_options) -> None:
        super().__init__("controller", **node_options)
        from tiltwing_msgs.msg import ActuatorCommand, AircraftState, ControllerStatus, FcsCommand

        p = declare_and_validate(
            self, NODE_SCHEMA, live=LIVE_GAINS, apply=lambda changes: self.controller.set_gains(changes)
        )
        self.dt_s = 1.0 / p["rate_hz"]
        self.controller = Controller(
            OnboardModel.from_params(p), {k: p[k] for k in CONTROLLER_SCHEMA.names()}, self.dt_s
        )
        self.pairing = LockstepPairing(p["command_wait_s"])
        self.started = False
        self.cached = None
        self.set_time = clock_from_stamps(self)  # with use_sim_time: state stamps, not /clock
        self._t_prev, self._seq_prev = None, None
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_cmd = self.create_publisher(ActuatorCommand, "fcs/actuator_command", publisher_qos())
        self.pub_status = self.create_publisher(ControllerStatus, "fcs/status", publisher_qos())
        # serialized in and out on the lockstep chain (tiltwing_common.cdr says why)
        self.create_subscription(FcsCommand, "fcs/command", self.on_command, qos, raw=True)
        # lockstep: the state once the loop\'s edges are matched (rule 6)
        hold_for_partners(
            self, p, lambda: self.create_subscription(AircraftState, "fdm/state", self.on_state, qos, raw=True)
        )
        self.create_timer(0.01, self.poll, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"controller ready (command wait {p['command_wait_s']:g} s)")

    def on_command(self, data: bytes) -> None:
        from .command_filter.convert import filter_output_from_cdr

        try:
            sec, nanosec, cmd = filter_output_from_cdr(data)
        except CdrError as exc:
            self.get_logger().warn(f"/fcs/command ignored: {exc}", throttle_duration_sec=2.0)
            return
        self.pairing.on_command(sec * 1_000_000_000 + nanosec, cmd)
        self.poll()

    def on_state(self, data: bytes) -> None:
        """A serialized AircraftState (raw subscription: decoded straight to AircraftOutputs)."""
        from builtin_interfaces.msg import Time

        from tiltwing_common.state_convert import state_cdr_to_outputs

        sec, nanosec, out = state_cdr_to_outputs(data)
        stamp = Time(sec=sec, nanosec=nanosec)
        self.set_time(stamp)
        if not self.pairing.on_state(stamp_ns(stamp), out, time.monotonic()):
            if self.cached is not None:  # the fdm repeated a state we answered
                self.pub_status.publish(self.cached[1])
                self.pub_cmd.publish(self.cached[0])
            return
        if not self.started or out.seq == 0:
            self.controller.reset(out)
            self.started = True
        elif (
            self._t_prev is not None
            and out.seq == self._seq_prev + 1
            and abs(out.t_s - self._t_prev - self.dt_s) > 0.01 * self.dt_s
        ):
            self.get_logger().warn(
                f"state step {out.t_s - self._t_prev:g} s differs from the controller "
                f"step {self.dt_s:g} s (rate_hz of the fdm and the controller differ)",
                throttle_duration_sec=10.0,
            )
        self._t_prev, self._seq_prev = out.t_s, out.seq
        self._stamp = stamp
        self.poll()

    def poll(self) -> None:
        from tiltwing_common.state_convert import u_to_actuator_cdr

        ready = self.pairing.ready(time.monotonic())
        if ready is None:
            return
        out, cmd, how = ready
        if how in (LATEST, HOLD):
            self.get_logger().warn(
                f"no command for state {out.seq}: using the {how} command", throttle_duration_sec=5.0
            )
        try:
            u, st = self.controller.step(cmd, out)
        except ValueError as exc:
            self.get_logger().error(f"state {out.seq}: {exc}; holding the flight state", throttle_duration_sec=2.0)
            try:
                u, st = self.controller.step(hold_command(out), out)
            except ValueError:
                return  # the state itself is bad: no answer, the fdm times out
        sec, nanosec = self._stamp.sec, self._stamp.nanosec
        cmd_msg = u_to_actuator_cdr(u, sec, nanosec, int(out.seq))
        st_msg = status_to_cdr(st, sec, nanosec)
        self.pub_status.publish(st_msg)  # the releasing message last (CONTROLLER_STEP_ORDER)
        self.pub_cmd.publish(cmd_msg)
        self.cached = (cmd_msg, st_msg)


def main(argv=None) -> int:
    return run_node(ControllerNode, argv, executor="events")


if __name__ == "__main__":
    raise SystemExit(main())
