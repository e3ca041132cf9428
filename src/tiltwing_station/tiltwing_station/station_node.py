"""station node: the live graph over the Foxglove WebSocket protocol, and the PFD page.

* Every graph topic becomes a Foxglove channel (encoding ``cdr``, schema ``ros2msg`` with the
  full definition, tiltwing_tools.msg_definitions) when it appears; a topic is subscribed raw
  (the CDR bytes as they arrive, no decoding) while a client subscribes to it, and the bytes go
  out unchanged; /tf, /tf_static and /robot_description too, once the graph publishes them (a
  latched topic is subscribed anew for each client that joins, so it gets the samples). What
  foxglove_bridge does in C++ on a full ROS install.
* The JSON channel ``/station/pfd`` carries the PFD frame (tiltwing_station.pfd_view) at up to
  pfd_rate_hz; ``/station/status`` the client message counts every status_period_s.
* Clients may publish on the pilot-input topics only (tiltwing_station.client_input): each
  message is parsed and published as a new message; what does not parse, names an unknown
  channel or exceeds the rate is dropped and counted, and the counts are logged.
* pilot:=true (``tiltwing launch --pilot browser``): the station is the run's pilot source and
  publishes /pilot/hand at rate_hz, hand off once the client has been silent for hand_timeout_s.
* The page (web/) and ``/config.json`` on http_host:http_port.

Namespaces: the station names its topics relative, as the other nodes do, so under ``-r
__ns:=/a1`` (``tiltwing launch --namespace a1 --live``) it reads ``/a1/fdm/state``, publishes
``/a1/pilot/hand`` and ``/a1/joy``, and takes client input on those resolved names only. It
serves the topics under its namespace only (as the namespaced recorder records them), each
channel under its resolved name; /tf and /tf_static are whatever the graph makes of them (the
launchers remap them into the namespace, graph_description). ``/station/pfd`` and
``/station/status`` are the server's own JSON channels, not graph topics: their names are the
same in every namespace, and ``/config.json`` tells the page the hand topic to publish on.

Listens on 127.0.0.1 (ws_port 8765, http_port 8080) unless ws_host / http_host say otherwise.
"""

from __future__ import annotations

import fnmatch
import ipaddress
import sys
import threading
import time
from pathlib import Path

from foxglove.websocket import Capability
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from sensor_msgs.msg import Joy

import foxglove
from pilot_interface.joy_mapping import joy_to_hand
from pilot_interface.messages import hand_to_msg
from pilot_interface.pilot_schema import JOY_SCHEMA
from tiltwing_common.params import find_params_dir
from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_msgs.msg import PilotHand
from tiltwing_tools.msg_definitions import DefinitionError, full_definition
from tiltwing_tools.topic_tools import adapted_qos, import_message_class

from .client_input import HAND_TOPIC, JOY_TOPIC, ClientInputGuard, HandWatch, pilot_inputs
from .pfd_view import PFD_JSON_SCHEMA, PfdView, pfd_config
from .station_schema import STATION_SCHEMA
from .web_server import PageServer

PFD_INPUTS = ("/fdm/state", "/force_feedback/cue", "/pilot/stick")  # root-namespace names


def _loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


class _Listener(foxglove.websocket.ServerListener):
    def __init__(self, node: StationNode):
        self.node = node

    def on_subscribe(self, client, channel) -> None:
        self.node.client_subscribed(channel.topic, +1)

    def on_unsubscribe(self, client, channel) -> None:
        self.node.client_subscribed(channel.topic, -1)

    def on_client_advertise(self, client, channel) -> None:
        why = self.node.guard.advertise(client.id, channel.id, channel.topic, channel.encoding)
        if why:
            self.node.get_logger().warning(
                f"client {client.id} advertised {channel.topic} ({channel.encoding}): its messages are dropped: {why}"
            )

    def on_client_unadvertise(self, client, client_channel_id) -> None:
        self.node.guard.unadvertise(client.id, client_channel_id)

    def on_message_data(self, client, client_channel_id, data) -> None:
        self.node.client_message(client.id, client_channel_id, data)


class StationNode(Node):
    def __init__(self, **node_options):
        super().__init__("station", **node_options)
        self.p = p = declare_and_validate(self, STATION_SCHEMA)
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        ns = self.get_namespace()
        self._prefix = "" if ns == "/" else ns + "/"  # only topics under it are served ("" = all)
        inputs = pilot_inputs(self.resolve_topic_name)
        self.guard = ClientInputGuard(p["client_rate_max_hz"], p["client_burst"], p["client_max_bytes"], inputs=inputs)
        self.watch = HandWatch(p["hand_timeout_s"])
        self.joy_params = JOY_SCHEMA.resolve({})  # the joy pilot's default mapping (pilot mode)
        self.hand_topic = {k: t for t, k in inputs.items()}[HAND_TOPIC]
        self.hand_pub = self.create_publisher(PilotHand, HAND_TOPIC.lstrip("/"), publisher_qos())
        self.joy_pub = self.create_publisher(Joy, JOY_TOPIC.lstrip("/"), 10)
        # resolved name -> root-namespace name of the PFD's inputs
        self.pfd_inputs = {self.resolve_topic_name(t.lstrip("/")): t for t in PFD_INPUTS}
        self.view = PfdView()
        self._latest: dict[str, bytes] = {}
        self._pfd_period_ns = int(1e9 / p["pfd_rate_hz"])
        self._pfd_next_ns = 0
        self._lock = threading.Lock()
        self._wanted: dict[str, int] = {}
        self._channels: dict[str, foxglove.Channel] = {}
        self._subs: dict[str, object] = {}
        self._types: dict[str, str] = {}
        self._latched: set[str] = set()  # subscribed transient-local (/tf_static, /robot_description)
        self._joined: set[str] = set()  # topics a client subscribed to since the last reconcile
        self._skipped: set[str] = set()
        self._last_counts = None
        for host in (p["ws_host"], p["http_host"]):
            if not _loopback(host):
                self.get_logger().warning(
                    f"listening on {host}: the graph and its pilot input are open to that network"
                )
        self.pfd_channel = foxglove.Channel("/station/pfd", message_encoding="json", schema=PFD_JSON_SCHEMA)
        self.status_channel = foxglove.Channel("/station/status", message_encoding="json", schema={"type": "object"})
        self.server = foxglove.start_server(
            name="tiltwing station",
            host=p["ws_host"],
            port=p["ws_port"],
            capabilities=[Capability.ClientPublish],
            supported_encodings=["json", "cdr"],
            server_listener=_Listener(self),
        )
        self.page = None
        if p["http_port"]:
            speeds = p["speeds_file"] or str(Path(find_params_dir()) / "command_filter.yaml")
            self.page = PageServer(
                p["http_host"],
                p["http_port"],
                pfd_config(
                    speeds,
                    ws_port=self.server.port,
                    hand_topic=self.hand_topic,
                    namespace=ns,
                    pilot=p["pilot"],
                    hand_timeout_s=p["hand_timeout_s"],
                    send_rate_hz=p["rate_hz"],
                ),
            )
        self._discover()
        self.create_timer(p["discovery_period_s"], self._discover, clock=wall)
        self.create_timer(0.1, self._reconcile, clock=wall)
        self.create_timer(p["status_period_s"], self._status, clock=wall)
        if p["pilot"]:
            self.create_timer(1.0 / p["rate_hz"], self._pilot_tick)
        self.get_logger().info(
            f"Foxglove WebSocket ws://{p['ws_host']}:{self.server.port}"
            + (f", PFD http://{p['http_host']}:{self.page.port}/" if self.page else "")
            + (f" (pilot source: {self.hand_topic} from the client)" if p["pilot"] else "")
        )

    # graph -> clients
    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if (
                topic in self._channels
                or topic in self._skipped
                or not topic.startswith(self._prefix)
                or any(fnmatch.fnmatchcase(topic, pat) for pat in self.p["exclude"] if pat)
            ):
                continue
            try:
                import_message_class(types[0])
                schema = foxglove.Schema(name=types[0], encoding="ros2msg", data=full_definition(types[0]).encode())
            except (LookupError, DefinitionError) as exc:
                self.get_logger().warning(f"not serving {topic}: {exc}")
                self._skipped.add(topic)
                continue
            self._channels[topic] = foxglove.Channel(topic, message_encoding="cdr", schema=schema)
            self._types[topic] = types[0]

    def client_subscribed(self, topic: str, delta: int) -> None:
        """Called from the server's thread; the subscriptions follow in :meth:`_reconcile`."""
        with self._lock:
            self._wanted[topic] = max(0, self._wanted.get(topic, 0) + delta)
            if delta > 0:
                self._joined.add(topic)

    def _reconcile(self) -> None:
        with self._lock:
            wanted = {t for t, n in self._wanted.items() if n > 0}
            joined, self._joined = self._joined, set()
        needed = (wanted | set(self.pfd_inputs)) & set(self._channels)
        # a latched topic's samples came once, when the station subscribed: for a client that
        # joins later the subscription is made anew, so DDS delivers them again (to every
        # client of the channel; a repeated latched sample is harmless)
        for topic in joined & self._latched & set(self._subs):
            self.destroy_subscription(self._subs.pop(topic))
        for topic in needed - set(self._subs):
            pubs = self.get_publishers_info_by_topic(topic)
            if not pubs:
                continue
            cls = import_message_class(self._types[topic])
            qos = adapted_qos(pubs, 10)
            self._subs[topic] = self.create_subscription(cls, topic, self._forwarder(topic), qos, raw=True)
            if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL:
                self._latched.add(topic)
        for topic in set(self._subs) - needed:
            self.destroy_subscription(self._subs.pop(topic))

    def _forwarder(self, topic: str):
        channel = self._channels[topic]
        latest = self._latest
        kind = self.pfd_inputs.get(topic)  # its root-namespace name if the PFD reads it
        is_state = kind == "/fdm/state"

        def on_message(data: bytes) -> None:
            now = time.time_ns()
            channel.log(data, log_time=now)
            if kind is not None:
                latest[kind] = data
            if is_state and now >= self._pfd_next_ns:
                self._pfd_next_ns = now + self._pfd_period_ns
                self.pfd_channel.log(
                    self.view.frame(data, latest.get("/force_feedback/cue"), latest.get("/pilot/stick"), now),
                    log_time=now,
                )

        return on_message

    # clients -> graph
    def client_message(self, client_id: int, channel_id: int, data: bytes) -> None:
        """Called from the server's thread for each client message (client_input decides)."""
        got = self.guard.accept(client_id, channel_id, data)
        if got is None:
            return
        kind, value = got
        stamp = self.get_clock().now().to_msg()
        if kind == JOY_TOPIC:
            axes, buttons = value
            msg = Joy()
            msg.header.stamp = stamp
            msg.axes, msg.buttons = [float(a) for a in axes], [int(b) for b in buttons]
            self.joy_pub.publish(msg)
            if not self.p["pilot"]:
                return
            try:
                value = joy_to_hand(axes, buttons, self.joy_params)
            except ValueError:
                return
        if self.p["pilot"]:
            self.watch.update(value)
        self.hand_pub.publish(hand_to_msg(value, stamp))

    def _pilot_tick(self) -> None:
        self.hand_pub.publish(hand_to_msg(self.watch.current(), self.get_clock().now().to_msg()))

    def _status(self) -> None:
        counts = self.guard.counts()
        self.status_channel.log(counts)
        key = (counts["accepted"], tuple(counts["dropped"].values()))
        if key != self._last_counts and any(counts["dropped"].values()):
            self.get_logger().warning(
                f"client messages: {counts['accepted']} forwarded, dropped "
                + ", ".join(f"{k} {v}" for k, v in counts["dropped"].items())
                + f" (last: {counts['last_error']})"
            )
        self._last_counts = key

    def close(self) -> None:
        counts = self.guard.counts()
        self.get_logger().info(
            f"client messages: {counts['accepted']} forwarded, dropped "
            + ", ".join(f"{k} {v}" for k, v in counts["dropped"].items())
        )
        self.server.stop()
        if self.page is not None:
            self.page.close()


def main(argv=None) -> int:
    return run_node(StationNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
