"""A latched topic (transient local: /tf_static, /robot_description) reaches every Foxglove client,
also one that subscribes after the station first took its samples: the station alone beside a
publisher of this process; a second client joins while the first is still subscribed."""

import asyncio
import subprocess
from pathlib import Path

import pytest
from station_graph import FoxgloveTestClient, station_params
from waiting import wait_text

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]


def test_latched_topic_reaches_a_late_client(tmp_path, ros_node):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from tiltwing_tools.processes import find_executable

    params, ws_port, _ = station_params(tmp_path, ROOT / "params")
    node = getattr(ros_node, "node", ros_node)
    pub = node.create_publisher(
        String,
        "/robot_description",
        QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL),
    )
    pub.publish(String(data="<robot name='tiltwing'/>"))
    out = tmp_path / "station.log"
    proc = subprocess.Popen(
        [
            str(find_executable("tiltwing_station", "station")),
            "--ros-args",
            "--params-file",
            str(params / "station.yaml"),
            "-p",
            "http_port:=0",
        ],
        stdout=open(out, "wb"),
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
    )

    async def latched(c) -> bytes:
        while True:
            got = await c.recv(10.0)
            if got and got[0] == "/robot_description":
                return got[2]

    async def two_clients() -> tuple[bytes, bytes]:
        a = await FoxgloveTestClient.connect(f"ws://127.0.0.1:{ws_port}")
        await a.subscribe("/robot_description")
        first = await latched(a)
        b = await FoxgloveTestClient.connect(f"ws://127.0.0.1:{ws_port}")  # a is still subscribed
        await b.subscribe("/robot_description")
        second = await latched(b)
        await a.close()
        await b.close()
        return first, second

    try:
        wait_text(lambda: out.read_text(errors="replace"), "Foxglove WebSocket", proc, 60.0)
        first, second = asyncio.run(asyncio.wait_for(two_clients(), 60.0))
    finally:
        proc.terminate()
        proc.wait(timeout=20)
        node.destroy_publisher(pub)
    assert b"tiltwing" in first and second == first
