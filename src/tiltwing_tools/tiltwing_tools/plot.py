"""``tiltwing plot BAG``: the panels of fig:results_sim from a recorded run, as PNG
(drawn by tiltwing_eval.figures from the series of tiltwing_eval.mission_series).

Panels: forward velocity v^C_x, altitude h, roll phi, heading psi, load factor n^B and the
inceptors delta; commanded dashed, actual solid, flight phase shaded (hover, transition, cruise).
Angles are shown in degrees (labelled); everything else in SI units.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tiltwing_eval.figures import plot_series
from tiltwing_eval.mission_series import series_from_bag, summarize

from .bag_info import BagError, mcap_path


def default_png(bag: Path) -> Path:
    """mission.png in the run folder: beside a bag folder (runs/x/bag -> runs/x/mission.png) or
    beside a lone MCAP file; for the file inside a bag folder, beside that folder."""
    bag = Path(bag)
    if bag.is_dir():
        return bag.parent / "mission.png"
    if (bag.parent / "metadata.yaml").is_file():
        return bag.parent.parent / "mission.png"
    return bag.with_name("mission.png")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing plot", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "bag", type=Path, help="bag of a run, folder or MCAP file (the /fdm/state, /fcs/command, /pilot/stick topics)"
    )
    p.add_argument(
        "-o",
        "--output",
        type=Path,
        default=None,
        help="PNG path (default: mission.png in the run folder, beside the bag)",
    )
    p.add_argument("--summary", action="store_true", help="also print the mission summary")
    p.add_argument(
        "--namespace",
        default=None,
        metavar="NS",
        help="plot the graph of namespace NS (default: the namespace of the bag's /fdm/state topic)",
    )
    opts = p.parse_args(argv)
    if not opts.bag.exists():
        print(f"error: {opts.bag}: no such file or folder", file=sys.stderr)
        return 2
    try:
        mcap = Path(mcap_path(opts.bag))
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        s = series_from_bag(mcap, opts.namespace)
    except Exception as exc:  # noqa: BLE001 - any reader failure is reported as one line
        print(
            f"error: {opts.bag}: cannot read the bag ({type(exc).__name__}: {exc}); "
            "a truncated file can be fixed with `tiltwing bag repair`",
            file=sys.stderr,
        )
        return 2
    if s["state.t_s"].size == 0:
        print(f"error: {opts.bag}: no /fdm/state messages to plot", file=sys.stderr)
        return 2
    png = plot_series(s, opts.output or default_png(opts.bag), title=str(opts.bag))
    print(f"wrote {png}")
    if opts.summary:
        print("\n".join(summarize(s).lines()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
