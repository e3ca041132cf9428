"""The pilot station of a namespaced graph (``tiltwing launch --namespace a1 --live``), seen by
the Foxglove-protocol client of the bridge tests: it serves /a1's topics only, under their
resolved names (/tf remapped into the namespace as the launchers do for every node); /a1/fdm/state
decodes from its advertised schema; a client hand on /a1/pilot/hand reaches /a1's stick, while
one on the root-namespace /pilot/hand is refused as any other topic; the PFD frames still come
and the page is told the namespaced hand topic. Its own module: one graph per ROS domain."""

import asyncio
import json
import urllib.request
from pathlib import Path

import pytest
from station_graph import FoxgloveTestClient, StationGraph

pytestmark = pytest.mark.ros
PARAMS_DIR = Path(__file__).resolve().parents[2] / "params"
NS = "/a1"


def _decoder(channel):
    from mcap_ros2._dynamic import generate_dynamic

    return generate_dynamic(channel["schemaName"], channel["schema"])[channel["schemaName"]]


def test_namespaced_station_serves_its_graph_and_flies_a_clients_hand(tmp_path):
    # the joy pilot publishes nothing until a /a1/joy arrives: the client's hand is the only one
    g = StationGraph(tmp_path, PARAMS_DIR, "--namespace", NS.strip("/"), pilot="joy")
    hand = {"hand_on": True, "position": [0.4, 0.0, 0.0], "dh": 0}

    async def run():
        c = await FoxgloveTestClient.connect(g.ws_url)
        await c.wait_for(lambda: {f"{NS}/fdm/state", f"{NS}/pilot/stick", f"{NS}/tf"} <= set(c.channels), 20.0)
        await c.subscribe(f"{NS}/fdm/state", f"{NS}/pilot/stick", "/station/pfd", "/station/status")
        state_decode = _decoder(c.channels[f"{NS}/fdm/state"])
        stick_decode = _decoder(c.channels[f"{NS}/pilot/stick"])
        await c.advertise(1, f"{NS}/pilot/hand", "json", "tiltwing_msgs/msg/PilotHand")
        await c.advertise(2, "/pilot/hand", "json", "tiltwing_msgs/msg/PilotHand")  # not this graph's
        got = {"states": [], "stick": None, "pfd": 0, "status": None}
        loop = asyncio.get_running_loop()
        end = loop.time() + 30.0
        while loop.time() < end:
            await c.publish(1, json.dumps(hand).encode())
            await c.publish(2, json.dumps(hand).encode())
            m = await c.recv(5.0)
            if not m:
                continue
            topic, _, payload = m
            if topic == f"{NS}/fdm/state":
                got["states"].append(state_decode(payload))
            elif topic == f"{NS}/pilot/stick":
                s = stick_decode(payload)
                # the stick follows the hand's position (0.4) from its zero point: well past
                # half-way it can only be the client's hand moving it
                if s.hand_on and s.dx > 0.2:
                    got["stick"] = s
            elif topic == "/station/pfd":
                got["pfd"] += 1
            elif topic == "/station/status":
                got["status"] = json.loads(payload)
            if got["stick"] is not None and len(got["states"]) > 10 and got["pfd"] > 0 and got["status"]:
                break
        channels = set(c.channels)
        await c.close()
        return got, channels

    try:
        got, channels = asyncio.run(run())
        with urllib.request.urlopen(g.page_url + "config.json", timeout=10) as r:
            config = json.loads(r.read())
    finally:
        assert g.stop() == 0, g.out.read_text(errors="replace")[-2000:]
    graph_channels = channels - {"/station/pfd", "/station/status"}
    assert all(t.startswith(NS + "/") for t in graph_channels), sorted(graph_channels)
    assert f"{NS}/tf_static" in channels or f"{NS}/tf" in channels  # tf remapped into the namespace
    states = got["states"]
    assert len(states) > 10, got
    for s in states:
        # the decoded fields are the fdm's: its altitude is -r^N_z by definition (AircraftState.msg)
        assert s.altitude_m == pytest.approx(-s.r_n_m.z, abs=1e-9)
        assert s.header.frame_id == "map_ned"
    assert got["stick"] is not None, f"/a1's stick never followed the client's hand on {NS}/pilot/hand"
    assert got["pfd"] > 0  # the PFD's inputs resolve under the namespace
    status = got["status"]
    assert status is not None and status["accepted"] >= 1 and status["dropped"]["unknown_channel"] >= 1, status
    assert config["hand_topic"] == f"{NS}/pilot/hand" and config["namespace"] == NS
