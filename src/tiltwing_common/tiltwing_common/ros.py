"""ROS glue shared by every tiltwing node: safe DDS defaults, validated parameters, a main().

* :func:`apply_ros_env_defaults` keeps DDS on this machine unless the user says otherwise
  (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``); it must run before ``rclpy.init``.
* :func:`declare_and_validate` declares a :class:`~tiltwing_common.params.Schema` on a node,
  validates every ``--params-file`` given on the command line against it (the error names file,
  key and allowed range) and returns the checked values, ``-p`` overrides included.
  Each parameter is declared with its type and range (FloatingPointRange/IntegerRange), unit
  and meaning; the ones a node names as live may be set while it runs (validated, then applied
  to its core by the node's callback), every other one is read-only (:class:`LiveParameters`).
* :func:`run_node` is the body of every executable's ``main``: init, spin, clean shutdown on
  Ctrl-C/SIGTERM, and exit status 2 with a one-line message for a bad parameter.
  :func:`run_nodes` does the same for several nodes in one process and one executor.

Executors: ``"events"`` is ``rclpy.experimental.EventsExecutor`` (several times less CPU per
delivered message, docs/decisions.md), ``"single"`` the SingleThreadedExecutor. A node opts into
``"events"`` only if none of its callbacks takes two parameters (raw subscriptions with message
info fail there). ``"drain"`` (tiltwing_common.drain.DrainingExecutor) serves only subscriptions
and timers and takes every queued message per wake-up, with message info: the recorder's. The
environment variable ``TILTWING_EXECUTOR=single|events`` overrides the choice for every opted-in
node (for comparisons; see executor_kind). rclpy 7.1.6's ``EventsExecutor.spin()`` runs one
callback and then blocks, deaf to SIGINT/SIGTERM, so the events executor is driven by a loop of
``spin_once(timeout_sec=0.1)``. Under that executor a SIGINT/SIGTERM only sets a flag that the
loop checks between callbacks (a KeyboardInterrupt inside a callback would be logged as a FATAL
callback exception); a second SIGINT interrupts at once (a repeated SIGTERM or SIGHUP does not:
see below).

Launched nodes die with their launcher: ``tiltwing launch`` puts its pid in
``TILTWING_LAUNCHER_PID`` and :func:`follow_launcher` (called by run_nodes before anything else)
asks the kernel for SIGTERM when the parent dies (prctl PR_SET_PDEATHSIG), so that a launcher
killed in any way (SIGKILL included) leaves no node behind; each node then stops as on a SIGTERM
(the recorder finishes its bag). The kernel repeats that signal, once for each thread of the
dying launcher, so a repeated SIGTERM or SIGHUP is taken as the same stop; only a second SIGINT
(Ctrl-C twice) interrupts at once. SIGHUP (the terminal closed) is a SIGTERM to every node too.

``TILTWING_PROFILE_DIR=<dir>`` profiles every node process's callbacks with cProfile and writes
``<dir>/<node>-<pid>.prof`` when it stops (``tiltwing launch`` passes the environment on).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

from .params import ParamError, Schema, load_params_file

DISCOVERY_ENV = "ROS_AUTOMATIC_DISCOVERY_RANGE"


def apply_ros_env_defaults(environ: dict | None = None) -> None:
    """Set ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST unless the user already chose a value."""
    env = os.environ if environ is None else environ
    env.setdefault(DISCOVERY_ENV, "LOCALHOST")


LAUNCHER_ENV = "TILTWING_LAUNCHER_PID"
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def follow_launcher(environ: dict | None = None) -> bool:
    """If ``$TILTWING_LAUNCHER_PID`` names this process's parent, have the kernel send SIGTERM to
    this process when the parent dies (prctl PR_SET_PDEATHSIG, Linux); if the parent is already
    gone (it died before this call), terminate now. Returns True when the death signal is armed.
    Without the variable (a node started by hand) nothing changes. The variable is removed from
    the environment, so that a process this one starts is not taken for a launched node."""
    import ctypes
    import signal

    env = os.environ if environ is None else environ
    want = env.pop(LAUNCHER_ENV, "").strip()
    if not want.isdigit() or not sys.platform.startswith("linux"):
        return False
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) != 0:
        return False
    if os.getppid() != int(want):  # reparented: the launcher died before the prctl
        os.kill(os.getpid(), signal.SIGTERM)
    return True


def params_files_from_argv(argv: Sequence[str]) -> list[str]:
    """Every path given as ``--params-file PATH`` in a ROS argument list, in order."""
    files = []
    for i, arg in enumerate(argv):
        if arg == "--params-file" and i + 1 < len(argv):
            files.append(argv[i + 1])
    return files


LIVE_HINT = "set while the node runs"


def _readonly_reason(name: str) -> str:
    return f"{name} is read-only: set at start-up; restart the node with -p {name}:=VALUE (or a --params-file)"


def parameter_descriptor(p, live: bool):
    """The ROS ParameterDescriptor of schema entry ``p``: its static type, its range as
    FloatingPointRange/IntegerRange (scalars; ROS has no range for arrays, so an array's range
    is in the description and the on-set check), unit and meaning in the description, and
    ``read_only`` unless the parameter is tuned live (``live``)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType

    types = {
        "bool": ParameterType.PARAMETER_BOOL,
        "int": ParameterType.PARAMETER_INTEGER,
        "float": ParameterType.PARAMETER_DOUBLE,
        "str": ParameterType.PARAMETER_STRING,
        "list_int": ParameterType.PARAMETER_INTEGER_ARRAY,
        "list_float": ParameterType.PARAMETER_DOUBLE_ARRAY,
        "list_str": ParameterType.PARAMETER_STRING_ARRAY,
    }
    kind = p.kind
    text = p.doc or p.name
    if p.unit:
        text += f" [{p.unit}]"
    text += f"; allowed: {p.allowed()}; " + (LIVE_HINT if live else "read-only (set at start-up)")
    d = ParameterDescriptor(name=p.name, type=types[kind], description=text, read_only=not live)
    if p.choices is not None:
        d.additional_constraints = "one of: " + ", ".join(p.choices)
    if kind == "float" and (p.lo is not None or p.hi is not None):
        big = sys.float_info.max
        d.floating_point_range = [
            FloatingPointRange(
                from_value=float(-big if p.lo is None else p.lo),
                to_value=float(big if p.hi is None else p.hi),
                step=0.0,
            )
        ]
    elif kind == "int" and (p.lo is not None or p.hi is not None):
        d.integer_range = [
            IntegerRange(
                from_value=int(-(2**63) if p.lo is None else p.lo),
                to_value=int(2**63 - 1 if p.hi is None else p.hi),
                step=0,
            )
        ]
    elif kind.startswith("list") and (p.lo is not None or p.hi is not None):
        d.additional_constraints = f"each element in [{p.lo:g}, {p.hi:g}]" + (f" {p.unit}" if p.unit else "")
    return d


def _plain(value):
    """A parameter value as the schema checks it (tuples and arrays as lists)."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    return list(value) if isinstance(value, tuple) else value


def _as_schema_type(p, value):
    """``value`` with whole numbers made floats where ``p`` holds floats (ROS types ``1`` as an
    integer: ``-p rate_hz:=100`` and ``ros2 param set ... 16`` mean 100.0 and 16.0)."""
    value = _plain(value)
    kind = p.kind
    if kind == "float" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if (
        kind == "list_float"
        and isinstance(value, list)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    ):
        return [float(v) for v in value]
    return value


class LiveParameters:
    """The parameter side of a node: the schema declared with descriptors, and set requests
    checked and applied.

    * Every schema parameter is declared with :func:`parameter_descriptor`; ``live`` names the
      ones that may change while the node runs, every other one is read-only.
    * A set request (``ros2 param set``, ``tiltwing param set``, the set_parameters services) is
      checked against the schema first: a read-only parameter is refused with the reason
      "<name> is read-only: set at start-up; restart the node with -p <name>:=VALUE", a value of
      the wrong type or outside its range with the schema's message (the name, the value and the
      allowed range). A whole number for a float parameter is taken as that float. rclpy's own
      parameters (use_sim_time, ...) pass to rclpy untouched.
    * An accepted set of live parameters calls ``apply(changes)`` (the new values by name,
      converted by the schema) before the node stores them; if ``apply`` raises ParamError or
      ValueError (a cross-check between parameters, say) the set is refused with its message.

    The refusal reasons come from a wrapper of the node's public ``set_parameters_atomically``,
    the method rclpy's parameter services call: rclpy itself would refuse a read-only parameter
    with "Trying to set a read-only parameter" and no hint, and a whole number for a float with a
    type error. The same check runs again in the on-set callback for sets made inside the process.
    """

    def __init__(self, node, schema: Schema, live: Sequence[str] = (), apply: Callable | None = None):
        from rclpy.parameter import Parameter

        unknown = sorted(set(live) - set(schema.names()))
        if unknown:
            raise ValueError(f"live parameters not in the schema of {schema.node}: {', '.join(unknown)}")
        self.node, self.schema, self.live, self.apply = node, schema, frozenset(live), apply
        self._Parameter = Parameter
        node.add_on_set_parameters_callback(self._on_set)
        inner = node.set_parameters_atomically

        def set_parameters_atomically(parameter_list):
            from rcl_interfaces.msg import SetParametersResult

            fixed = []
            for param in parameter_list:
                why, param = self._check(param)
                if why:
                    return SetParametersResult(successful=False, reason=why)
                fixed.append(param)
            return inner(fixed)

        node.set_parameters_atomically = set_parameters_atomically

    def _check(self, param):
        """(refusal reason or '', the parameter with its value in the schema's type)."""
        name = param.name
        if name not in self.schema.names():
            return "", param  # rclpy's own, or undeclared: rclpy answers
        if name not in self.live:
            return _readonly_reason(name), param
        p = self.schema.get(name)
        try:
            value = p.check(_as_schema_type(p, param.value), f"node {self.node.get_name()!r}")
        except ParamError as exc:
            return str(exc), param
        if isinstance(value, list) and not value:
            return "", param  # an empty list has no ROS type of its own: as sent
        return "", self._Parameter(name, value=value)

    def _on_set(self, parameter_list):
        from rcl_interfaces.msg import SetParametersResult

        changes = {}
        for param in parameter_list:
            if param.name not in self.schema.names():
                continue
            why, checked = self._check(param)
            if why:
                return SetParametersResult(successful=False, reason=why)
            changes[param.name] = _plain(checked.value)
        if changes and self.apply is not None:
            try:
                self.apply(changes)
            except (ParamError, ValueError) as exc:
                return SetParametersResult(successful=False, reason=f"refused: {exc}")
            self.node.get_logger().info("set " + ", ".join(f"{k} = {v}" for k, v in changes.items()))
        return SetParametersResult(successful=True)


def declare_and_validate(
    node, schema: Schema, argv: Sequence[str] | None = None, live: Sequence[str] = (), apply: Callable | None = None
) -> dict[str, Any]:
    """Declare ``schema`` on ``node`` and return the validated values.

    Each ``--params-file`` in ``argv`` (default: sys.argv) is checked against the schema first, so
    that a wrong key or value is reported with the file's name; then the values the node actually
    holds (files and ``-p`` overrides merged by rclpy) are checked once more.
    Every parameter is declared statically typed with its schema range (parameter_descriptor);
    the ``live`` ones may be set while the node runs, each accepted set calling
    ``apply(changes)`` (:class:`LiveParameters`); all the others are read-only.
    Raises ParamError.
    """
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException, ParameterException
    from rclpy.parameter import Parameter

    argv = sys.argv if argv is None else argv
    for path in params_files_from_argv(argv):
        load_params_file(path, schema, node=node.get_name())
    live = tuple(live)
    where = f"node {node.get_name()!r} parameter"
    for p in schema:
        default = _as_schema_type(p, p.default)
        desc = parameter_descriptor(p, p.name in live)
        try:
            try:
                node.declare_parameter(p.name, default, desc)
            except (InvalidParameterTypeException, InvalidParameterValueException):
                # an override of another ROS type (an integer for a float, say) or out of range:
                # read it untyped, check and convert it by the schema (whose message names the
                # allowed range), declare it typed with the converted value
                from rcl_interfaces.msg import ParameterDescriptor

                raw = node.declare_parameter(p.name, default, ParameterDescriptor(dynamic_typing=True)).value
                node.undeclare_parameter(p.name)
                value = p.check(_as_schema_type(p, raw), where)
                node.declare_parameter(p.name, value, parameter_descriptor(p, p.name in live), ignore_override=True)
        except ParameterException as exc:
            raise ParamError(f"node {node.get_name()!r} parameter {p.name}: {exc}") from None
    values = {}
    for p in schema:
        value = node.get_parameter(p.name).value
        if isinstance(value, Parameter):  # pragma: no cover - defensive
            value = value.value
        values[p.name] = p.check(_as_schema_type(p, value), where)
    node._tiltwing_live_parameters = LiveParameters(node, schema, live, apply)
    return values


EXECUTOR_ENV = "TILTWING_EXECUTOR"
EXECUTORS = ("events", "single", "drain")


def executor_kind(preferred: str = "single") -> str:
    """The executor to use: ``preferred``, or for an events- or drain-capable node
    $TILTWING_EXECUTOR ('single' for every such node; 'events' only where 'events' is preferred:
    a drain node's two-argument callbacks do not run under the EventsExecutor)."""
    if preferred not in EXECUTORS:
        raise ValueError(f"executor must be one of {EXECUTORS}, not {preferred!r}")
    env = os.environ.get(EXECUTOR_ENV, "").strip()
    if preferred in ("events", "drain") and env:
        if env not in EXECUTORS:
            raise ValueError(f"{EXECUTOR_ENV}={env!r}: expected one of {', '.join(EXECUTORS)}")
        return env if env == "single" or preferred == "events" else preferred
    return preferred


def make_executor(kind: str):
    """A new executor of ``kind`` ('events' or 'single') on the default context."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor()
    if kind == "drain":
        from .drain import DrainingExecutor

        return DrainingExecutor()
    from rclpy.executors import SingleThreadedExecutor

    return SingleThreadedExecutor()


def spin(executor, kind: str, stop: Sequence = ()) -> None:
    """Spin until shutdown (Ctrl-C/SIGTERM, an exception) or, for 'events', until ``stop`` is
    non-empty (the signal flag of run_nodes)."""
    import rclpy

    if kind not in ("events", "drain"):
        executor.spin()
        return
    while rclpy.ok() and not stop:
        try:
            executor.spin_once(timeout_sec=0.1)
        except Exception:  # noqa: BLE001 - a callback cut short by Ctrl-C/SIGTERM is a stop
            if rclpy.ok():
                raise


def run_node(
    make_node: Callable[[], Any],
    argv: Sequence[str] | None = None,
    executor_factory: Callable[[], Any] | None = None,
    executor: str = "single",
) -> int:
    """Init rclpy, build the node with ``make_node()``, spin until Ctrl-C/SIGTERM, shut down.

    ``executor``: 'single' (default) or 'events' for a node whose callbacks all take one
    parameter (module docstring). ``executor_factory()`` builds the executor of that kind in place
    of :func:`make_executor` (an executor with options, say); it is spun as ``executor`` is, and
    not used when $TILTWING_EXECUTOR chose another kind.
    Returns the process exit status: 0 on a normal stop, 2 for a parameter error (printed as one
    line to stderr), 1 for a node that raised.
    """
    return run_nodes([make_node], argv, executor_factory, executor)


def run_nodes(
    makers: Sequence[Callable[[], Any]],
    argv: Sequence[str] | None = None,
    executor_factory: Callable[[], Any] | None = None,
    executor: str = "single",
) -> int:
    """:func:`run_node` for several nodes in one process, spun by one executor.

    Nodes are built in the order given and closed and destroyed in the reverse order. A node
    that ends the process from a callback calls :func:`request_exit` (a SystemExit raised in a
    callback works too, but the EventsExecutor logs it as a FATAL callback exception).
    """
    import signal

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.signals import SignalHandlerOptions

    follow_launcher()
    apply_ros_env_defaults()
    kind = executor_kind(executor)
    if kind != executor:
        executor_factory = None
    stop: list[int] = []
    if kind in ("events", "drain"):

        def on_signal(signum, frame):
            if stop:
                if signum != signal.SIGINT:
                    return  # SIGTERM/SIGHUP again (the kernel's death signal comes repeatedly)
                raise KeyboardInterrupt  # Ctrl-C twice: stop at once
            stop.append(signum)

        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, on_signal)
        rclpy.init(args=list(sys.argv if argv is None else argv), signal_handler_options=SignalHandlerOptions.NO)
    else:
        rclpy.init(args=list(sys.argv if argv is None else argv))
        # rclpy handles SIGINT and SIGTERM; a hang-up becomes a SIGTERM (the Python handler runs
        # at the node's next callback)
        signal.signal(signal.SIGHUP, lambda signum, frame: os.kill(os.getpid(), signal.SIGTERM))
    nodes: list[Any] = []
    status = 0
    try:
        for make_node in makers:
            nodes.append(make_node())
        ex = executor_factory() if executor_factory is not None else make_executor(kind)
        for node in nodes:
            ex.add_node(node)
        with _profiled(nodes):
            spin(ex, kind, stop)
        drain = getattr(ex, "drain_pending", None)
        if drain is not None and rclpy.ok():
            drain()  # what arrived before the stop is still handed over
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ParamError as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        status = 2
    except SystemExit as exc:
        status = exc.code if isinstance(exc.code, int) else 1
    finally:
        requested = [n._tiltwing_exit_status for n in nodes if hasattr(n, "_tiltwing_exit_status")]
        if requested and status == 0:
            status = requested[0]
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if callable(close):
                try:
                    close()
                except Exception as exc:  # noqa: BLE001 - the other nodes are still closed
                    if _terminal_gone(exc):  # after a hang-up the terminal cannot be restored
                        print(f"{node.get_name()}: terminal gone at close ({exc})", file=sys.stderr, flush=True)
                    else:
                        print(
                            f"error: {node.get_name()}: close failed: {type(exc).__name__}: {exc}",
                            file=sys.stderr,
                            flush=True,
                        )
                        status = status or 1
            node.destroy_node()
        rclpy.try_shutdown()
    return status


def _terminal_gone(exc: BaseException) -> bool:
    """An EIO from a terminal call (termios.error or OSError): the terminal was hung up."""
    import errno
    import termios

    return isinstance(exc, (OSError, termios.error)) and exc.args[:1] == (errno.EIO,)


PROFILE_ENV = "TILTWING_PROFILE_DIR"


@contextlib.contextmanager
def _profiled(nodes):
    """With $TILTWING_PROFILE_DIR set, profile the spinning (every callback; cProfile) and write
    <dir>/<node names>-<pid>.prof at the stop, for ``python -m pstats`` or snakeviz."""
    out_dir = os.environ.get(PROFILE_ENV, "").strip()
    if not out_dir:
        yield
        return
    import cProfile

    prof = cProfile.Profile()
    prof.enable()
    try:
        yield
    finally:
        prof.disable()
        os.makedirs(out_dir, exist_ok=True)
        names = "+".join(n.get_name() for n in nodes) or "process"
        path = os.path.join(out_dir, f"{names}-{os.getpid()}.prof")
        prof.dump_stats(path)
        print(f"profile of {names} written to {path}", file=sys.stderr, flush=True)


def request_exit(node, status: int = 0) -> None:
    """End the process that spins ``node`` with exit ``status`` (from within a callback): the
    executor stops after this callback, every node of the process is closed, run_node returns
    ``status``."""
    import rclpy

    node._tiltwing_exit_status = int(status)
    rclpy.try_shutdown(context=node.context)


def clock_from_stamps(node) -> Callable[[Any], None]:
    """Let ``node``'s ROS clock follow the stamps of the states it receives instead of /clock.

    With ``use_sim_time`` true, rclpy's time source subscribes /clock, one more delivery per
    step for every sim-time node. The fdm stamps /fdm/state with the simulation time it publishes
    on /clock at the same step, so a node that subscribes /fdm/state anyway can set its clock
    from each state's stamp: its /clock subscription is dropped and the returned function
    ``set_time(builtin_interfaces/Time)`` does what a /clock message would (sim-time timers fire,
    ``get_clock().now()`` moves). Without use_sim_time it returns a function that does nothing.
    (rclpy offers no public handle on a node's time source: tiltwing_common.private_api.)
    """
    from rclpy.time import Time

    from .private_api import drop_clock_subscription, time_source

    source = time_source(node)
    if source is None or not source.ros_time_is_active:
        return lambda stamp: None
    drop_clock_subscription(node, source)
    clock = node.get_clock()

    def set_time(stamp) -> None:
        clock.set_ros_time_override(Time.from_msg(stamp))

    return set_time


PUBLISH_DEPTH = 1000


def publisher_qos():
    """QoS of every graph publisher: reliable, volatile, keep-last PUBLISH_DEPTH (1000).

    A reliable keep-last writer drops samples that its slowest reader (the recorder) has not yet
    acknowledged once its history is full: with depth 10 a recorder 0.1 s behind a 100 Hz topic
    lost states while the lockstep graph ran several times faster than real time. A deep writer
    history costs memory only (1000 small messages)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=PUBLISH_DEPTH, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


PARTNER_POLL_S = 0.05  # wall s between looks at the graph while a loop node holds its state


def hold_for_partners(node, params: dict, subscribe: Callable[[], Any]) -> None:
    """Lockstep rule 6: call ``subscribe()`` (the node subscribes its state) once every partner of
    ``params["lockstep_partners"]`` (``'topic<writer'``, ``'topic>reader'``,
    tiltwing_common.lockstep.PartnerHold) is in this node's view of the graph, so that DDS has
    matched this node's end of each loop edge; after ``params["lockstep_partner_timeout_s"]``
    wall seconds it
    subscribes anyway and warns, naming the partners not seen. No entries: at once. Topics are
    resolved as the node's own endpoints are (namespace, remaps). A bad entry raises ParamError."""
    import time

    from rclpy.clock import Clock, ClockType

    from .lockstep import PartnerHold

    try:
        hold = PartnerHold(params["lockstep_partners"], time.monotonic(), params["lockstep_partner_timeout_s"])
    except ValueError as exc:
        raise ParamError(f"node {node.get_name()!r} parameter lockstep_partners: {exc}") from None
    if not hold.partners:
        subscribe()
        return

    def names(infos) -> set[str]:
        return {i.node_name for i in infos}

    def writers_of(topic: str) -> set[str]:
        return names(node.get_publishers_info_by_topic(node.resolve_topic_name(topic)))

    def readers_of(topic: str) -> set[str]:
        return names(node.get_subscriptions_info_by_topic(node.resolve_topic_name(topic)))

    def check() -> None:
        missing = hold.missing(writers_of, readers_of)
        if missing and not hold.expired(time.monotonic()):
            return
        node.destroy_timer(timer)
        if missing:
            node.get_logger().warn(
                f"after {hold.timeout_s:g} s still not seen: {', '.join(missing)} ('topic<node' "
                "publishes, 'topic>node' subscribes); subscribing the state anyway: a sample "
                "sent before its reader is matched is lost, and the run may not be repeatable"
            )
        else:
            waited_s = time.monotonic() - hold.start_wall_s
            node.get_logger().info(f"every loop partner seen after {waited_s:.2f} s: subscribing the state")
        subscribe()

    timer = node.create_timer(PARTNER_POLL_S, check, clock=Clock(clock_type=ClockType.STEADY_TIME))
