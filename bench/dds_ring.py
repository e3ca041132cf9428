"""The messaging floor of a lockstep chain: a ring of processes that relay one message, no work.

Process i subscribes /ring_i and republishes each message unchanged (raw bytes, no decoding) on
/ring_{i+1 mod N}, on the EventsExecutor with the graph's QoS (reliable, publisher depth 1000,
subscriber depth 10), the message an AircraftState. Process 0 times ``--rounds`` trips around the
ring. A lockstep step of the tiltwing graph is such a trip with work added (fdm -> active_stick ->
command_filter -> controller -> fdm: 4 hops), so 1 / (rate x round time) bounds its real-time
factor from above on this machine.

    source scripts/env.sh && python bench/dds_ring.py [--procs 4] [--rounds 2000]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time


def relay(n: int, idx: int, rounds: int) -> None:
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message

    from tiltwing_common.ros import publisher_qos
    from tiltwing_msgs.msg import AircraftState

    rclpy.init()
    node = rclpy.create_node(f"ring_{idx}")
    pub = node.create_publisher(AircraftState, f"/ring_{(idx + 1) % n}", publisher_qos())
    done = []
    state = {"n": 0}

    def on_msg(data: bytes) -> None:
        if idx == 0:
            state["n"] += 1
            if state["n"] == 100:  # after a warm-up of 100 rounds
                state["t0"], state["c0"] = time.perf_counter(), time.process_time()
            if state["n"] == 100 + rounds:
                wall = time.perf_counter() - state["t0"]
                cpu = time.process_time() - state["c0"]
                print(f"{wall / rounds * 1e6:.1f} {cpu / rounds * 1e6:.1f}", flush=True)
                done.append(1)
                return
        pub.publish(data)

    node.create_subscription(
        AircraftState, f"/ring_{idx}", on_msg, QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE), raw=True
    )
    ex = EventsExecutor()
    ex.add_node(node)
    if idx == 0:
        end = time.monotonic() + 30.0
        while (
            pub.get_subscription_count() < 1 or node.count_publishers(f"/ring_{idx}") < 1
        ) and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        time.sleep(0.5)
        pub.publish(serialize_message(AircraftState()))
    while not done and rclpy.ok():
        ex.spin_once(timeout_sec=0.1)
    os._exit(0)


def ring_round_us(procs: int = 4, rounds: int = 2000) -> tuple[float, float]:
    """(wall us per round, CPU us of process 0 per round) of a ring of ``procs`` processes."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    me = [sys.executable, os.path.abspath(__file__), "--procs", str(procs), "--rounds", str(rounds)]
    others = [
        subprocess.Popen(me + ["--index", str(i)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for i in range(1, procs)
    ]
    try:
        out = subprocess.run(me + ["--index", "0"], capture_output=True, text=True, timeout=300).stdout.split()
    finally:
        for p in others:
            p.kill()
            p.wait()
    if len(out) != 2:
        raise RuntimeError("the ring did not complete (is the workspace sourced?)")
    return float(out[0]), float(out[1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--procs", type=int, default=4, help="processes (hops) in the ring")
    ap.add_argument("--rounds", type=int, default=2000, help="timed trips around the ring")
    ap.add_argument("--index", type=int, default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.index is not None:
        relay(a.procs, a.index, a.rounds)
        return 0
    wall, cpu = ring_round_us(a.procs, a.rounds)
    print(
        f"{a.procs}-process ring: {wall:.0f} us per round ({wall / a.procs:.0f} us per hop), process 0 "
        f"CPU {cpu:.0f} us per round; a {a.procs}-hop lockstep chain at 100 Hz: at most "
        f"{1e6 / (100.0 * wall):.1f}x real time"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
