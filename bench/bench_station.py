"""Speed of the pilot station on a real-time graph flown by its PFD page (headless chromium).

One run of ``tiltwing launch --mode realtime --pilot browser`` with the page open in Debian's
chromium (Playwright) and a Foxglove-protocol client subscribed to every topic (the bridge at
full graph rate). Measured:

* state to PFD on screen: wall time from the bridge's receipt of an /fdm/state (the frame's
  ``wall_ns``) to the page's draw of it (``performance.timeOrigin + performance.now()``, the same
  machine clock), p50/p95/max, and the rate of drawn frames;
* key press to hand message: from the page's keydown (same clock) to the bridge's receipt of the
  first /pilot/hand that carries the new input (the station publishes it, its own raw
  subscription receives it over DDS and stamps the log time), p50/p95/max over ``--keys`` presses;
* the station process's CPU (utime + stime of /proc/<pid>/stat) as a share of one core over the
  measuring window;
* with ``--spread S``: the real-time fdm's step-period spread (from its send times of /fdm/state
  in the bag, bench_graph.pacing) for the scripted mission's first S simulated seconds at 100 Hz,
  without and with the station (``--live``, a Foxglove client on every topic), runs alternated.

    source scripts/env.sh && python bench/bench_station.py [--seconds 30] [--keys 40] [--spread 40 --pairs 2]
"""

from __future__ import annotations

import argparse
import asyncio
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test" / "support"))
from station_graph import FoxgloveTestClient, StationGraph, station_params  # noqa: E402

sys.path.insert(0, str(ROOT / "bench"))


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else float("nan")


async def measure(graph: StationGraph, seconds: float, keys: int) -> dict:
    import re

    from playwright.async_api import async_playwright

    pid = int(re.search(r"station \(pid (\d+)\)", graph.out.read_text()).group(1))
    client = await FoxgloveTestClient.connect(graph.ws_url)
    topics = [t for t in client.channels if not t.startswith("/station/")]
    await client.subscribe(*topics)
    hands = []  # (log_ns, position x)
    from mcap_ros2._dynamic import generate_dynamic

    ch = client.channels["/pilot/hand"]
    decode = generate_dynamic(ch["schemaName"], ch["schema"])[ch["schemaName"]]
    n_msgs = 0

    async def pump():
        nonlocal n_msgs
        while True:
            got = await client.recv(30.0)
            if got:
                n_msgs += 1
                if got[0] == "/pilot/hand":
                    hands.append((got[1], decode(got[2]).position[0]))

    task = asyncio.create_task(pump())
    async with async_playwright() as p:
        browser = await p.chromium.launch(
            executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox"]
        )
        page = await browser.new_page(viewport={"width": 1140, "height": 760})
        await page.goto(graph.page_url)
        await page.click("#pfd")
        await page.wait_for_function("window.pfd.drawn.seq !== undefined", timeout=60000)
        await page.evaluate("window.pfd.lat = []; window.pfd.frames = 0; window.pfd.keyTimes = []")
        n0 = await page.evaluate("window.pfd.frames")
        t0, cpu0, msgs0 = time.monotonic(), _cpu_s(pid), n_msgs
        drawn0 = await page.evaluate("window.pfd.drawn.seq")
        key_lat = []
        gap = seconds / max(1, keys)
        for _ in range(keys):
            await page.keyboard.down("w")
            t_key = (await page.evaluate("window.pfd.keyTimes[window.pfd.keyTimes.length - 1]")) * 1e6
            while not any(ns >= t_key and abs(x - 0.6) < 1e-9 for ns, x in hands[-50:]):
                await asyncio.sleep(0.002)
            key_lat.append((min(ns for ns, x in hands if ns >= t_key and abs(x - 0.6) < 1e-9) - t_key) / 1e6)
            await asyncio.sleep(gap / 2)
            await page.keyboard.up("w")
            await asyncio.sleep(gap / 2)
        wall = time.monotonic() - t0
        cpu = _cpu_s(pid) - cpu0
        lat = await page.evaluate("window.pfd.lat")
        frames = await page.evaluate("window.pfd.frames") - n0
        drawn1 = await page.evaluate("window.pfd.drawn.seq")
        await browser.close()
    task.cancel()
    await client.close()
    return {
        "wall_s": wall,
        "pfd_ms": lat,
        "frames_hz": frames / wall,
        "key_ms": key_lat,
        "cpu_share": cpu / wall,
        "ws_msgs_hz": (n_msgs - msgs0) / wall,
        "states": drawn1 - drawn0,
    }


def spread_run(tmp: Path, live: bool, sim_s: float) -> dict:
    """One real-time scripted run (recorder on) with or without the station and a client on every
    topic; the fdm's pacing from the bag."""
    import subprocess

    from bench_graph import pacing
    from waiting import wait_text

    params, ws_port, _ = station_params(tmp, ROOT / "params")
    out = tmp / "launch.out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tiltwing_tools.cli",
            "launch",
            "--mode",
            "realtime",
            "--rate-hz",
            "100",
            "--duration",
            f"{sim_s:g}",
            "--params-dir",
            str(params),
            "--out",
            str(tmp / "run"),
            *(["--live"] if live else []),
        ],
        stdout=open(out, "wb"),
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
    )
    if live:
        wait_text(lambda: out.read_text(errors="replace"), r"graph up after", proc, 120.0)

        async def watch():
            c = await FoxgloveTestClient.connect(f"ws://127.0.0.1:{ws_port}")
            await c.subscribe(*[t for t in c.channels])
            while proc.poll() is None:
                try:
                    await c.recv(1.0)
                except TimeoutError:
                    pass
            await c.close()

        try:
            asyncio.run(watch())
        except Exception:  # noqa: BLE001 - the server going away at the end of the run
            pass
    if proc.wait(timeout=3600) != 0:
        raise RuntimeError(f"launch failed: {out.read_text()[-2000:]}")
    return pacing(tmp / "run" / "bag" / "bag_0.mcap")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--keys", type=int, default=40)
    ap.add_argument(
        "--spread",
        type=float,
        default=0.0,
        metavar="S",
        help="also the fdm's period spread without and with the station over S simulated s",
    )
    ap.add_argument("--pairs", type=int, default=2, help="alternated runs without/with the station")
    args = ap.parse_args()
    if args.spread:
        rows = {False: [], True: []}
        for _ in range(args.pairs):
            for live in (False, True):
                with tempfile.TemporaryDirectory() as tmp:
                    rows[live].append(spread_run(Path(tmp), live, args.spread))
        for live in (False, True):
            for r in rows[live]:
                print(
                    f"fdm period {'with' if live else 'without'} station: std {r['period_std_ms']:.2f} ms, "
                    f"p99 {r['period_p99_ms']:.2f} ms, max {r['period_max_ms']:.1f} ms over {r['span_s']:.0f} s"
                )
    with tempfile.TemporaryDirectory() as tmp:
        graph = StationGraph(Path(tmp), ROOT / "params")
        try:
            r = asyncio.run(measure(graph, args.seconds, args.keys))
        finally:
            graph.stop()
    print(f"window {r['wall_s']:.1f} s wall; Foxglove client received {r['ws_msgs_hz']:.0f} msg/s (every topic)")
    print(
        f"state to PFD on screen: p50 {_pct(r['pfd_ms'], 0.5):.1f} ms, p95 {_pct(r['pfd_ms'], 0.95):.1f} ms, "
        f"max {max(r['pfd_ms']):.1f} ms over {len(r['pfd_ms'])} frames; {r['frames_hz']:.1f} frames/s drawn"
    )
    print(
        f"key press to /pilot/hand: p50 {_pct(r['key_ms'], 0.5):.1f} ms, p95 {_pct(r['key_ms'], 0.95):.1f} ms, "
        f"max {max(r['key_ms']):.1f} ms over {len(r['key_ms'])} presses"
    )
    print(f"station process CPU: {100 * r['cpu_share']:.1f} % of one core")
    return 0


if __name__ == "__main__":
    sys.exit(main())
