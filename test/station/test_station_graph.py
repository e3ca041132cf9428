"""The pilot station in a running real-time graph, seen by a Foxglove-protocol client written
with ``websockets``: /fdm/state arrives as the CDR bytes of its ros2msg schema and decodes with an
independent decoder (mcap_ros2, from the advertised schema text alone); a client publish that
does not parse or names a forbidden topic is counted and dropped, the graph goes on, and a good
one reaches /pilot/hand; a client that falls silent leaves the hand off the stick."""

import asyncio
import json
from pathlib import Path

import pytest
from station_graph import FoxgloveTestClient, StationGraph

pytestmark = pytest.mark.ros
PARAMS_DIR = Path(__file__).resolve().parents[2] / "params"


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    g = StationGraph(tmp_path_factory.mktemp("station"), PARAMS_DIR)
    yield g
    assert g.stop() == 0, g.out.read_text(errors="replace")[-2000:]


def _decoder(channel):
    from mcap_ros2._dynamic import generate_dynamic

    return generate_dynamic(channel["schemaName"], channel["schema"])[channel["schemaName"]]


async def _states(client, n: int) -> list:
    decode = _decoder(client.channels["/fdm/state"])
    out = []
    while len(out) < n:
        got = await client.recv(10.0)
        if got and got[0] == "/fdm/state":
            out.append(decode(got[2]))
    return out


def test_fdm_state_is_served_as_ros2msg_cdr(graph):
    async def run():
        c = await FoxgloveTestClient.connect(graph.ws_url)
        ch = c.channels["/fdm/state"]
        assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"]) == (
            "cdr",
            "ros2msg",
            "tiltwing_msgs/msg/AircraftState",
        )
        assert "MSG: tiltwing_msgs/ActuatorState" in ch["schema"]  # the full definition
        await c.subscribe("/fdm/state")
        states = await _states(c, 20)
        await c.close()
        return states

    states = asyncio.run(run())
    seqs = [s.seq for s in states]
    assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)  # in order, none twice
    for s in states:
        # the decoded fields are the fdm's: its altitude is -r^N_z by definition (AircraftState.msg)
        assert s.altitude_m == pytest.approx(-s.r_n_m.z, abs=1e-9)
        assert s.header.frame_id == "map_ned" and s.phase in (0, 1, 2)
    t = [s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in states]
    assert t == sorted(t) and t[-1] > t[0]


def test_bad_client_publish_is_dropped_and_counted_a_good_one_flies(graph):
    good = {"hand_on": True, "position": [0.4, 0.0, 0.0], "dh": 0}

    async def run():
        c = await FoxgloveTestClient.connect(graph.ws_url)
        assert "clientPublish" in c.server_info["capabilities"]
        await c.subscribe("/pilot/hand", "/station/status", "/fdm/state")
        hand_decode = _decoder(c.channels["/pilot/hand"])
        await c.advertise(1, "/pilot/hand", "json", "tiltwing_msgs/msg/PilotHand")
        await c.advertise(2, "/fcs/actuator_command", "json", "tiltwing_msgs/msg/ActuatorCommand")
        await c.publish(1, b'{"hand_on": tru')  # does not parse
        await c.publish(1, json.dumps({"hand_on": True, "position": [3, 0, 0]}).encode())  # beyond the stick
        await c.publish(2, json.dumps({"thrust_n": [1e4] * 8}).encode())  # not a pilot input
        status, hands, states_after = None, [], 0
        loop = asyncio.get_running_loop()
        end = loop.time() + 30.0
        while loop.time() < end:
            await c.publish(1, json.dumps(good).encode())
            got = await c.recv(5.0)
            if not got:
                continue
            topic, _, payload = got
            if topic == "/station/status":
                status = json.loads(payload)
            elif topic == "/pilot/hand":
                hands.append(hand_decode(payload))
            elif topic == "/fdm/state":
                states_after += 1
            if status and status["accepted"] > 0 and any(h.hand_on for h in hands) and states_after > 10:
                break
        # silent now: the station takes the hand off the stick
        hands_off = []
        end = loop.time() + 10.0
        while loop.time() < end and not hands_off:
            got = await c.recv(5.0)
            if got and got[0] == "/pilot/hand":
                h = hand_decode(got[2])
                if not h.hand_on:
                    hands_off.append(h)
        await c.close()
        return status, hands, states_after, hands_off

    status, hands, states_after, hands_off = asyncio.run(run())
    assert status is not None, "no /station/status"
    assert status["dropped"]["parse"] == 2, status
    assert status["dropped"]["unknown_channel"] >= 1, status  # the actuator command
    assert status["accepted"] >= 1
    on = [h for h in hands if h.hand_on]
    assert on and list(on[-1].position) == pytest.approx(good["position"])
    assert states_after > 10  # the graph went on
    assert hands_off and hands_off[0].dh == 0.0  # silent client: hand off, heave hold
    assert "dropped" in graph.station_log()  # the counts are logged
