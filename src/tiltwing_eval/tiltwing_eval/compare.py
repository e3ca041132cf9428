"""Two flights of the same pilot compared: the largest differences in the paper's quantities and
the envelope margins of each (series of tiltwing_eval.mission_series, from a bag or a trajectory).

Compared over the simulation time both flights cover, at every state time of the first flight
(the second interpolated linearly): forward speed v^C_x (m/s, eq:vc), altitude h (m), roll phi
and heading psi (rad, psi as the smallest angle between the two). Envelope margins, bound minus
the flight's extreme (negative: outside), for the bounds of tiltwing_eval.envelope that a bag's
series carries: |phi| <= 45 deg, |theta| <= 15 deg, V_min <= v^C_x <= V_max, sink rate
<= 10 m/s. Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .envelope import PAPER_ENVELOPE, Envelope

COMPARED = {
    "v_c_x": ("v^C_x", "m/s", 1.0),
    "h": ("h", "m", 1.0),
    "phi": ("phi", "deg", 180.0 / math.pi),
    "psi": ("psi", "deg", 180.0 / math.pi),
}


@dataclass
class Difference:
    """Largest |b - a| of one quantity (in its display unit) and the simulation time it occurs."""

    key: str
    label: str
    unit: str
    max_abs: float
    at_t_s: float


def _states(s: dict) -> tuple[np.ndarray, dict]:
    """State times (first sample of each time where a series holds repeats) and the columns."""
    t = s["state.t_s"]
    _, first = np.unique(t, return_index=True)
    return t[first], {k: s[f"state.{k}"][first] for k in COMPARED}


def differences(a: dict, b: dict) -> list[Difference]:
    """Largest differences of b against a over the span both cover (module docstring)."""
    ta, ca = _states(a)
    tb, cb = _states(b)
    if ta.size == 0 or tb.size == 0:
        raise ValueError("a flight without states cannot be compared")
    span = (ta >= max(ta[0], tb[0])) & (ta <= min(ta[-1], tb[-1]))
    if not span.any():
        raise ValueError(f"the flights share no time: {ta[0]:.2f}..{ta[-1]:.2f} s and {tb[0]:.2f}..{tb[-1]:.2f} s")
    t = ta[span]
    out = []
    for key, (label, unit, scale) in COMPARED.items():
        va = ca[key][span]
        if key == "psi":
            vb = np.interp(t, tb, np.unwrap(cb[key]))
            d = np.angle(np.exp(1j * (vb - va)))
        else:
            d = np.interp(t, tb, cb[key]) - va
        k = int(np.argmax(np.abs(d)))
        out.append(Difference(key, label, unit, float(abs(d[k]) * scale), float(t[k])))
    return out


def envelope_margins(s: dict, env: Envelope = PAPER_ENVELOPE) -> dict[str, float]:
    """Bound minus extreme for each bound of the module docstring (deg, m/s; negative: outside)."""
    deg = 180.0 / math.pi
    v = s["state.v_c_x"]
    return {
        "max abs phi (deg)": (env.phi_max_rad - float(np.max(np.abs(s["state.phi"])))) * deg,
        "max abs theta (deg)": (env.theta_max_rad - float(np.max(np.abs(s["state.theta"])))) * deg,
        "v^C_x to V_max (m/s)": env.v_max_mps - float(np.max(v)),
        "v^C_x to V_min (m/s)": float(np.min(v)) - env.v_min_mps,
        "sink rate (m/s)": env.v_down_max_mps - float(np.max(s["state.v_n_z"])),
    }


def report_lines(a: dict, b: dict, name_a: str = "recorded", name_b: str = "re-flown") -> list[str]:
    """The differences and the margins of both flights as a printable table."""
    lines = [f"| largest difference ({name_b} - {name_a}) | value | at t (s) |", "|---|---|---|"]
    for d in differences(a, b):
        lines.append(f"| {d.label} ({d.unit}) | {d.max_abs:.4g} | {d.at_t_s:.2f} |")
    ma, mb = envelope_margins(a), envelope_margins(b)
    lines += ["", f"| envelope margin | {name_a} | {name_b} | change |", "|---|---|---|---|"]
    for key in ma:
        lines.append(f"| {key} | {ma[key]:.3f} | {mb[key]:.3f} | {mb[key] - ma[key]:+.3f} |")
    return lines


def plot_overlay(
    a: dict, b: dict, png: str | Path, name_a: str = "recorded", name_b: str = "re-flown", title: str = "tiltwing refly"
) -> Path:
    """v^C_x, h, phi, psi of both flights over simulation time: a solid, b dashed (angles in deg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for ax, (key, (label, unit, scale)) in zip(axes, COMPARED.items()):
        for s, style, name in ((a, "-", name_a), (b, "--", name_b)):
            t, cols = _states(s)
            y = np.unwrap(cols[key]) if key == "psi" else cols[key]
            ax.plot(t, y * scale, style, lw=1.2, label=name)
        ax.set_ylabel(f"{label} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best")
    axes[0].set_title(title)
    axes[-1].set_xlabel("simulation time (s)")
    fig.tight_layout()
    png = Path(png)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png
