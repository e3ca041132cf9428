"""``tiltwing launch --live`` beside another pilot (its own module: the graph of
test_station_graph.py must be gone first, one graph per ROS domain)."""

import asyncio
import json
from pathlib import Path

import pytest
from station_graph import FoxgloveTestClient, StationGraph

pytestmark = pytest.mark.ros
PARAMS_DIR = Path(__file__).resolve().parents[2] / "params"


def _decoder(channel):
    from mcap_ros2._dynamic import generate_dynamic

    return generate_dynamic(channel["schemaName"], channel["schema"])[channel["schemaName"]]


def test_live_station_beside_the_joy_pilot_flies_a_clients_joy(tmp_path):
    """``--live`` adds the station to a graph with another pilot: a client's sensor_msgs/Joy on
    /joy (what Foxglove's joystick panels publish) reaches the joy pilot, whose hand follows it
    through the default mapping of params/pilot.yaml (axis 1 is stick x, scale +1)."""
    g = StationGraph(tmp_path, PARAMS_DIR, pilot="joy")

    async def run():
        c = await FoxgloveTestClient.connect(g.ws_url)
        await c.subscribe("/pilot/hand")
        decode = _decoder(c.channels["/pilot/hand"])
        await c.advertise(1, "/joy", "json", "sensor_msgs/msg/Joy")
        loop = asyncio.get_running_loop()
        end = loop.time() + 30.0
        while loop.time() < end:
            await c.publish(1, json.dumps({"axes": [0.0, 0.5, 0.0], "buttons": [0] * 8}).encode())
            got = await c.recv(5.0)
            if got and got[0] == "/pilot/hand":
                h = decode(got[2])
                if h.hand_on and h.position[0] == pytest.approx(0.5):
                    await c.close()
                    return h
        await c.close()
        return None

    try:
        hand = asyncio.run(run())
    finally:
        assert g.stop() == 0, g.out.read_text(errors="replace")[-2000:]
    assert hand is not None, "the joy pilot's hand never followed the client's /joy"
    assert list(hand.position[1:]) == pytest.approx([0.0, 0.0])
