"""Recorder throughput and CPU share, measured side by side in one run.

For a few graph rates (topics x Hz of tiltwing_msgs/AircraftState from a paced publisher in its
own process) this runs (a) the recorder executable and (b) a bare raw subscriber that only counts
(the cost of receiving in rclpy at all), each in its own process, and reports messages published
and recorded, loss, the process's CPU share of one core over the publishing window, CPU time per
message, bag bytes per message, and the recorder/bare CPU ratio.

    source scripts/env.sh && python bench/bench_recorder.py [--seconds 5]

Uses its own ROS_DOMAIN_ID (default 77) and keeps DDS on localhost.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = [(3, 200), (5, 200), (5, 600), (10, 400)]  # (topics, Hz per topic)
TICK = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def publisher(n_topics: int, rate: float, seconds: float) -> None:
    """Paced publisher: waits for a subscriber on every topic, then sends rate Hz per topic."""
    import rclpy
    from rclpy.qos import QoSProfile

    from tiltwing_msgs.msg import AircraftState

    rclpy.init()
    node = rclpy.create_node("bench_publisher")
    pubs = [node.create_publisher(AircraftState, f"/bench/t{i}", QoSProfile(depth=1000)) for i in range(n_topics)]
    end = time.monotonic() + 30
    while any(p.get_subscription_count() == 0 for p in pubs) and time.monotonic() < end:
        time.sleep(0.05)
    print("START", flush=True)
    msg = AircraftState()
    n = int(rate * seconds)
    t0 = time.monotonic()
    for k in range(n):
        d = t0 + k / rate - time.monotonic()
        if d > 0:
            time.sleep(d)
        msg.seq = k
        for p in pubs:
            p.publish(msg)
    print(f"DONE {n * n_topics}", flush=True)
    time.sleep(1.0)
    rclpy.shutdown()


def sink(n_topics: int) -> None:
    """Bare raw subscriber: counts messages, prints the count on SIGINT."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.qos import QoSProfile

    from tiltwing_msgs.msg import AircraftState

    rclpy.init()
    node = rclpy.create_node("bench_sink")
    count = [0]

    def cb(_data, _info):
        count[0] += 1

    for i in range(n_topics):
        node.create_subscription(AircraftState, f"/bench/t{i}", cb, QoSProfile(depth=1000), raw=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    print(f"COUNT {count[0]}", flush=True)


def run_case(kind: str, n_topics: int, rate: float, seconds: float, tmp: Path) -> dict:
    bag = tmp / f"{kind}-{n_topics}x{rate:g}.mcap"
    if kind == "recorder":
        cmd = [str(ROOT / "install/tiltwing_tools/lib/tiltwing_tools/recorder"), "-o", str(bag), "/bench/*"]
    else:
        cmd = [sys.executable, __file__, "--sink", str(n_topics)]
    sub = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    pub = subprocess.Popen(
        [sys.executable, __file__, "--publisher", str(n_topics), str(rate), str(seconds)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert pub.stdout.readline().strip() == "START"
    c0, w0 = cpu_seconds(sub.pid), time.monotonic()
    done = pub.stdout.readline().split()
    time.sleep(0.5)  # let the last messages arrive
    c1, w1 = cpu_seconds(sub.pid), time.monotonic()
    pub.wait()
    os.killpg(sub.pid, signal.SIGINT)
    out, _ = sub.communicate(timeout=30)
    sent = int(done[1])
    if kind == "recorder":
        from tiltwing_tools.bag_info import read_summary

        s = read_summary(bag, with_metadata=False)
        got = sum(t.count for t in s.topics if t.topic.startswith("/bench/"))
        size = s.size_bytes
    else:
        got = int(out.split("COUNT")[-1].split()[0])
        size = 0
    return {"sent": sent, "got": got, "cpu": (c1 - c0) / (w1 - w0), "cpu_s": c1 - c0, "bytes": size}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--publisher", nargs=3)
    ap.add_argument("--sink", type=int)
    a = ap.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    if a.publisher:
        return publisher(int(a.publisher[0]), float(a.publisher[1]), float(a.publisher[2]))
    if a.sink:
        return sink(a.sink)
    os.environ.setdefault("ROS_DOMAIN_ID", "77")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n, hz in CASES:
            rec = run_case("recorder", n, hz, a.seconds, Path(tmp))
            bare = run_case("bare", n, hz, a.seconds, Path(tmp))
            rows.append((n, hz, rec, bare))
    print(f"\nrecorder vs bare raw subscriber, AircraftState, {a.seconds:g} s per case, {os.cpu_count()} cores\n")
    print(
        "| topics x Hz | msg/s | recorded/sent | loss | recorder CPU | bare CPU | "
        "recorder us/msg | bare us/msg | CPU ratio rec/bare | bag B/msg |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, hz, rec, bare in rows:
        us = lambda r: 1e6 * r["cpu_s"] / max(1, r["got"])  # noqa: E731
        print(
            f"| {n} x {hz} | {n * hz} | {rec['got']}/{rec['sent']} | "
            f"{rec['sent'] - rec['got']} (bare {bare['sent'] - bare['got']}) | "
            f"{100 * rec['cpu']:.1f} % | {100 * bare['cpu']:.1f} % | {us(rec):.0f} | {us(bare):.0f} | "
            f"{rec['cpu'] / max(bare['cpu'], 1e-9):.2f} | {rec['bytes'] / max(1, rec['got']):.0f} |"
        )


if __name__ == "__main__":
    main()
