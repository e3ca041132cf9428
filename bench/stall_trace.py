"""Why the real-time fdm misses its tick: a traced run with the signals beside every late tick.

Runs ``tiltwing launch --mode realtime`` (recorder on, ``--keep-running``) with
``$TILTWING_STEP_TRACE`` set, so the fdm writes its per-tick trace (tiltwing_common.steptrace:
wall time, thread and process CPU time, run-queue wait, page faults, context switches, and every
garbage collection with its generation), and beside it a 200 Hz sleep loop in its own process,
traced the same way. ``--live`` adds the station (Foxglove bridge and PFD), a Foxglove client
subscribed to every topic and the PFD page in headless chromium. /proc/loadavg is sampled every
second.

Prints, for the fdm and for the sleep loop: every gap between tick entries of at least
``--gap-ms`` with what grew over it and the cause it points to (steptrace.explain_gaps: 'gc', 'cpu',
'runqueue', 'off-cpu'), the collections by generation (count, median and max duration), and the
fdm's step-period spread from the bag next to the sleep loop's.

    source scripts/env.sh && python bench/stall_trace.py --seconds 300 [--live] [--out DIR]

Extra environment for the graph's nodes (a gc setting to compare, say) passes through as usual.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test" / "support"))
sys.path.insert(0, str(ROOT / "bench"))


def traced_sleep_loop(rate_hz: float, seconds: float, out_dir: str) -> None:
    """A plain time.sleep loop at rate_hz, traced with StepTrace('sleep_loop')."""
    from tiltwing_common.steptrace import StepTrace

    trace = StepTrace("sleep_loop", capacity=int(rate_hz * seconds) + 1000)
    dt, t_next = 1.0 / rate_hz, time.monotonic()
    end = t_next + seconds
    while t_next < end:
        t_next += dt
        time.sleep(max(0.0, t_next - time.monotonic()))
        trace.tick()
        trace.done(1)
    trace.save(out_dir)


def load_sampler(stop: threading.Event, rows: list) -> None:
    while not stop.wait(1.0):
        rows.append((time.monotonic(), *map(float, Path("/proc/loadavg").read_text().split()[:3])))


def gap_table(name: str, npz: Path, min_gap_s: float) -> list[dict]:
    from tiltwing_common.steptrace import explain_gaps

    d = np.load(npz)
    gaps = explain_gaps(d["ticks"], d["gcs"], min_gap_s)
    t0 = d["ticks"][0, 0] if len(d["ticks"]) else 0.0
    print(f"\n{name}: {len(d['ticks'])} ticks, gc threshold {tuple(d['gc_threshold'])}, frozen {int(d['gc_frozen'])}")
    g = d["gcs"]
    for gen in (0, 1, 2):
        dur = 1e3 * (g[g[:, 2] == gen, 1] - g[g[:, 2] == gen, 0])
        if dur.size:
            print(
                f"  gen-{gen} collections: {dur.size}, median {np.median(dur):.2f} ms, max {dur.max():.1f} ms, "
                f"{np.sum(dur):.0f} ms in all"
            )
    print(f"  gaps >= {1e3 * min_gap_s:.0f} ms: {len(gaps)}")
    if gaps:
        print(
            "  | at (s) | gap (ms) | thread CPU (ms) | process CPU (ms) | run-queue wait (ms) | gc (ms, gen) "
            "| major faults | invol. switches | callback (ms) | cause |"
        )
        print("  |---|---|---|---|---|---|---|---|---|---|")
        for r in gaps:
            print(
                f"  | {r['t_s'] - t0:.1f} | {1e3 * r['gap_s']:.1f} | {1e3 * r['thread_cpu_s']:.1f} | "
                f"{1e3 * r['process_cpu_s']:.1f} | {1e3 * r['runq_s']:.1f} | "
                f"{1e3 * r['gc_s']:.1f} ({r['gc_generation']}) | {r['majflt']} | {r['nivcsw']} | "
                f"{1e3 * r['callback_s']:.1f} | {r['cause']} |"
            )
    return gaps


def watch_live(ws_port: int, http_port: int, proc: subprocess.Popen) -> None:
    """A Foxglove client on every topic and the PFD page in headless chromium until proc ends."""
    from station_graph import FoxgloveTestClient

    async def run():
        from playwright.async_api import async_playwright

        c = await FoxgloveTestClient.connect(f"ws://127.0.0.1:{ws_port}")
        await c.subscribe(*list(c.channels))
        async with async_playwright() as p:
            browser = await p.chromium.launch(
                executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox"]
            )
            page = await browser.new_page(viewport={"width": 1140, "height": 760})
            await page.goto(f"http://127.0.0.1:{http_port}/")
            n = 0
            while proc.poll() is None:
                try:
                    if await c.recv(1.0):
                        n += 1
                except TimeoutError:
                    pass
                except Exception:  # noqa: BLE001 - the server going away at the end of the run
                    break
            frames = await page.evaluate("window.pfd ? window.pfd.frames : -1")
            await browser.close()
        print(f"live: Foxglove client received {n} messages; the PFD drew {frames} frames")

    try:
        asyncio.run(run())
    except Exception as exc:  # noqa: BLE001 - the server going away at the end of the run
        print(f"live watcher ended: {type(exc).__name__}: {exc}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=300.0, help="wall seconds of the real-time run")
    ap.add_argument("--rate-hz", type=float, default=200.0)
    ap.add_argument("--live", action="store_true", help="with the station, a Foxglove client and the PFD page")
    ap.add_argument("--gap-ms", type=float, default=40.0, help="list gaps between ticks of at least this")
    ap.add_argument(
        "--fdm-priority",
        type=int,
        default=None,
        metavar="P",
        help="the fdm's realtime_priority for this run (0: time-shared; default: params/aircraft.yaml)",
    )
    ap.add_argument(
        "--realtime-priority",
        type=int,
        default=None,
        metavar="P",
        help="tiltwing launch --realtime-priority P (the loop's SCHED_FIFO priority; 0: time-shared)",
    )
    ap.add_argument("--out", type=Path, default=None, help="run folder (default: a new temporary one)")
    ap.add_argument("--sleep-loop", nargs=3, metavar=("RATE_HZ", "SECONDS", "DIR"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.sleep_loop:
        traced_sleep_loop(float(args.sleep_loop[0]), float(args.sleep_loop[1]), args.sleep_loop[2])
        return 0
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    out = args.out or Path(tempfile.mkdtemp(prefix="stall_trace_"))
    out.mkdir(parents=True, exist_ok=True)
    trace_dir = out / "trace"
    from bench_graph import pacing, stick_to_actuator_latency
    from station_graph import station_params

    params, ws_port, http_port = station_params(out, ROOT / "params")
    if args.fdm_priority is not None:
        import yaml

        doc = yaml.safe_load((params / "aircraft.yaml").read_text())
        doc["fdm"]["ros__parameters"]["realtime_priority"] = args.fdm_priority
        (params / "aircraft.yaml").write_text(yaml.safe_dump(doc))
    env = dict(os.environ, TILTWING_STEP_TRACE=str(trace_dir))
    log = out / "launch.out"
    cmd = [sys.executable, "-m", "tiltwing_tools.cli", "launch", "--mode", "realtime"]
    cmd += ["--rate-hz", f"{args.rate_hz:g}", "--duration", f"{args.seconds:g}", "--keep-running"]
    if args.realtime_priority is not None:
        cmd += ["--realtime-priority", str(args.realtime_priority)]
    cmd += ["--params-dir", str(params), "--out", str(out / "run"), *(["--live"] if args.live else [])]
    print(f"output in {out}; machine: {os.cpu_count()} cores, load {os.getloadavg()}, niceness {os.nice(0)}")
    stop, loads = threading.Event(), []
    sampler = threading.Thread(target=load_sampler, args=(stop, loads), daemon=True)
    sampler.start()
    proc = subprocess.Popen(cmd, stdout=open(log, "wb"), stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env)
    from waiting import wait_text

    wait_text(lambda: log.read_text(errors="replace"), r"graph up after", proc, 180.0)
    loop_s = max(5.0, args.seconds - 15.0)
    beside = subprocess.Popen(
        [sys.executable, __file__, "--sleep-loop", f"{args.rate_hz:g}", f"{loop_s:g}", str(trace_dir)]
    )
    if args.live:
        watch_live(ws_port, http_port, proc)
    rc = proc.wait(timeout=args.seconds + 600)
    beside.wait(timeout=60)
    stop.set()
    if rc != 0:
        print(log.read_text(errors="replace")[-3000:])
        return 1
    la = np.array(loads)
    print(
        f"\n/proc/loadavg sampled each second over the run: 1-min mean {la[:, 1].mean():.2f}, "
        f"min {la[:, 1].min():.2f}, max {la[:, 1].max():.2f} (2 cores)"
    )
    bag = out / "run" / "bag" / "bag_0.mcap"
    rt = pacing(bag)
    lat_med, lat_p99 = stick_to_actuator_latency(bag, "publish")
    log_med, log_p99 = stick_to_actuator_latency(bag, "log")
    fdm_npz = next(trace_dir.glob("fdm-*.npz"))
    loop_npz = next(trace_dir.glob("sleep_loop-*.npz"))
    fdm_gaps = gap_table("fdm (main thread)", fdm_npz, args.gap_ms * 1e-3)
    loop_gaps = gap_table("sleep loop alongside", loop_npz, args.gap_ms * 1e-3)
    lt = np.load(loop_npz)["ticks"][:, 0]
    lp = np.diff(lt)
    print(f"\n| {args.rate_hz:g} Hz loop, {args.seconds:.0f} s | period std (ms) | p99 (ms) | max (ms) |")
    print("|---|---|---|---|")
    print(
        f"| fdm steps (send times in the bag) | {rt['period_std_ms']:.2f} | {rt['period_p99_ms']:.2f} "
        f"| {rt['period_max_ms']:.1f} |"
    )
    print(
        f"| sleep loop alongside | {1e3 * np.std(lp):.2f} | {1e3 * np.percentile(lp, 99):.2f} | {1e3 * lp.max():.1f} |"
    )
    print(f"ratio of maxima fdm / sleep loop: {rt['period_max_ms'] / (1e3 * lp.max()):.2f}")
    print(
        f"stick-to-actuator latency by send times: median {lat_med:.2f} ms, p99 {lat_p99:.2f} ms "
        f"(by the recorder's receive times: {log_med:.2f} / {log_p99:.2f} ms)"
    )
    summary = {
        "live": args.live,
        "seconds": args.seconds,
        "load_mean": float(la[:, 1].mean()),
        "load_max": float(la[:, 1].max()),
        "fdm": rt,
        "loop_max_ms": 1e3 * float(lp.max()),
        "loop_p99_ms": 1e3 * float(np.percentile(lp, 99)),
        "loop_std_ms": 1e3 * float(np.std(lp)),
        "lat_med_ms": lat_med,
        "lat_p99_ms": lat_p99,
        "fdm_gaps": fdm_gaps,
        "loop_gaps": loop_gaps,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
