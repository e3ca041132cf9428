"""Real-time factor of the whole piloted graph, measured side by side in one run.

Rows: the in-process chain (tiltwing_tools.sim_chain, no DDS), the messaging floor of a lockstep
step (bench/dds_ring.py: 4 processes relaying one message, no work), the no-work graph
(bench/dds_graph_floor.py: every process, topic and delivery of the graph, raw bytes, no work; the
ceiling of the multi-process graph on this machine), the multi-process lockstep graph
(tiltwing launch, recorder on) at 100 Hz, the same graph in one process (--single-process) and
with every node on rclpy's SingleThreadedExecutor (TILTWING_EXECUTOR=single, the old default), and the graph in real-time mode at 200 Hz with its
sim-time lag behind wall time (from the fdm's send times of /fdm/state) and step-period spread next to a plain Python 200 Hz
sleep loop measured in the same run, for the multi-process and the single-process graph. The machine
stalls now and then, so judge the spread against that loop, measured twice: alone (an idle
machine's jitter) and as its own process alongside the real-time multi-process graph, over the same
span (the jitter any 200 Hz process sees on this machine while the graph's other processes run). In real-time mode it also measures stick-to-actuator latency: wall time from each /pilot/stick message's arrival
in this process to the next /fcs/actuator_command's arrival (both received here).

    source scripts/env.sh && python bench/bench_graph.py [--sim-seconds 30] [--realtime-seconds 60]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MISSION = ROOT / "params" / "missions" / "paper_mission.yaml"


def in_process(sim_s: float) -> float:
    from pilot_interface.mission_script import ScriptedPilot, load_mission
    from tiltwing_tools.sim_chain import fly

    t0 = time.perf_counter()
    traj = fly(ScriptedPilot(load_mission(MISSION)), sim_s)
    return float(traj["t"][-1]) / (time.perf_counter() - t0)


def launch(mode: str, rate_hz: float, sim_s: float, out: Path, *extra: str, executor: str | None = None) -> Path:
    """Run ``tiltwing launch`` (recorder on); ``executor`` sets TILTWING_EXECUTOR for its nodes."""
    cmd = [
        sys.executable,
        "-m",
        "tiltwing_tools.cli",
        "launch",
        "--mode",
        mode,
        "--rate-hz",
        f"{rate_hz:g}",
        "--duration",
        f"{sim_s:g}",
        "--out",
        str(out),
        "--quiet",
        *extra,
    ]
    env = dict(os.environ)
    if executor:
        env["TILTWING_EXECUTOR"] = executor
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, timeout=3600, env=env)
    return out / "bag" / "bag_0.mcap"  # the MCAP file of the run's bag folder


def state_times(bag: Path, when: str = "log") -> tuple[np.ndarray, np.ndarray]:
    """(sim stamp, wall time) of every /fdm/state in a bag, s: the recorder's receive time
    (when='log') or the fdm's send time (when='publish', the DDS source timestamp)."""
    from mcap_ros2.reader import read_ros2_messages

    rows = [
        (
            m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec,
            (m.log_time_ns if when == "log" else m.publish_time_ns) * 1e-9,
        )
        for m in read_ros2_messages(str(bag), topics=["/fdm/state"])
    ]
    a = np.array(sorted(set(rows)))
    return a[:, 0], a[:, 1]


def graph_rtf(bag: Path) -> float:
    """Simulated over wall seconds of a run, by the fdm's send times of /fdm/state: a lockstep
    bag's log times are simulation time (recorder --use-sim-time), so they cannot serve."""
    sim, wall = state_times(bag, "publish")
    moving = sim > 0.0
    return float((sim[moving][-1] - sim[moving][0]) / (wall[moving][-1] - wall[moving][0]))


def pacing(bag: Path) -> dict:
    """Sim time against the wall time at which the fdm sent each state (its pacing, without the
    recorder's own delays): mean and max lag behind wall time, step-period spread."""
    sim, wall = state_times(bag, "publish")
    sim, wall = sim[sim > 0.0], wall[sim > 0.0]
    lag = (wall - wall[0]) - (sim - sim[0])
    period = np.diff(wall)
    return {
        "span_s": float(sim[-1] - sim[0]),
        "lag_mean_ms": 1e3 * float(np.mean(lag - lag.min())),
        "lag_max_ms": 1e3 * float(np.ptp(lag)),
        "period_std_ms": 1e3 * float(np.std(period)),
        "period_p99_ms": 1e3 * float(np.percentile(period, 99)),
        "period_max_ms": 1e3 * float(period.max()),
    }


def sleep_loop(rate_hz: float, seconds: float) -> dict:
    dt, t_next, stamps = 1.0 / rate_hz, time.monotonic(), []
    end = t_next + seconds
    while t_next < end:
        t_next += dt
        time.sleep(max(0.0, t_next - time.monotonic()))
        stamps.append(time.monotonic())
    period = np.diff(stamps)
    return {
        "period_std_ms": 1e3 * float(np.std(period)),
        "period_p99_ms": 1e3 * float(np.percentile(period, 99)),
        "period_max_ms": 1e3 * float(period.max()),
    }


def sleep_loop_alongside(rate_hz: float, seconds: float, delay_s: float) -> subprocess.Popen:
    """Start :func:`sleep_loop` in a process of its own, after delay_s, for seconds; its result
    (a dict) comes back with :func:`sleep_loop_result`."""
    return subprocess.Popen(
        [sys.executable, __file__, "--sleep-loop", f"{rate_hz:g}", f"{seconds:g}", f"{delay_s:g}"],
        stdout=subprocess.PIPE,
        text=True,
    )


def sleep_loop_result(proc: subprocess.Popen) -> dict:
    import json

    out, _ = proc.communicate(timeout=3600)
    if proc.returncode != 0:
        raise RuntimeError(f"sleep loop process failed with status {proc.returncode}")
    return json.loads(out)


def stick_to_actuator_latency(bag: Path, when: str = "log") -> tuple[float, float]:
    """Median and p99 (ms) of the wall time from a stick message to the next actuator command, by
    the recorder's receive times (when='log') or by the senders' times (when='publish', the DDS
    source timestamps: the figure itself when the recorder, niced, lags behind and takes
    messages in batches)."""
    from mcap_ros2.reader import read_ros2_messages

    stick, act = [], []
    for m in read_ros2_messages(str(bag), topics=["/pilot/stick", "/fcs/actuator_command"]):
        ns = m.log_time_ns if when == "log" else m.publish_time_ns
        (stick if m.channel.topic == "/pilot/stick" else act).append(ns * 1e-9)
    stick, act = np.array(stick), np.sort(np.array(act))
    k = np.searchsorted(act, stick)
    ok = k < act.size
    lat = act[k[ok]] - stick[ok]
    return 1e3 * float(np.median(lat)), 1e3 * float(np.percentile(lat, 99))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sim-seconds", type=float, default=30.0, help="simulated seconds per lockstep row")
    p.add_argument("--realtime-seconds", type=float, default=60.0, help="wall seconds of the real-time row")
    p.add_argument(
        "--skip-single-threaded",
        action="store_true",
        help="leave out the lockstep row with every node on the SingleThreadedExecutor",
    )
    p.add_argument(
        "--sleep-loop", nargs=3, type=float, metavar=("RATE_HZ", "SECONDS", "DELAY_S"), help=argparse.SUPPRESS
    )  # internal: the sleep loop alongside the graph
    opts = p.parse_args()
    if opts.sleep_loop:
        import json

        rate_hz, seconds, delay_s = opts.sleep_loop
        time.sleep(delay_s)
        print(json.dumps(sleep_loop(rate_hz, seconds)))
        return 0
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    tmp = Path(tempfile.mkdtemp(prefix="bench_graph_"))
    print(f"machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; output in {tmp}")
    from dds_graph_floor import ROLES, floor
    from dds_ring import ring_round_us

    ring_wall_us, _ = ring_round_us(4)
    floor_wall_us, floor_cpu_us, _ = floor(set(ROLES))
    rtf_in = in_process(opts.sim_seconds)
    rtf_graph = graph_rtf(launch("lockstep", 100.0, opts.sim_seconds, tmp / "lockstep"))
    rtf_single = graph_rtf(launch("lockstep", 100.0, opts.sim_seconds, tmp / "single", "--single-process"))
    rtf_ste = (
        None
        if opts.skip_single_threaded
        else graph_rtf(launch("lockstep", 100.0, opts.sim_seconds, tmp / "lockstep_ste", executor="single"))
    )
    # --keep-running: the graph goes on after the mission (about 231 s) for the whole duration
    # the sleep loop alongside starts once the graph is up (about 4 s) and ends before it stops
    beside = sleep_loop_alongside(200.0, max(5.0, opts.realtime_seconds - 15.0), 10.0)
    try:
        rt_bag = launch("realtime", 200.0, opts.realtime_seconds, tmp / "realtime", "--keep-running")
    except BaseException:
        beside.kill()  # the graph failed or Ctrl-C: the loop beside it has nothing to compare with
        raise
    rt = pacing(rt_bag)
    base_beside = sleep_loop_result(beside)
    rt1_bag = launch(
        "realtime", 200.0, opts.realtime_seconds, tmp / "realtime_single", "--single-process", "--keep-running"
    )
    rt1 = pacing(rt1_bag)
    lat1_med, lat1_p99 = stick_to_actuator_latency(rt1_bag)
    base = sleep_loop(200.0, min(opts.realtime_seconds, 30.0))
    lat_med, lat_p99 = stick_to_actuator_latency(rt_bag)
    print("\n| row | real-time factor | ratio to in-process |")
    print("|---|---|---|")
    print(f"| in-process chain, 100 Hz | {rtf_in:.1f}x | 1.00 |")
    print(
        f"| messaging floor: 4-process relay ring, no work ({ring_wall_us:.0f} us per round; "
        f"bench/dds_ring.py), as a 4-hop lockstep step at 100 Hz | {1e6 / (100.0 * ring_wall_us):.1f}x | "
        f"{1e6 / (100.0 * ring_wall_us) / rtf_in:.2f} |"
    )
    print(
        f"| no-work graph: its 7 processes and every delivery, raw bytes ({floor_wall_us:.0f} us and "
        f"{floor_cpu_us:.0f} us of CPU per step; bench/dds_graph_floor.py) | {1e6 / (100.0 * floor_wall_us):.1f}x | "
        f"{1e6 / (100.0 * floor_wall_us) / rtf_in:.2f} |"
    )
    print(f"| multi-process lockstep graph, 100 Hz, recording | {rtf_graph:.1f}x | {rtf_graph / rtf_in:.2f} |")
    print(
        f"| single-process lockstep graph (one EventsExecutor), 100 Hz, recording | {rtf_single:.1f}x | "
        f"{rtf_single / rtf_in:.2f} |"
    )
    if rtf_ste is not None:
        print(
            f"| multi-process lockstep graph, SingleThreadedExecutor everywhere | {rtf_ste:.1f}x | "
            f"{rtf_ste / rtf_in:.2f} |"
        )
    print(
        f"\nreal-time mode at 200 Hz for {rt['span_s']:.0f} s: sim time behind wall time by "
        f"{rt['lag_mean_ms']:.1f} ms on average, at most {rt['lag_max_ms']:.1f} ms"
    )
    print("\n| 200 Hz loop | period std (ms) | p99 (ms) | max (ms) |")
    print("|---|---|---|---|")
    print(
        f"| fdm real-time steps (graph) | {rt['period_std_ms']:.2f} | {rt['period_p99_ms']:.2f} | {rt['period_max_ms']:.1f} |"
    )
    for name, b in (
        ("plain Python sleep loop, alone", base),
        ("plain Python sleep loop, alongside the graph", base_beside),
    ):
        print(f"| {name} | {b['period_std_ms']:.2f} | {b['period_p99_ms']:.2f} | {b['period_max_ms']:.1f} |")
    for name, b in (("ratio graph / sleep loop alone", base), ("ratio graph / sleep loop alongside", base_beside)):
        print(
            f"| {name} | {rt['period_std_ms'] / b['period_std_ms']:.2f} | "
            f"{rt['period_p99_ms'] / b['period_p99_ms']:.2f} | {rt['period_max_ms'] / b['period_max_ms']:.2f} |"
        )
    print(f"\nstick-to-actuator latency (real time, 200 Hz): median {lat_med:.2f} ms, p99 {lat_p99:.2f} ms")
    print(
        f"\n| real time, 200 Hz, {rt['span_s']:.0f} s / {rt1['span_s']:.0f} s | lag mean (ms) | lag max (ms) | period std (ms) | "
        "p99 (ms) | max (ms) | stick-to-actuator median (ms) | p99 (ms) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, r, med, p99 in (
        ("multi-process graph", rt, lat_med, lat_p99),
        ("single-process graph", rt1, lat1_med, lat1_p99),
    ):
        print(
            f"| {name} | {r['lag_mean_ms']:.1f} | {r['lag_max_ms']:.1f} | {r['period_std_ms']:.2f} | "
            f"{r['period_p99_ms']:.2f} | {r['period_max_ms']:.1f} | {med:.2f} | {p99:.2f} |"
        )
    for name, b in (
        ("plain Python sleep loop, alone", base),
        ("plain Python sleep loop, alongside the multi-process graph", base_beside),
    ):
        print(f"| {name} | | | {b['period_std_ms']:.2f} | {b['period_p99_ms']:.2f} | {b['period_max_ms']:.1f} | | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
