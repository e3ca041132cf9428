"""The lockstep protocol of the node graph: who waits for what, the step order, the timeouts.

In lockstep mode the fdm advances simulation time only when the loop has answered the last
state, so a run is repeatable and as fast as the graph allows. Every participant follows the
rules below; the nodes call this module for the pairing and take their waits from it
(tiltwing launch passes them, :func:`lockstep_parameters`). Pure Python, no rclpy.

Rules
-----
1. **The fdm owns time.** Step k publishes, in this order (:data:`FDM_STEP_ORDER`): ``/clock``
   = t_k, then ``/fdm/state`` (seq k, header.stamp t_k), with sensors on ``/fdm/sensed_state``
   (the same seq and stamp: what the flight control system subscribes then), then odometry (/tf
   comes from the state publisher, which follows /fdm/state). Clock first: a
   node or recorder that takes its time from /clock is at t_k before state k reaches it, so a
   log time taken from /clock equals the state's stamp (``recorder --use-sim-time``).
2. **Every answer carries the state's stamp.** The active stick steps once per state and
   publishes ``/force_feedback/cue`` then ``/pilot/stick``, stamped t_k (with a pilot on
   simulation time once the hand stamped t_k is there, rule 7), from state 1 on (state 0 gives no
   time step); the command filter publishes ``/fcs/command`` stamped t_k once the stick sample
   stamped t_k is there (state 0 at once, stick released)
   (:class:`StampPairing`); the controller publishes ``/fcs/status`` then
   ``/fcs/actuator_command`` (``state_seq`` = k) once the command stamped t_k is there.
3. **Releasing message last.** Each node publishes the message that releases the next stage
   last (:data:`STICK_STEP_ORDER`, :data:`CONTROLLER_STEP_ORDER`): every side output of step k
   is sent before the fdm can publish t_{k+1}, so it is logged at t_k.
4. **The fdm steps** k -> k+1 when a valid actuator command with ``state_seq == k`` arrives
   (:class:`StepGate`), and then only.
5. **Waits are bounded in wall time and nested** (:data:`HAND_WAIT_S` < :data:`STICK_WAIT_S` <
   :data:`COMMAND_WAIT_S` < :data:`FDM_TIMEOUT_S`): a late hand lets the stick step with the
   latest hand, a late stick sample lets the filter answer
   with the latest sample, a late command lets the controller answer with the latest command
   (or, none ever, a hold command), and only if the whole loop is silent does the fdm step with
   its last valid command. Each fallback is a warning: the run is then no longer repeatable.
   Inner waits shorter than the outer ones mean the inner fallback answers before the outer
   one gives up, so one slow node never makes the fdm step on a stale command.
6. **Start.** Until its first valid command the fdm republishes state 0 every
   :data:`REPUBLISH_PERIOD_S` (discovery is slow, a state sent before a node listens is lost);
   a repeated state is answered again with the cached answer (seq already answered); the fdm
   steps on the first answer, so answers to a repeat of state 0 can go out after step 1. With
   ``lockstep_wait_for`` (tiltwing launch: the recorder, the loop nodes and a pilot that flies
   on simulation time, rule 7) the fdm publishes no state until those nodes subscribe its state
   (/fdm/state, or /fdm/sensed_state that the FCS nodes read with sensors on), and the recorder
   subscribes /fdm/state (:data:`HOLD_TOPIC`) only once it records every other loop topic (:data:`LOOP_TOPICS`) with a publisher matched, at
   most :data:`RECORDER_HOLD_TIMEOUT_S`: every loop topic is in the bag from step 0.
   **Every edge of the loop is matched before state 0** (:data:`LOOP_EDGES`). DDS matches a
   writer with a reader when each side has discovered the other, and a sample written before
   that is lost (volatile): a stick sample of state 1 that never reached the command filter,
   its reader matched 1.5 s after the first step (a start-up fallback in 2-3 launches of 10, seen). So each loop node
   (the stick, the command filter, the controller, a pilot on simulation time) subscribes its
   state only once it sees, on each of its loop topics, the partner node on the other side
   (``lockstep_partners``, :func:`loop_partners`, :class:`PartnerHold`; at most
   :data:`PARTNER_HOLD_TIMEOUT_S`, then with a warning), the fdm waits for all of them to
   subscribe (``lockstep_wait_for``) and publishes its first state only then: every loop
   node starts from the same state 0, with both ends of every edge matched.
7. **A pilot on simulation time is waited for; a human is not.** A pilot that flies on
   simulation time (the scripted and the recorded pilot: its input starts at its first state)
   answers each state with its hand input stamped t_k. The fdm publishes no state until it subscribes
   the state (rule 6): the loop nodes alone answer state 0, and a pilot that subscribed late began
   its script where the loop had already flown on (0.85 s into a run, seen). And the stick steps
   on state k once the hand stamped t_k is there (``hand_wait_s`` = :data:`HAND_WAIT_S`, rule 5),
   so the hand of state k moves the stick of state k, as in the in-process chain. Before, the
   stick took the latest hand it held: under load the pilot's process fell behind by up to tens
   of steps, a lag that changed through the run, and two launches of one script ended metres
   apart (8.5 m of altitude in 20 s, seen). The wait holds only while a pilot publishes
   ``/pilot/hand`` (a pilot that exited is not waited for). A human's pilot node (joystick,
   keyboard, browser) is not waited for: the stick steps with the latest hand it holds.
8. **Real time** uses none of the waits above but the stick wait: the fdm steps on the wall
   clock, the filter waits at most half a step for the stick sample of its state.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Iterable
from typing import Any

from .params import Param

MATCHED, LATEST, HOLD = "matched", "latest", "hold"

# --- step order (rules 1 and 3)
FDM_STEP_ORDER = ("/clock", "/fdm/state", "/fdm/sensed_state", "/fdm/odom")
# with sensors on (tiltwing_fdm.sensors): the state the flight control system sees; the stick, the
# command filter and the controller subscribe it under their name for the state (fdm/state remapped)
SENSED_STATE_TOPIC = "/fdm/sensed_state"
STATE_TOPIC = "fdm/state"  # the state as the nodes name it (relative: it resolves in a namespace)
STICK_STEP_ORDER = ("/force_feedback/cue", "/pilot/stick")
CONTROLLER_STEP_ORDER = ("/fcs/status", "/fcs/actuator_command")

# --- timeouts (rule 5), wall seconds. The machine stalls for 50-140 ms now and then; waits of a
# few stalls keep a run repeatable through them (0.1 s let a stalled stick sample go by).
HAND_WAIT_S = 0.3  # active stick: a state waits this long for the hand of its stamp (pilot on sim time)
STICK_WAIT_S = 0.5  # command filter: a state waits this long for the stick sample of its stamp
COMMAND_WAIT_S = 0.7  # controller: a state waits this long for the FcsCommand of its stamp
FDM_TIMEOUT_S = 1.0  # fdm: waits this long for the actuator command of its state
REPUBLISH_PERIOD_S = 0.5  # fdm: state 0 again until the first command (rule 6)
RECORDER_HOLD_TIMEOUT_S = 10.0  # recorder: longest hold of HOLD_TOPIC (rule 6)
# a loop node: longest hold of its state subscription (rule 6). The launcher starts the nodes one
# after another, the fdm last; a node waited 2-4 s for its partners here, and a slow machine must
# not run out of it (the hold is only a bound for a partner that never comes)
PARTNER_HOLD_TIMEOUT_S = 30.0

# --- the recorder's hold (rule 6); names in the root namespace: a graph run under a namespace
# passes them with its prefix (tiltwing_tools.graph_description), since the recorder matches names
HOLD_TOPIC = "/fdm/state"
LOOP_TOPICS = (
    "/pilot/hand",
    "/pilot/stick",
    "/force_feedback/cue",
    "/fcs/command",
    "/fcs/actuator_command",
    "/fcs/status",
)


# --- the loop's edges (rule 6): (topic as the nodes name it, relative, so it resolves in the node's
# namespace and through its remaps, writer node, reader node); PILOT is the pilot on simulation time
# (rule 7), and its edges are left out without one. The fdm's own ends are checked by the fdm: it
# waits for its readers to subscribe, and it steps only on a command that reached it.
PILOT = "<pilot>"
LOOP_NODES = ("active_stick", "command_filter", "controller")
LOOP_EDGES = (
    ("fdm/state", "fdm", "active_stick"),
    ("fdm/state", "fdm", "command_filter"),
    ("fdm/state", "fdm", "controller"),
    ("fdm/state", "fdm", PILOT),
    ("pilot/hand", PILOT, "active_stick"),
    ("pilot/stick", "active_stick", "command_filter"),
    ("fcs/command", "command_filter", "active_stick"),
    ("fcs/command", "command_filter", "controller"),
    ("fcs/actuator_command", "controller", "fdm"),
)
# the parameters of every node that holds (tiltwing launch sets the partners from loop_partners)
PARTNER_PARAMS = [
    Param(
        "lockstep_partners",
        [""],
        doc="lockstep (tiltwing_common.lockstep rule 6): subscribe the state only once each partner "
        "is seen: 'topic<node' (node publishes the topic this node reads), 'topic>node' (node "
        "subscribes the topic this node writes); empty = subscribe at once",
    ),
    Param(
        "lockstep_partner_timeout_s",
        PARTNER_HOLD_TIMEOUT_S,
        0.0,
        3600.0,
        "s",
        "longest wall time the state waits for lockstep_partners; then it is subscribed with a warning",
    ),
]


def loop_partners(node: str, sim_time_pilot: str = "") -> list[str]:
    """The ``lockstep_partners`` of ``node`` (its name; ``sim_time_pilot`` the node name of a pilot
    on simulation time, or ''): ``'topic<writer'`` for each loop edge it reads, ``'topic>reader'``
    for each it writes (rule 6)."""
    out = []
    for topic, writer, reader in LOOP_EDGES:
        writer, reader = (sim_time_pilot if n == PILOT else n for n in (writer, reader))
        if not writer or not reader:
            continue
        if reader == node:
            out.append(f"{topic}<{writer}")
        if writer == node:
            out.append(f"{topic}>{reader}")
    return out


def parse_partner(entry: str) -> tuple[str, str, str]:
    """``'topic<node'`` -> (topic, '<', node); ``'topic>node'`` -> (topic, '>', node).
    ValueError naming the entry if it is neither."""
    if entry.count("<") + entry.count(">") == 1:
        direction = "<" if "<" in entry else ">"
        topic, _, node = (part.strip() for part in entry.partition(direction))
        if topic and node:
            return topic, direction, node
    raise ValueError(
        f"lockstep_partners entry {entry!r}: expected 'topic<node' (node publishes topic) or 'topic>node' (node subscribes topic)"
    )


def partner_on(entries: Iterable[str], topic: str, direction: str) -> str:
    """The node named by the first ``lockstep_partners`` entry on ``topic`` in ``direction``
    ('<': it writes the topic, '>': it reads it), or ''."""
    return next((n for t, d, n in map(parse_partner, filter(None, entries)) if (t, d) == (topic, direction)), "")


class PartnerHold:
    """A loop node's hold of its state subscription (rule 6). Pure: the node passes what it sees.

    ``entries`` as :func:`loop_partners` gives them (empty strings ignored); ``missing(writers_of,
    readers_of)`` lists the entries not yet seen, where ``writers_of(topic)`` and
    ``readers_of(topic)`` give the names of the nodes that publish and subscribe ``topic`` in the
    node's view of the graph; ``expired(wall_s)`` is True ``timeout_s`` after ``start_wall_s``."""

    def __init__(self, entries: Iterable[str], start_wall_s: float, timeout_s: float = PARTNER_HOLD_TIMEOUT_S) -> None:
        self.partners = [parse_partner(e) for e in entries if e and e.strip()]
        self.start_wall_s = float(start_wall_s)
        self.timeout_s = float(timeout_s)

    def missing(self, writers_of: Callable[[str], set[str]], readers_of: Callable[[str], set[str]]) -> list[str]:
        return [
            f"{topic}{d}{node}"
            for topic, d, node in self.partners
            if node not in (writers_of(topic) if d == "<" else readers_of(topic))
        ]

    def expired(self, wall_s: float) -> bool:
        return wall_s - self.start_wall_s >= self.timeout_s


def watchdog_period_s(timeout_s: float) -> float:
    """Period of the fdm's timeout check: a quarter of the timeout (a step late by at most 25 %
    of it), at most 50 ms."""
    return min(0.05, timeout_s / 4.0)


def realtime_stick_wait_s(rate_hz: float) -> float:
    """Real time (rule 8): half a step, so the sample reaches the controller at once (low
    stick-to-actuator latency) and a sample late by less than that is still taken."""
    return 0.5 / rate_hz


def lockstep_parameters(
    mode: str, record: bool, rate_hz: float, sim_time_pilot: str = "", sensed: bool = False
) -> dict[str, dict[str, Any]]:
    """{node name: {parameter: value}} that a launch passes so the nodes follow these rules;
    ``sim_time_pilot`` the node name of a pilot that flies on simulation time (rule 7), or '';
    ``sensed``: sensors on, the FCS nodes read /fdm/sensed_state (remapped by the launch)."""
    if mode != "lockstep":
        return {"command_filter": {"stick_wait_s": realtime_stick_wait_s(rate_hz)}}
    params = {
        "command_filter": {"stick_wait_s": STICK_WAIT_S},
        "controller": {"command_wait_s": COMMAND_WAIT_S},
        "fdm": {"lockstep_timeout_s": FDM_TIMEOUT_S},
    }
    if sim_time_pilot:
        params["active_stick"] = {"hand_wait_s": HAND_WAIT_S}
    holding = [*LOOP_NODES, *([sim_time_pilot] if sim_time_pilot else [])]
    for node in holding:
        params.setdefault(node, {})["lockstep_partners"] = loop_partners(node, sim_time_pilot)
    # each awaited on the topic it reads: the recorder subscribes the sensed state first, and its
    # subscription of that one must not count as the recorder's of the state (5 states were lost)
    sensed_topic = SENSED_STATE_TOPIC.lstrip("/")
    wait_for = (["recorder"] if record else []) + [f"{sensed_topic}>{n}" if sensed else n for n in LOOP_NODES]
    wait_for += [sim_time_pilot] if sim_time_pilot else []
    params["fdm"]["lockstep_wait_for"] = ",".join(wait_for)
    if record:
        params["recorder"] = {
            "hold_topic": HOLD_TOPIC,
            "hold_until": [*LOOP_TOPICS, *([SENSED_STATE_TOPIC] if sensed else [])],
            "hold_timeout_s": RECORDER_HOLD_TIMEOUT_S,
        }
    return params


def stamp_ns(sec: int, nanosec: int) -> int:
    """A builtin_interfaces/Time as integer nanoseconds (stamps are compared exactly)."""
    return int(sec) * 1_000_000_000 + int(nanosec)


class StateRate:
    """A pilot's answers on simulation time (rule 7): ``due(stamp_ns)`` is True for the first state
    and then for each state stamped at least 1/rate_hz after the last due one; the pilot answers
    those in the state's own callback, stamped with the state."""

    def __init__(self, rate_hz: float) -> None:
        self.period_ns = round(1e9 / float(rate_hz))
        self.next_ns: int | None = None

    def due(self, stamp_ns: int) -> bool:
        if self.next_ns is not None and stamp_ns < self.next_ns:
            return False
        self.next_ns = int(stamp_ns) + self.period_ns
        return True


class StepGate:
    """The fdm's side (rules 4 and 6): whether the step after state ``seq`` may be taken.

    ``on_command(state_seq, seq)`` for every valid command; ``matched`` is then True once a
    command answering the current state arrived. ``waiting_for`` holds the (topic, node) pairs,
    a node that must subscribe a topic before the first state is published (the fdm node) and
    the first step (``subscribed`` removes them); ``wait_for`` entries are ``'node'`` (the state,
    ``fdm/state``) or ``'topic>node'`` (an FCS node that reads ``fdm/sensed_state``)."""

    def __init__(self, timeout_s: float = FDM_TIMEOUT_S, wait_for: Iterable[str] = ()) -> None:
        self.timeout_s = float(timeout_s)
        self.waiting_for = {_awaited(e) for e in wait_for if e and e.strip()}
        self.matched = False
        self.have_command = False

    def on_command(self, state_seq: int, seq: int) -> None:
        self.have_command = True
        if int(state_seq) == int(seq):
            self.matched = True

    def on_step(self) -> None:
        self.matched = False

    def subscribed(self, readers_of: Callable[[str], Iterable[str]]) -> bool:
        """Drop the awaited nodes that now subscribe their topic (``readers_of(topic)``: the names
        of its subscribers); True if this released the last of them."""
        if not self.waiting_for:
            return False
        readers = {topic: set(readers_of(topic)) for topic in {t for t, _ in self.waiting_for}}
        self.waiting_for = {(t, n) for t, n in self.waiting_for if n not in readers[t]}
        return not self.waiting_for

    def awaited(self) -> str:
        """The awaited nodes, for a log line: 'recorder, controller (fdm/sensed_state)'."""
        return ", ".join(
            n if t == STATE_TOPIC else f"{n} ({t})" for t, n in sorted(self.waiting_for, key=lambda e: e[1])
        )

    def step_now(self) -> bool:
        """A matching command is there and nothing else is awaited: step at once."""
        return self.matched and not self.waiting_for

    def timed_out(self, silent_s: float) -> bool:
        """Step with the last valid command: ``silent_s`` wall seconds since the last state."""
        return self.have_command and not self.waiting_for and silent_s > self.timeout_s

    def republish(self) -> bool:
        """State 0 again (rule 6): no command yet, or awaited nodes not yet subscribed."""
        return not self.have_command or bool(self.waiting_for)


def _awaited(entry: str) -> tuple[str, str]:
    """A lockstep_wait_for entry as (topic, node): ``'node'`` -> (STATE_TOPIC, node)."""
    topic, sep, node = entry.strip().rpartition(">")
    return (topic.strip() or STATE_TOPIC) if sep else STATE_TOPIC, node.strip()


class StampPairing:
    """A state waiting for its partner message with the same stamp (rule 2), bounded by
    ``wait_s`` wall seconds (rule 5).

    ``on_partner(stamp_ns, value)`` stores a partner (the last ``keep``); ``on_state(stamp_ns,
    state, seq, wall_s)`` makes a state pending; ``ready(wall_s)`` gives ``(state, partner,
    how)`` to compute now: the partner of its stamp (MATCHED), after ``wait_s`` the latest
    partner (LATEST), or with no partner ever ``fallback(state)`` (HOLD, made once and kept).
    With ``answer_once`` a state whose seq was already answered is not pending again
    (``on_state`` returns False: the caller resends its cached answer)."""

    def __init__(
        self, wait_s: float, fallback: Callable[[Any], Any] | None = None, keep: int = 64, answer_once: bool = True
    ) -> None:
        self.wait_s = float(wait_s)
        self.fallback = fallback
        self.keep = int(keep)
        self.answer_once = answer_once
        self.partners: OrderedDict[int, Any] = OrderedDict()
        self.latest = None
        self.hold = None
        self.pending = None  # (stamp_ns, state, seq, wall arrival time)
        self.answered_seq = None

    def on_partner(self, stamp_ns: int, value: Any) -> None:
        self.partners[int(stamp_ns)] = value
        self.partners.move_to_end(int(stamp_ns))
        while len(self.partners) > self.keep:
            self.partners.popitem(last=False)
        self.latest = value

    def on_state(self, stamp_ns: int, state: Any, seq: int, wall_s: float) -> bool:
        if self.answer_once and self.answered_seq is not None and int(seq) == self.answered_seq:
            return False
        self.pending = (int(stamp_ns), state, int(seq), wall_s)
        return True

    def has_partner(self, stamp_ns: int) -> bool:
        return int(stamp_ns) in self.partners

    def ready(self, wall_s: float, force: bool = False):
        """``(state, partner, how)`` to compute now, or None to keep waiting. ``force``: answer
        the pending state now (a newer state has come) with the best partner there is."""
        if self.pending is None:
            return None
        stamp, state, seq, t_arr = self.pending
        if stamp in self.partners:
            partner, how = self.partners[stamp], MATCHED
        elif not force and wall_s - t_arr < self.wait_s:
            return None
        elif self.latest is not None:
            partner, how = self.latest, LATEST
        else:
            if self.hold is None and self.fallback is not None:
                self.hold = self.fallback(state)
            partner, how = self.hold, HOLD
        self.pending = None
        self.answered_seq = seq
        return state, partner, how
