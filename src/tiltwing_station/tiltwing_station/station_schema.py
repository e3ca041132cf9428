"""Parameter schema of the station node (params/station.yaml). No rclpy here."""

from __future__ import annotations

from tiltwing_common.params import Param, Schema

__all__ = ["STATION_SCHEMA"]

STATION_SCHEMA = Schema(
    "station",
    [
        Param(
            "ws_host",
            "127.0.0.1",
            doc="address the Foxglove WebSocket server listens on; another "
            "address than the loopback one exposes the graph (and its pilot input) to the network",
        ),
        Param("ws_port", 8765, 1, 65535, "", "port of the Foxglove WebSocket server"),
        Param("http_host", "127.0.0.1", doc="address the PFD page is served on"),
        Param("http_port", 8080, 0, 65535, "", "port of the PFD page; 0 = no page"),
        Param(
            "pilot",
            False,
            doc="true: the station is the run's pilot source (tiltwing launch --pilot "
            "browser): it publishes /pilot/hand at rate_hz from the client's input, hand off when the "
            "client has sent nothing for hand_timeout_s",
        ),
        Param("rate_hz", 50.0, 1.0, 1000.0, "Hz", "rate of /pilot/hand in pilot mode (simulation time)"),
        Param(
            "hand_timeout_s",
            0.3,
            0.05,
            5.0,
            "s",
            "wall time without client input after which the "
            "hand is off the stick (pilot mode; sec:req requirement 2: the aircraft holds its state)",
        ),
        Param(
            "client_rate_max_hz",
            250.0,
            1.0,
            10000.0,
            "Hz",
            "sustained rate of messages one client channel may publish; more is dropped and counted",
        ),
        Param("client_burst", 25, 1, 10000, "", "messages a client channel may send at once above the sustained rate"),
        Param("client_max_bytes", 4096, 64, 1 << 20, "B", "largest client message; larger is dropped"),
        Param("pfd_rate_hz", 60.0, 1.0, 1000.0, "Hz", "largest rate of the derived /station/pfd frames (wall clock)"),
        Param("discovery_period_s", 0.5, 0.05, 60.0, "s", "how often the graph is polled for topics"),
        Param(
            "status_period_s",
            1.0,
            0.1,
            60.0,
            "s",
            "period of /station/status (client message counts); changed counts are also logged",
        ),
        Param("exclude", ["/parameter_events"], doc="topics never served (fnmatch patterns)"),
        Param(
            "speeds_file",
            "",
            doc="command filter parameter file with the phase speeds V_min, V_h/t, "
            "V_t/c, V_max (sec:config); '' = command_filter.yaml of the parameter folder",
        ),
    ],
)
