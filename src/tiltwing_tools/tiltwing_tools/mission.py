"""``tiltwing mission``: the main job. Flies the paper's mission (sec:res:sim) through the whole
ROS graph in lockstep with the scripted pilot and the virtual active stick, records every topic to
a rosbag2 bag (MCAP storage), writes the fig:results_sim panels as PNG and prints a summary.

Outputs, in the run folder (default runs/<date-time>/): bag/ (the bag folder: metadata.yaml,
bag_0.mcap), mission.png, summary.txt, logs/.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from tiltwing_eval.figures import plot_series
from tiltwing_eval.mission_series import series_from_bag, summarize

from . import launch
from .bag_info import BagError, mcap_path

SEGMENT_LINE = re.compile(
    r"segment (?P<i>\d+) '(?P<name>[^']*)' (?P<what>reached|timed out|started)"
    r"(?: at t=(?P<t>[-\d.]+))?"
)


def segments_from_log(log: Path) -> list:
    """(name, reached, t_s) per mission segment, from the scripted pilot's log lines."""
    seen: dict[int, tuple] = {}
    try:
        text = log.read_text(errors="replace")
    except OSError:
        return []
    for m in SEGMENT_LINE.finditer(text):
        i = int(m["i"])
        if m["what"] == "started":
            seen.setdefault(i, (m["name"], False, None))
        else:
            seen[i] = (m["name"], m["what"] == "reached", float(m["t"]) if m["t"] else None)
    return [seen[i] for i in sorted(seen)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing mission", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "--mission", type=Path, default=None, help="mission script (default: params/missions/paper_mission.yaml)"
    )
    p.add_argument("--rate-hz", type=float, default=100.0, help="integration and control rate, Hz (default 100)")
    p.add_argument("--out", type=Path, default=None, help="run folder (default: runs/<date-time>)")
    p.add_argument(
        "--max-sim-time",
        type=float,
        default=600.0,
        metavar="S",
        help="stop after S simulated seconds even if the mission has not ended (default 600)",
    )
    p.add_argument(
        "--startup-timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="wall seconds to wait for the graph to come up (default 60)",
    )
    opts = p.parse_args(argv)
    lopts = argparse.Namespace(
        pilot="scripted",
        mission=opts.mission,
        stick="virtual",
        mode="lockstep",
        rate_hz=opts.rate_hz,
        duration=opts.max_sim_time,
        out=opts.out,
        no_record=False,
        params_dir=None,
        startup_timeout=opts.startup_timeout,
        quiet=False,
    )
    print("[mission] flying the paper mission (sec:res:sim) in lockstep; Ctrl-C stops it and keeps the bag", flush=True)
    result = launch.run(lopts, progress=launch.print_progress)
    if result.bag is None or not result.bag.is_dir():
        print("[mission] FAILED: no bag was written", file=sys.stderr)
        return result.status or 1
    try:
        series = series_from_bag(mcap_path(result.bag))
    except BagError as exc:
        print(f"[mission] FAILED: {exc}", file=sys.stderr)
        return result.status or 1
    if series["state.t_s"].size == 0:
        print(f"[mission] FAILED: the bag {result.bag} holds no aircraft state", file=sys.stderr)
        return result.status or 1
    png = plot_series(series, result.run_dir / "mission.png", title="tiltwing: paper mission (sec:res:sim)")
    segments = segments_from_log(result.run_dir / "logs" / "scripted_pilot.log")
    summary = summarize(series, segments)
    lines = (
        [
            f"mission ended: {result.reason.splitlines()[0]}",
            f"wall time {result.wall_time_s:.1f} s, real-time factor "
            f"{summary.duration_s / max(result.wall_time_s, 1e-9):.1f}x",
        ]
        + summary.lines()
        + [f"bag     {result.bag}", f"figure  {png}"]
    )
    (result.run_dir / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n[mission] summary\n  " + "\n  ".join(lines), flush=True)
    incomplete = [name for name, reached, _ in segments if not reached]
    if result.status != 0:
        return result.status
    return 1 if incomplete else 0


if __name__ == "__main__":
    sys.exit(main())
