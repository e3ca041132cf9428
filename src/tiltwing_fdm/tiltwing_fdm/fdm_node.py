"""fdm node: steps the flight dynamics (FdmCore) and publishes /clock, state and odometry.

Sub /fcs/actuator_command (tiltwing_msgs/ActuatorCommand). Pub /clock and /fdm/state (AircraftState)
at every step, in the order of tiltwing_common.lockstep.FDM_STEP_ORDER (clock first: a node that
takes its time from /clock is at the state's time when the state arrives), /fdm/odom
(nav_msgs/Odometry, odom -> base_link) every rate_hz/odom_rate_hz steps (odom_rate_hz 0: every
step); /tf and the robot model come from tiltwing_description's state_publisher, which follows
/fdm/state. With ``sensors.enabled`` (params/sensors.yaml, tiltwing_fdm.sensors) it also publishes
/fdm/sensed_state (AircraftState, the same seq and stamp) in the same step, right after /fdm/state:
the state the flight control system sees (tiltwing launch remaps the stick's, the command
filter's and the controller's fdm/state to it); the sensors step once per plant step (a state
republished at the start is not sensed again). The command is taken and the state and /clock published as serialized CDR
(tiltwing_common.state_convert *_cdr, tiltwing_common.cdr says why).
mode 'realtime': a steady wall-clock timer at rate_hz; each tick steps until simulation time has
caught up with the wall time since the first step, less half a step (at most MAX_CATCH_UP_S per
tick; behind by more than REANCHOR_S, the node warns and restarts the pacing from now).
With realtime_priority > 0 and where permitted, the node runs at that SCHED_FIFO priority
(docs/performance.md: its stalls were waits on the run queue).
mode 'lockstep': the protocol of tiltwing_common.lockstep (rules 4-6, the core's StepGate): step
when the command for the last published state seq arrives, or after lockstep_timeout_s with the
last valid command; until the first command, state 0 is republished every REPUBLISH_PERIOD_S.
With lockstep_wait_for, the first state is published only once the named nodes (a recorder, the
loop nodes) subscribe the state they read, /fdm/state or, for a 'fdm/sensed_state>node' entry,
the sensed one (rule 6: each loop node subscribes once its loop topics are matched, so every node
starts from the same state 0). With end_s (tiltwing launch --duration) no step follows the first
state at or after it. Timers run on the steady clock (the fdm is the source of simulation time).
With $TILTWING_STEP_TRACE=<dir>, realtime ticks are traced (tiltwing_common.steptrace: wall and
CPU time, run-queue wait, collections) and written to <dir>/fdm-<pid>.npz at the stop.
"""

from __future__ import annotations

import math
import os
import time

from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tiltwing_model.vehicle import vehicle_from_params

from tiltwing_common import steptrace
from tiltwing_common.cdr import CdrError
from tiltwing_common.lockstep import FDM_STEP_ORDER, REPUBLISH_PERIOD_S, watchdog_period_s
from tiltwing_common.params import Param, Schema
from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_common.state_convert import (
    actuator_cdr_to_u,
    clock_cdr,
    outputs_to_odometry,
    outputs_to_state_cdr,
    stamp_parts,
)

from .environment import ENVIRONMENT_SCHEMA
from .fdm_core import FdmCore
from .sensors import SENSORS_SCHEMA, sensors_or_none
from .vehicle import FDM_SCHEMA, RUN_SCHEMA

# aircraft.yaml (vehicle and run parameters) and environment.yaml (wind), both in section fdm
NODE_SCHEMA = Schema(
    "fdm",
    FDM_SCHEMA.params
    + ENVIRONMENT_SCHEMA.params
    + [
        Param(
            "odom_rate_hz",
            20.0,
            0.0,
            1000.0,
            "Hz",
            "rate of /fdm/odom in simulation time (for visualisation); 0 = every step",
        ),
        Param(
            "end_s",
            0.0,
            0.0,
            1e7,
            "s",
            "simulation time of the last state: no step after it (tiltwing launch --duration passes "
            "it, so a run ends on that state and not where the stop caught the loop); 0 = no end",
        ),
    ]
    + SENSORS_SCHEMA.params,
)
WAIT_FOR_POLL_S = 0.05  # lockstep_wait_for: wall s between looks at the graph
MAX_CATCH_UP_S = 0.25  # realtime: most simulation time stepped in one tick after a stall
REANCHOR_S = 1.0  # realtime: further behind than this, pacing restarts from now


class FdmNode(Node):
    def __init__(self, **node_options) -> None:
        super().__init__("fdm", **node_options)
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock as ClockMsg

        from tiltwing_msgs.msg import ActuatorCommand, AircraftState

        p = declare_and_validate(self, NODE_SCHEMA)
        keys = RUN_SCHEMA.names() + ENVIRONMENT_SCHEMA.names()
        self.core = FdmCore(vehicle_from_params(p), {k: p[k] for k in keys})
        self.sensors = sensors_or_none({k: p[k] for k in SENSORS_SCHEMA.names()}, self.core.dt_s)
        self._sensed = None  # sensed outputs of the last sensed step
        self.odom_every = 1 if p["odom_rate_hz"] <= 0 else max(1, round(p["rate_hz"] / p["odom_rate_hz"]))
        self.lockstep = p["mode"] == "lockstep"
        # the last state: the first at or after end_s (1e-6 of a step: end_s given as a multiple of it)
        self.end_seq = math.ceil(p["end_s"] / self.core.dt_s - 1e-6) if p["end_s"] > 0 else None
        self.gate = self.core.gate
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        pub_qos = publisher_qos()  # deep: the recorder may lag behind
        self.pub_state = self.create_publisher(AircraftState, "fdm/state", pub_qos)
        self.pub_clock = self.create_publisher(ClockMsg, "/clock", pub_qos)
        self.pub_odom = self.create_publisher(Odometry, "fdm/odom", pub_qos)
        # serialized in and out on the lockstep chain (tiltwing_common.cdr says why)
        self.create_subscription(ActuatorCommand, "fcs/actuator_command", self.on_command, qos, raw=True)
        self._pubs = {"/clock": self.pub_clock, "/fdm/state": self.pub_state, "/fdm/odom": self.pub_odom}
        if self.sensors is not None:
            self._pubs["/fdm/sensed_state"] = self.create_publisher(AircraftState, "fdm/sensed_state", pub_qos)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_pub_wall = time.monotonic()
        if self.lockstep:
            if self.gate.waiting_for:  # a quick look at the graph until they all listen (rule 6)
                self._wait_timer = self.create_timer(WAIT_FOR_POLL_S, self.on_wait_for, clock=steady)
            self.create_timer(REPUBLISH_PERIOD_S, self.on_republish, clock=steady)
            self.create_timer(watchdog_period_s(self.gate.timeout_s), self.on_watchdog, clock=steady)
        else:
            self._t0_wall = None  # wall time of simulation time 0 (realtime pacing)
            self.trace = steptrace.from_env("fdm")  # $TILTWING_STEP_TRACE: per-tick trace
            self._realtime_scheduling(int(p["realtime_priority"]))
            self.create_timer(self.core.dt_s, self.on_tick, clock=steady)
        if not (self.lockstep and self.gate.waiting_for):  # else once they listen (on_wait_for)
            self.publish(self.core.outputs())
        sensed = ", sensors on: fdm/sensed_state" if self.sensors is not None else ""
        self.get_logger().info(f"fdm running in {p['mode']} mode at {p['rate_hz']:g} Hz{sensed}")

    def _realtime_scheduling(self, priority: int) -> None:
        """SCHED_FIFO at ``priority`` for this thread, so the tick never waits on a run queue behind
        the time-shared processes (the graph's other nodes that each state wakes, other jobs);
        threads started later (the executor's timer thread) inherit it. Where the OS refuses
        (no root, CAP_SYS_NICE or RLIMIT_RTPRIO), the node says so and runs time-shared."""
        if priority <= 0 or not hasattr(os, "sched_setscheduler"):
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except OSError as exc:
            self.get_logger().info(f"realtime_priority {priority}: not permitted here ({exc}); time-shared")
            return
        self.get_logger().info(f"ticking at SCHED_FIFO priority {priority}")

    def on_command(self, data: bytes) -> None:
        try:
            _, _, u, state_seq = actuator_cdr_to_u(data)
        except CdrError as exc:
            self.get_logger().warn(
                f"rejected actuator command ({exc}); holding the last valid one", throttle_duration_sec=2.0
            )
            return
        why = self.core.on_command(u, state_seq)
        if why is not None:
            self.get_logger().warn(
                f"rejected actuator command ({why}); holding the last valid one", throttle_duration_sec=2.0
            )
        elif self.lockstep and self.gate.step_now():
            self.do_step()

    def on_wait_for(self) -> None:
        """lockstep_wait_for: publish the first state once every awaited node subscribes it."""
        if self.gate.waiting_for:
            readers_of = lambda topic: [
                i.node_name for i in self.get_subscriptions_info_by_topic(self.resolve_topic_name(topic))
            ]
            if not self.gate.subscribed(readers_of):
                self.get_logger().info(
                    f"waiting for {self.gate.awaited()} to subscribe the state",
                    throttle_duration_sec=5.0,
                )
                return
            # the first state, now that they all listen: its answer makes the first step
            self.get_logger().info("every awaited node subscribed the state: stepping")
            self.publish(self.core.outputs())
        self.destroy_timer(self._wait_timer)

    def on_republish(self) -> None:
        if self.gate.waiting_for:  # no state before they all listen (on_wait_for)
            return
        if self.gate.republish() and not self.core.stopped:
            self.publish(self.core.outputs())

    def on_watchdog(self) -> None:
        if self._ended():
            return
        if self.gate.timed_out(time.monotonic() - self._last_pub_wall):
            self.get_logger().warn(
                f"no command for state {self.core.seq} within {self.gate.timeout_s:g} s; "
                "stepping with the last valid command",
                throttle_duration_sec=5.0,
            )
            self.do_step()

    def on_tick(self) -> None:
        """realtime: step until simulation time has caught up with wall time (module docstring)."""
        if self.trace is not None:
            self.trace.tick()
        now, dt = time.monotonic(), self.core.dt_s
        if self._t0_wall is None:
            # anchored half a step before the current state: each tick of this timer (period dt)
            # then falls mid-step, so timer jitter below dt/2 never turns one step into 0 or 2;
            # simulation time trails wall time by dt/2 plus the tick's lateness
            self._t0_wall = now - (self.core.seq + 0.5) * dt
        behind = int((now - self._t0_wall) / dt) - self.core.seq
        if behind * dt > REANCHOR_S:
            self.get_logger().warn(
                f"simulation time {behind * dt:.2f} s behind wall time: pacing restarts from now",
                throttle_duration_sec=5.0,
            )
            self._t0_wall, behind = now - (self.core.seq + 0.5) * dt, 1
        steps = max(0, min(behind, max(1, int(MAX_CATCH_UP_S / dt))))
        for _ in range(steps):
            self.do_step()
        if self.trace is not None:
            self.trace.done(steps)

    def close(self) -> None:
        trace = getattr(self, "trace", None)
        if trace is not None:
            path = trace.save(os.environ[steptrace.TRACE_ENV])
            trace.close()
            self.get_logger().info(f"step trace written to {path}")

    def _ended(self) -> bool:
        return self.end_seq is not None and self.core.seq >= self.end_seq

    def do_step(self) -> None:
        if self.core.stopped:
            return
        if self._ended():
            self.get_logger().info(f"end_s reached (state {self.core.seq}): no more steps", once=True)
            return
        out = self.core.step()
        if out is None:
            self.get_logger().error(f"flight dynamics stopped: {self.core.stopped}")
            return
        self.publish(out)

    def publish(self, out) -> None:
        if out is None:
            return
        sec, nanosec = stamp_parts(out.t_s)
        messages = {"/clock": clock_cdr(sec, nanosec), "/fdm/state": outputs_to_state_cdr(out, sec, nanosec)}
        if self.sensors is not None:
            if self._sensed is None or self._sensed.seq != out.seq:
                self._sensed = self.sensors.sense(out)
            messages["/fdm/sensed_state"] = outputs_to_state_cdr(self._sensed, sec, nanosec)
        if out.seq % self.odom_every == 0:
            t = Time(sec=sec, nanosec=nanosec)
            messages["/fdm/odom"] = outputs_to_odometry(out, t)
        for topic in FDM_STEP_ORDER:  # /clock first (tiltwing_common.lockstep, rule 1)
            if topic in messages:
                self._pubs[topic].publish(messages[topic])
        self._last_pub_wall = time.monotonic()


def main(argv=None) -> int:
    return run_node(FdmNode, argv, executor="events")


if __name__ == "__main__":
    raise SystemExit(main())
