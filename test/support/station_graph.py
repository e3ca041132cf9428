"""A real-time graph with the pilot station as its pilot (tiltwing launch --pilot browser), on
free ports, and a small Foxglove-protocol client (websockets) for the station tests."""

from __future__ import annotations

import asyncio
import json
import shutil
import signal
import socket
import struct
import subprocess
import sys
from pathlib import Path

import yaml
from waiting import wait_text

SUBPROTOCOL = "foxglove.sdk.v1"  # what foxglove-sdk's server speaks


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def station_params(tmp: Path, src_params: Path) -> tuple[Path, int, int]:
    """A copy of the parameter folder whose station.yaml names free ports: (folder, ws, http)."""
    params = tmp / "params"
    shutil.copytree(src_params, params)
    ws_port, http_port = free_port(), free_port()
    path = params / "station.yaml"
    doc = yaml.safe_load(path.read_text())
    key = next(k for k in doc if str(k).rsplit("/", 1)[-1] == "station")  # "/**/station": any namespace
    doc[key]["ros__parameters"].update(ws_port=ws_port, http_port=http_port)
    path.write_text(yaml.safe_dump(doc))
    return params, ws_port, http_port


class StationGraph:
    """``tiltwing launch --mode realtime --pilot browser`` (or another pilot with ``--live``) with
    the station on free ports."""

    def __init__(self, tmp: Path, src_params: Path, *extra: str, pilot: str = "browser"):
        self.params, self.ws_port, self.http_port = station_params(tmp, src_params)
        self.out = tmp / "launch.out"
        self.run_dir = tmp / "run"
        self.proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "tiltwing_tools.cli",
                "launch",
                "--mode",
                "realtime",
                "--pilot",
                pilot,
                *([] if pilot == "browser" else ["--live"]),
                "--no-record",
                "--params-dir",
                str(self.params),
                "--out",
                str(self.run_dir),
                *extra,
            ],
            stdout=open(self.out, "wb"),
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        wait_text(lambda: self.out.read_text(errors="replace"), r"graph up after", self.proc, 120.0)

    @property
    def ws_url(self) -> str:
        return f"ws://127.0.0.1:{self.ws_port}"

    @property
    def page_url(self) -> str:
        return f"http://127.0.0.1:{self.http_port}/"

    def station_log(self) -> str:
        return (self.run_dir / "logs" / "station.log").read_text(errors="replace")

    def stop(self) -> int:
        self.proc.send_signal(signal.SIGINT)
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


class FoxgloveTestClient:
    """The client side of the Foxglove WebSocket protocol over ``websockets`` (asyncio)."""

    def __init__(self, ws):
        self.ws, self.channels, self.subs, self.server_info = ws, {}, {}, None

    @classmethod
    async def connect(cls, url: str) -> FoxgloveTestClient:
        import websockets

        c = cls(await websockets.connect(url, subprotocols=[SUBPROTOCOL], max_size=None))
        await c.wait_for(lambda: c.server_info is not None and c.channels, 10.0)
        return c

    def _text(self, m: dict) -> None:
        if m["op"] == "serverInfo":
            self.server_info = m
        elif m["op"] == "advertise":
            for ch in m["channels"]:
                self.channels[ch["topic"]] = ch

    async def recv(self, timeout_s: float):
        """The next (topic, log_time_ns, payload) of a subscription, or None for a text frame."""
        m = await asyncio.wait_for(self.ws.recv(), timeout_s)
        if isinstance(m, str):
            self._text(json.loads(m))
            return None
        op, sub_id, log_ns = struct.unpack_from("<BIQ", m)
        return (self.subs.get(sub_id), log_ns, m[13:]) if op == 1 else None

    async def wait_for(self, cond, timeout_s: float) -> None:
        loop = asyncio.get_running_loop()
        end = loop.time() + timeout_s
        while not cond():
            await self.recv(max(0.01, end - loop.time()))

    async def subscribe(self, *topics: str) -> None:
        await self.wait_for(lambda: all(t in self.channels for t in topics), 10.0)
        subs = []
        for t in topics:
            sid = len(self.subs) + 1
            self.subs[sid] = t
            subs.append({"id": sid, "channelId": self.channels[t]["id"]})
        await self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    async def advertise(self, channel_id: int, topic: str, encoding: str, schema_name: str) -> None:
        await self.ws.send(
            json.dumps(
                {
                    "op": "advertise",
                    "channels": [{"id": channel_id, "topic": topic, "encoding": encoding, "schemaName": schema_name}],
                }
            )
        )

    async def publish(self, channel_id: int, payload: bytes) -> None:
        await self.ws.send(struct.pack("<BI", 1, channel_id) + payload)

    async def close(self) -> None:
        await self.ws.close()
