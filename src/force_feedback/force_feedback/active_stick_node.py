"""active_stick node: the pilot's hand (/pilot/hand) on the active side stick -> /pilot/stick.

Subscribes /pilot/hand (PilotHand), /fdm/state (AircraftState: v^C_x and phi for the cue) and
/fcs/command (FcsCommand: v_c_dot_d_mps2.x, the commanded forward acceleration signing the
longitudinal cue); publishes /pilot/stick (Inceptor) and /force_feedback/cue (ForceFeedbackCue).
backend 'virtual' (default) steps ActiveStick; 'evdev' reads a force-feedback joystick and renders
the cue on it. Math lives in force_feedback.active_stick; this node only moves messages, all of
them serialized (force_feedback.messages *_cdr; tiltwing_common.cdr says why).
The cue-law parameters (cue.*) may be set while the node runs; the rest is read-only.
With use_sim_time and trigger 'state' the node's clock follows the state stamps
(tiltwing_common.ros.clock_from_stamps); with trigger 'timer' it follows /clock.
With trigger 'state' and hand_wait_s > 0 (lockstep with a pilot on simulation time) the step on a
state waits until the /pilot/hand stamped with the state's stamp is there, at most hand_wait_s of
wall time, then takes the latest hand (tiltwing_common.lockstep, rules 5 and 7, StampPairing);
while the pilot does not publish /pilot/hand (the node named by its 'pilot/hand<...' entry of
lockstep_partners, else any node) it steps at once: a pilot that left is not waited for.
"""

from __future__ import annotations

import math
import sys
import time

from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from tiltwing_common.cdr import CdrError
from tiltwing_common.lockstep import MATCHED, StampPairing, partner_on, stamp_ns
from tiltwing_common.ros import clock_from_stamps, declare_and_validate, hold_for_partners, publisher_qos, run_node
from tiltwing_common.state_convert import state_cdr_to_outputs
from tiltwing_msgs.msg import AircraftState, FcsCommand, ForceFeedbackCue, Inceptor, PilotHand

from .active_stick import ACTIVE_STICK_SCHEMA, LIVE_CUE, ActiveStick
from .evdev_bridge import EvdevStick, NoDeviceError, find_joystick
from .hand import HandInput, validate_hand
from .messages import cue_cdr, forward_accel_from_cdr, inceptor_cdr, stamped_hand_from_cdr

WARN_PERIOD_S = 2.0
PUBLISHER_CHECK_S = 1.0  # wall s between looks at whether a node publishes /pilot/hand (a graph query)


class ActiveStickNode(Node):
    def __init__(self, **node_options):
        super().__init__("active_stick", **node_options)
        self.p = p = declare_and_validate(
            self, ACTIVE_STICK_SCHEMA, live=LIVE_CUE, apply=lambda changes: self.core.set_cue(changes)
        )
        self.core = ActiveStick(p, 1.0 / p["rate_hz"])
        self.device = None
        if p["backend"] == "evdev":
            try:
                self.device = EvdevStick(find_joystick(p["evdev.device_path"], require_ff=True), p)
            except (NoDeviceError, OSError) as exc:
                print(f"error: active_stick backend 'evdev': {exc}", file=sys.stderr, flush=True)
                raise SystemExit(1) from None
        self.hand, self.hand_t = HandInput.off(), None
        self.v_c_x, self.phi, self.a_cmd, self.state_t = 0.0, 0.0, 0.0, None
        # trigger 'state' (lockstep): sim time from the state stamps, not /clock; 'timer' keeps
        # /clock, so the stick also runs where no /fdm/state is published
        self.set_time = clock_from_stamps(self) if p["trigger"] == "state" else (lambda stamp: None)
        self.pub_stick = self.create_publisher(Inceptor, "pilot/stick", publisher_qos())
        self.pub_cue = self.create_publisher(ForceFeedbackCue, "force_feedback/cue", publisher_qos())
        # every input serialized and every output too (tiltwing_common.cdr says why)
        self.hand_sub = self.create_subscription(PilotHand, "pilot/hand", self.on_hand, 10, raw=True)
        self.create_subscription(FcsCommand, "fcs/command", self.on_command, 10, raw=True)
        # lockstep: the state once the loop\'s edges are matched (rule 6)
        hold_for_partners(
            self, p, lambda: self.create_subscription(AircraftState, "fdm/state", self.on_state, 10, raw=True)
        )
        if p["trigger"] == "timer":
            self.create_timer(1.0 / p["rate_hz"], lambda: self.tick(None))
        # lockstep with a pilot on simulation time: a state waits for the hand of its stamp
        self.wait_s = p["hand_wait_s"] if p["trigger"] == "state" else 0.0
        self.pairing = StampPairing(self.wait_s, keep=8, answer_once=False)
        self.pilot_seen_wall_s = -math.inf
        # the pilot waited for, by name where the launch names it ('pilot/hand<scripted_pilot'):
        # another node on /pilot/hand (the live station) is not that pilot
        self.pilot_name = partner_on(p["lockstep_partners"], "pilot/hand", "<")
        if self.wait_s > 0:
            self.create_timer(0.01, self.on_wait_timer, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"active stick: backend {p['backend']}, trigger {p['trigger']}")

    def on_hand(self, data: bytes) -> None:
        try:
            stamp, hand = stamped_hand_from_cdr(data)
            validate_hand(hand)
        except (CdrError, ValueError) as exc:
            self.get_logger().warn(f"/pilot/hand ignored: {exc}", throttle_duration_sec=2.0)
            return
        self.hand, self.hand_t = hand, self.get_clock().now()
        if self.wait_s > 0:
            self.pairing.on_partner(stamp, True)
            self._step_if_ready(self.pairing.ready(time.monotonic()))

    def on_state(self, data: bytes) -> None:
        """A serialized AircraftState (raw subscription, state_convert.state_cdr_to_outputs)."""
        if self.wait_s > 0:  # a newer state: the waiting one steps now
            self._step_if_ready(self.pairing.ready(time.monotonic(), force=True))
        sec, nanosec, out = state_cdr_to_outputs(data)
        stamp = Time(sec=sec, nanosec=nanosec)
        self.v_c_x, self.phi = float(out.v_c_mps[0]), float(out.euler_rad[0])
        self.set_time(stamp)
        t = out.t_s
        dt, self.state_t = (None if self.state_t is None else t - self.state_t), t
        if self.p["trigger"] != "state" or dt is None or dt <= 0.0:
            return
        if self.wait_s <= 0 or not self._pilot_publishes():
            self.tick(dt, stamp)
            return
        self.pairing.on_state(stamp_ns(sec, nanosec), (dt, stamp), out.seq, time.monotonic())
        self._step_if_ready(self.pairing.ready(time.monotonic()))

    def _pilot_publishes(self) -> bool:
        """Whether the pilot publishes /pilot/hand (looked up at most every PUBLISHER_CHECK_S wall
        seconds once it was seen; a pilot that exited is not waited for)."""
        now = time.monotonic()
        if now - self.pilot_seen_wall_s > PUBLISHER_CHECK_S:
            if not self._pilot_there():
                return False
            self.pilot_seen_wall_s = now
        return True

    def _pilot_there(self) -> bool:
        """The named pilot (lockstep_partners) among the publishers of /pilot/hand, else any node."""
        if not self.pilot_name:
            return self.count_publishers(self.hand_sub.topic_name) > 0
        return self.pilot_name in {i.node_name for i in self.get_publishers_info_by_topic(self.hand_sub.topic_name)}

    def on_wait_timer(self) -> None:
        ready = self.pairing.ready(time.monotonic())
        if ready is not None and ready[2] != MATCHED:
            dt, stamp = ready[0]
            if not self._pilot_there():  # the pilot has left (the end of its input)
                self.pilot_seen_wall_s = -math.inf
                self.get_logger().info("the pilot has left: the stick steps with its last hand", once=True)
                self._step_if_ready(ready)
                return
            self.get_logger().warn(
                f"no /pilot/hand for the state at {stamp_ns(stamp.sec, stamp.nanosec) * 1e-9:.2f} s "
                f"within {self.wait_s:g} s: using the latest (the run is no longer repeatable)",
                throttle_duration_sec=WARN_PERIOD_S,
            )
        self._step_if_ready(ready)

    def _step_if_ready(self, ready) -> None:
        if ready is not None:
            dt, stamp = ready[0]
            self.tick(dt, stamp)

    def on_command(self, data: bytes) -> None:
        try:
            a = forward_accel_from_cdr(data)
        except CdrError as exc:
            self.get_logger().warn(f"/fcs/command ignored: {exc}", throttle_duration_sec=2.0)
            return
        self.a_cmd = a if math.isfinite(a) else 0.0

    def current_hand(self, now) -> HandInput:
        limit = self.p["hand_timeout_s"]
        if self.hand_t is not None and limit > 0 and (now - self.hand_t).nanoseconds * 1e-9 > limit:
            self.get_logger().warn(f"no /pilot/hand for {limit:g} s: hand off", throttle_duration_sec=5.0)
            return HandInput.off(dh=self.hand.dh)
        return self.hand

    def tick(self, dt_s, stamp=None) -> None:
        """One stick step of dt_s (None: 1/rate_hz); outputs stamped with the state's stamp
        (trigger 'state') or the node's clock (trigger 'timer')."""
        now = self.get_clock().now()
        stamp = now.to_msg() if stamp is None else stamp
        if self.device is None:
            out = self.core.step(self.current_hand(now), self.v_c_x, self.phi, self.a_cmd, dt_s)
            deflection, dh, hand_on = out.stick.deflection, out.stick.dh, out.stick.hand_on
            d0, r, base = out.zero_point, out.resistance, out.base_resistance
        else:
            d0, r = self.core.cue(self.v_c_x, self.phi, self.a_cmd)
            base = self.core.cue_params.base_resistance
            self.device.render(now.nanoseconds * 1e-9, d0, r, base)
            (deflection, dh), hand_on = self.device.read(), True
        # the cue before the sample, which releases the command filter (tiltwing_common.lockstep,
        # rule 3: STICK_STEP_ORDER)
        self.pub_cue.publish(cue_cdr(d0, r, base, stamp.sec, stamp.nanosec))
        self.pub_stick.publish(inceptor_cdr(deflection, dh, hand_on, stamp.sec, stamp.nanosec))

    def close(self) -> None:
        if self.device is not None:
            self.device.close()


def main(argv=None) -> int:
    return run_node(ActiveStickNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
