"""The panels of fig:results_sim from the time series of a flown mission (tiltwing_eval.mission_series), as PNG.

Panels: forward velocity v^C_x, altitude h, roll phi, heading psi, load factor n^B and the
inceptors delta; commanded dashed, actual solid, flight phase shaded (hover, transition, cruise).
Angles are shown in degrees (labelled); everything else in SI units.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .mission_series import PHASE_NAMES

PHASE_COLOURS = {0: "#dbe9f6", 1: "#fde9c9", 2: "#e1f2dc"}


def _shade_phases(ax, t: np.ndarray, phase: np.ndarray) -> None:
    if t.size == 0:
        return
    edges = np.flatnonzero(np.diff(phase)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [t.size - 1]])
    for a, b in zip(starts, ends):
        ax.axvspan(t[a], t[b], color=PHASE_COLOURS.get(int(phase[a]), "#eeeeee"), lw=0, zorder=0)


def plot_series(s: dict[str, np.ndarray], png: str | Path, title: str = "tiltwing mission") -> Path:
    """Write the six panels of fig:results_sim for the series ``s`` to ``png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    t, tc, ts = s["state.t_s"], s["cmd.t_s"], s["stick.t_s"]
    deg = np.degrees
    fig, axes = plt.subplots(6, 1, figsize=(10, 13), sharex=True)
    panels = [
        ("$v^C_x$ (m/s)", [(t, s["state.v_c_x"], "-", "actual"), (tc, s["cmd.v_c_x"], "--", "commanded")]),
        ("$h$ (m)", [(t, s["state.h"], "-", "actual"), (tc, s["cmd.h"], "--", "commanded")]),
        ("$\\phi$ (deg)", [(t, deg(s["state.phi"]), "-", "actual"), (tc, deg(s["cmd.phi"]), "--", "commanded")]),
        (
            "$\\psi$ (deg)",
            [
                (t, deg(np.unwrap(s["state.psi"])), "-", "actual"),
                (tc, deg(np.unwrap(s["cmd.psi"])) if tc.size else tc, "--", "commanded"),
            ],
        ),
        (
            "$n^B$ (g, specific force)",
            [(t, s["state.n_x"], "-", "$n_x$"), (t, s["state.n_y"], "-", "$n_y$"), (t, s["state.n_z"], "-", "$n_z$")],
        ),
        (
            "$\\delta$ (-)",
            [
                (ts, s["stick.dx"], "-", "$\\delta_x$"),
                (ts, s["stick.dy"], "-", "$\\delta_y$"),
                (ts, s["stick.dz"], "-", "$\\delta_z$"),
                (ts, s["stick.dh"], "--", "$\\delta_h$"),
            ],
        ),
    ]
    for ax, (label, lines) in zip(axes, panels):
        _shade_phases(ax, t, s["state.phase"])
        for x, y, style, name in lines:
            ax.plot(x, y, style, lw=1.2, label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=4)
    axes[-1].set_xlabel("simulation time (s)")
    handles = [Patch(color=PHASE_COLOURS[p], label=PHASE_NAMES[p]) for p in PHASE_NAMES]
    fig.legend(handles=handles, loc="upper center", ncol=3, fontsize=9, bbox_to_anchor=(0.5, 0.995))
    fig.suptitle(title, y=1.01)
    fig.tight_layout()
    png = Path(png)
    fig.savefig(png, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return png
