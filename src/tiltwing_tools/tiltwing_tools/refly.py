"""``tiltwing refly BAG``: fly the recorded pilot of any run again, with today's or changed parameters.

Takes the bag's /pilot/hand (the pilot's hand and heave switch, a human pilot's included), writes
it as a hand recording (``DIR/hand.csv``, pilot_interface.recorded_pilot), and flies it by
simulation time through a fresh lockstep graph (``tiltwing launch --pilot recorded``, every node
its own process, recorded to ``DIR/bag/``) or, with ``--in-process``, through the in-process chain
(no DDS, no bag). Then it writes ``DIR/refly.png`` (v^C_x, h, phi, psi: recorded solid, re-flown
dashed) and prints, and writes to ``DIR/refly.txt``, the largest differences and the envelope
margins of both flights (tiltwing_eval.compare).

With unchanged parameters a re-flown graph run flies the recorded one's steps: the stick steps
on each state with the hand of that state (tiltwing_common.lockstep, rule 7). What may differ:
rounding on another CPU, OSQP's warm starts, which carry history, and a wait that fell back on a
loaded machine (a warning in the node's log; test/graph/test_refly.py derives the band). A
changed gain (``--params-dir D``, a copy of params/ with the change) shows as differences far
beyond that band.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import sys
from pathlib import Path

import numpy as np

from .bag_info import BagError, mcap_path


def read_hand_recording(bag: Path, namespace: str | None = None):
    """The HandRecording of a bag's /pilot/hand, or /NS/pilot/hand of a namespaced graph's bag
    (tiltwing_eval.mission_series.bag_namespace); stamps: the messages' header stamps, sim time."""
    from mcap_ros2.reader import read_ros2_messages

    from force_feedback.messages import hand_from_msg
    from pilot_interface.recorded_pilot import HandRecording
    from tiltwing_eval.mission_series import bag_namespace

    topic = bag_namespace(bag, namespace) + "/pilot/hand"
    stamped = [
        (m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec, hand_from_msg(m.ros_msg))
        for m in read_ros2_messages(str(bag), topics=[topic])
    ]
    if not stamped:
        raise BagError(f"{bag}: no {topic} messages: nothing to fly again")
    return HandRecording.from_hands(stamped)


def state_rate_hz(series: dict) -> float:
    """The integration rate of a recorded flight, from the spacing of its state stamps (Hz)."""
    t = np.unique(series["state.t_s"])
    if t.size < 3:
        raise BagError("the bag holds fewer than 3 states: its rate cannot be told")
    return float(round(1.0 / float(np.median(np.diff(t))), 6))


def fly_graph(
    hand_csv: Path, out: Path, rate_hz: float, params_dir: Path | None, single_process: bool, duration_s: float
) -> dict:
    """The recording flown by the lockstep graph; the series of its bag."""
    from tiltwing_eval.mission_series import series_from_bag

    from . import launch

    p = argparse.ArgumentParser()
    launch.add_arguments(p)
    argv = [
        "--pilot",
        "recorded",
        "--hand",
        str(hand_csv),
        "--mode",
        "lockstep",
        "--rate-hz",
        f"{rate_hz:g}",
        "--out",
        str(out),
        "--duration",
        f"{duration_s:g}",
        "--quiet",
    ]
    if params_dir is not None:
        argv += ["--params-dir", str(params_dir)]
    if single_process:
        argv.append("--single-process")
    result = launch.run(p.parse_args(argv))
    if result.status != 0 or result.bag is None:
        raise SystemExit(f"error: the re-flight failed: {result.reason} (logs in {out / 'logs'})")
    print(f"[refly] {result.sim_time_s:.1f} s simulated in {result.wall_time_s:.1f} s wall; bag {result.bag}")
    return series_from_bag(mcap_path(result.bag))


def fly_in_process(hand_csv: Path, rate_hz: float, params_dir: Path | None, duration_s: float) -> dict:
    """The recording flown by the in-process chain (tiltwing_tools.sim_chain); its series."""
    from pilot_interface.recorded_pilot import HandRecording, RecordedPilot
    from tiltwing_eval.mission_series import series_from_trajectory

    from .sim_chain import ChainParams, fly

    pilot = RecordedPilot(HandRecording.load_csv(hand_csv))
    traj = fly(pilot, duration_s, ChainParams.from_dir(params_dir), dt_s=1.0 / rate_hz)
    return series_from_trajectory(traj)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing refly", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "bag", type=Path, help="bag of the run to fly again (folder or MCAP file with /pilot/hand, /fdm/state)"
    )
    p.add_argument(
        "--params-dir",
        type=Path,
        default=None,
        help="parameter files for the re-flight (default: the workspace params/)",
    )
    p.add_argument("--out", type=Path, default=None, help="output folder (default: runs/<date-time>-refly)")
    p.add_argument(
        "--namespace",
        default=None,
        metavar="NS",
        help="read the recorded graph's /NS topics (default: the namespace of the bag's /fdm/state); "
        "the re-flight runs in the root namespace",
    )
    p.add_argument("--in-process", action="store_true", help="fly in the in-process chain (no DDS, no bag; fast)")
    p.add_argument(
        "--single-process", action="store_true", help="graph nodes in one process (tiltwing launch --single-process)"
    )
    opts = p.parse_args(argv)
    from tiltwing_eval.compare import plot_overlay, report_lines
    from tiltwing_eval.mission_series import series_from_bag

    try:
        recorded_mcap = Path(mcap_path(opts.bag))
        recorded = series_from_bag(recorded_mcap, opts.namespace)
        hands = read_hand_recording(recorded_mcap, opts.namespace)
        rate_hz = state_rate_hz(recorded)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - any reader failure is reported as one line
        print(
            f"error: {opts.bag}: cannot read the bag ({type(exc).__name__}: {exc}); "
            "a truncated file can be fixed with `tiltwing bag repair`",
            file=sys.stderr,
        )
        return 2
    if opts.params_dir is not None and not opts.params_dir.is_dir():
        print(f"error: --params-dir {opts.params_dir}: no such folder", file=sys.stderr)
        return 2
    root = Path(os.environ.get("TILTWING_ROOT", Path.cwd()))
    out = opts.out or root / "runs" / (_dt.datetime.now().strftime("%Y%m%d-%H%M%S") + "-refly")
    out.mkdir(parents=True, exist_ok=True)
    hand_csv = hands.save_csv(out / "hand.csv")
    t_end = float(recorded["state.t_s"][-1])
    print(
        f"[refly] {len(hands)} hand samples to {hands.t_s[-1]:.2f} s from {opts.bag}; flying {t_end:.2f} s at "
        f"{rate_hz:g} Hz {'in process' if opts.in_process else 'through the lockstep graph'}; output in {out}"
    )
    if opts.in_process:
        reflown = fly_in_process(hand_csv, rate_hz, opts.params_dir, t_end)
    else:
        reflown = fly_graph(hand_csv, out, rate_hz, opts.params_dir, opts.single_process, t_end)
    lines = report_lines(recorded, reflown)
    (out / "refly.txt").write_text("\n".join(lines) + "\n")
    png = plot_overlay(recorded, reflown, out / "refly.png", title=f"refly of {opts.bag}")
    print("\n".join(lines))
    print(f"[refly] wrote {png} and {out / 'refly.txt'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
