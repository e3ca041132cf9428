"""Cost of the lockstep chain's message conversions, this tree next to another revision in one run.

Microseconds per call of what the nodes do with each serialized message of the chain:
/fdm/state bytes -> AircraftOutputs (every node taking the state), AircraftOutputs -> /fdm/state
bytes (the fdm), ActuatorCommand bytes <-> u (fdm and controller), and, for reference, rclpy's
deserialisation plus the message-object conversion of the same state. With ``--baseline REV``
the same calls of that git revision (its src/ unpacked to a temporary directory) are measured in
alternating rounds with this tree's, each in its own process, and printed side by side.

    source scripts/env.sh && python bench/bench_state_cdr.py [--baseline main] [--rounds 5]

Run by hand, not in a loop: the machine is shared. Medians over the rounds are reported.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tiltwing_common", "tiltwing_fdm", "tiltwing_fcs", "force_feedback", "pilot_interface",
            "tiltwing_tools")
ROWS = ("state bytes -> AircraftOutputs", "AircraftOutputs -> state bytes", "actuator bytes -> u",
        "u -> actuator bytes", "rclpy state -> message -> AircraftOutputs")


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


def worker(n: int) -> dict:
    """One round of every row, microseconds per call (best of three batches of n)."""
    import numpy as np
    from rclpy.serialization import deserialize_message
    from tiltwing_msgs.msg import AircraftState

    c, AircraftOutputs = _functions()
    rng = np.random.default_rng(1)
    o = AircraftOutputs(t_s=12.34, seq=123456)
    for name in ("r_n_m", "euler_rad", "v_b_mps", "omega_b_radps", "v_c_mps", "v_n_mps", "n_b"):
        setattr(o, name, rng.normal(size=3))
    o.actuators = rng.normal(size=15)
    state = c.outputs_to_state_cdr(o, 12, 340_000_000)      # frame ids as the fdm publishes them
    u = rng.normal(size=15)
    act = c.u_to_actuator_cdr(u, 12, 340_000_000, 123456)
    calls = {
        ROWS[0]: lambda: c.state_cdr_to_outputs(state),
        ROWS[1]: lambda: c.outputs_to_state_cdr(o, 12, 340_000_000),
        ROWS[2]: lambda: c.actuator_cdr_to_u(act),
        ROWS[3]: lambda: c.u_to_actuator_cdr(u, 12, 340_000_000, 123456),
        ROWS[4]: lambda: c.state_msg_to_outputs(deserialize_message(state, AircraftState)),
    }
    out = {}
    for row, fn in calls.items():
        fn()
        out[row] = min(_per_call_us(fn, n) for _ in range(3))
    return out


def _run(src_dirs: list[Path] | None, n: int) -> dict:
    env = dict(os.environ)
    if src_dirs:
        env["PYTHONPATH"] = os.pathsep.join([str(d) for d in src_dirs] + [env.get("PYTHONPATH", "")])
    r = subprocess.run([sys.executable, __file__, "--worker", "--calls", str(n)], env=env, check=True,
                       capture_output=True, text=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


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
    ap.add_argument("--rounds", type=int, default=5, help="alternating rounds per tree (median reported)")
    ap.add_argument("--calls", type=int, default=20000, help="calls per timed batch")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker(args.calls)))
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        base_dirs = _unpack(args.baseline, Path(tmp)) if args.baseline else None
        here, base = [], []
        for _ in range(args.rounds):
            if base_dirs:
                base.append(_run(base_dirs, args.calls))
            here.append(_run([ROOT / "src" / p for p in PACKAGES], args.calls))
    med = lambda runs, row: statistics.median(r[row] for r in runs)  # noqa: E731
    width = max(map(len, ROWS))
    if base:
        print(f"{'us per call':{width}}  {args.baseline:>10}  {'this tree':>10}  ratio")
        for row in ROWS:
            b, h = med(base, row), med(here, row)
            print(f"{row:{width}}  {b:10.2f}  {h:10.2f}  {h / b:5.2f}")
    else:
        print(f"{'us per call':{width}}  {'this tree':>10}")
        for row in ROWS:
            print(f"{row:{width}}  {med(here, row):10.2f}")
    print(f"({args.rounds} rounds, median; each round the best of 3 batches of {args.calls} calls)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
