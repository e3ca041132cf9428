"""Cost of the lockstep chain's message conversions, this tree next to another revision in one run.

Microseconds per call of what the nodes do with each serialized message of the chain:
/fdm/state bytes -> AircraftOutputs (every node taking the state), AircraftOutputs -> /fdm/state
bytes (the fdm), ActuatorCommand bytes <-> u (fdm and controller), and, for reference, rclpy's
deserialisation plus the message-object conversion of the same state. With ``--baseline REV``
the same calls of that git revision (its src/ unpacked to a temporary directory) run in a second
process; the two take turns batch by batch, so both see the same load, and print side by side.

    source scripts/env.sh && python bench/bench_state_cdr.py [--baseline main] [--batches 100]

Run by hand, not in a loop: the machine is shared. The best batch is reported (on a shared
machine the other processes only ever add time).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tiltwing_common", "tiltwing_fdm", "tiltwing_fcs", "force_feedback", "pilot_interface", "tiltwing_tools")
ROWS = (
    "state bytes -> AircraftOutputs",
    "AircraftOutputs -> state bytes",
    "actuator bytes -> u",
    "u -> actuator bytes",
    "rclpy state -> message -> AircraftOutputs",
)


def _functions():
    """The conversion functions of the tree on the path (a revision older than tiltwing_common.
    state_convert has them in the fdm package)."""
    try:
        from tiltwing_common import state_convert as c
        from tiltwing_common.aircraft_state import AircraftOutputs
    except ImportError:
        from tiltwing_fdm import convert as c
        from tiltwing_fdm.outputs import AircraftOutputs
    return c, AircraftOutputs


def _per_call_us(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def worker(n: int) -> None:
    """Serve timed batches: for each row number read from stdin, microseconds per call of n calls
    of that row, one line each."""
    import numpy as np
    from rclpy.serialization import deserialize_message

    from tiltwing_msgs.msg import AircraftState

    c, AircraftOutputs = _functions()
    rng = np.random.default_rng(1)
    o = AircraftOutputs(t_s=12.34, seq=123456)
    for name in ("r_n_m", "euler_rad", "v_b_mps", "omega_b_radps", "v_c_mps", "v_n_mps", "n_b"):
        setattr(o, name, rng.normal(size=3))
    o.actuators = rng.normal(size=15)
    state = c.outputs_to_state_cdr(o, 12, 340_000_000)  # frame ids as the fdm publishes them
    u = rng.normal(size=15)
    act = c.u_to_actuator_cdr(u, 12, 340_000_000, 123456)
    calls = [
        lambda: c.state_cdr_to_outputs(state),
        lambda: c.outputs_to_state_cdr(o, 12, 340_000_000),
        lambda: c.actuator_cdr_to_u(act),
        lambda: c.u_to_actuator_cdr(u, 12, 340_000_000, 123456),
        lambda: c.state_msg_to_outputs(deserialize_message(state, AircraftState)),
    ]
    for fn in calls:
        fn()
    print("ready", flush=True)
    for line in sys.stdin:
        print(_per_call_us(calls[int(line)], n), flush=True)


class _Worker:
    """A worker process of one tree (its package directories first on the path)."""

    def __init__(self, src_dirs: list[Path], n: int):
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(d) for d in src_dirs] + [env.get("PYTHONPATH", "")])
        self.proc = subprocess.Popen(
            [sys.executable, __file__, "--worker", "--calls", str(n)],
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        if self.proc.stdout.readline().strip() != "ready":
            raise RuntimeError("bench worker did not start")

    def batch(self, row: int) -> float:
        self.proc.stdin.write(f"{row}\n")
        self.proc.stdin.flush()
        return float(self.proc.stdout.readline())

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def _unpack(rev: str, into: Path) -> list[Path]:
    """src/ of git revision rev under into; the package directories to put first on the path."""
    archive = into / "src.tar"
    with open(archive, "wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return [into / "src" / p for p in PACKAGES if (into / "src" / p).is_dir()]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", metavar="REV", help="git revision to measure side by side (e.g. main)")
    ap.add_argument("--batches", type=int, default=100, help="timed batches per row and tree (best reported)")
    ap.add_argument("--calls", type=int, default=1000, help="calls per timed batch")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.calls)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        trees = [("this tree", [ROOT / "src" / p for p in PACKAGES])]
        if args.baseline:
            trees.insert(0, (args.baseline, _unpack(args.baseline, Path(tmp))))
        workers = [_Worker(dirs, args.calls) for _, dirs in trees]
        best = [[float("inf")] * len(ROWS) for _ in trees]
        try:
            for _ in range(args.batches):  # batch by batch, tree after tree: the same load for both
                for row in range(len(ROWS)):
                    for k, w in enumerate(workers):
                        best[k][row] = min(best[k][row], w.batch(row))
        finally:
            for w in workers:
                w.close()
    width = max(map(len, ROWS))
    head = "".join(f"  {name:>10}" for name, _ in trees)
    print(f"{'us per call':{width}}{head}" + ("  ratio" if len(trees) == 2 else ""))
    for row, name in enumerate(ROWS):
        cells = "".join(f"  {b[row]:10.2f}" for b in best)
        print(f"{name:{width}}{cells}" + (f"  {best[1][row] / best[0][row]:5.2f}" if len(trees) == 2 else ""))
    print(
        f"(best of {args.batches} batches of {args.calls} calls per row and tree, the trees alternating batch by "
        "batch; the rclpy row is the same code in both trees)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
