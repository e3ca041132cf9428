"""Result files, the printed comparison table and the figure of fig:results_ocp.

DIR/ocp_<case>.json holds t_f, J, phase durations, IPOPT status and iterations, solve seconds and
the time series of states, controls and the simulation's 15 actuators; it is written only for a
successful solve. DIR/ocp.png draws every case found in DIR over normalised time: v^C_x, h, phi
(commanded dashed where the case has a command) and the inputs, one colour per case.
"""

from __future__ import annotations

import glob
import json
import os

import numpy as np

from .collocation import PHASE_NAMES, Solution
from .dynamics import STATE_NAMES

# sec:res:ocp and its discussion: t_f and phase durations (s), cost J
PAPER = {
    "0": {"t_f": 58.1, "phase_s": [19.2, 12.3, 26.1], "J": 58.1},
    "1": {"t_f": 113.3, "phase_s": [37.5, 20.0, 57.0], "J": 113.3},
    "2a": {"t_f": 127.0, "phase_s": [43.0, 20.0, 67.0], "J": 127.0},
    "2b": {"t_f": 127.0, "phase_s": None, "J": 281.8},
    "2c": {"t_f": 127.0, "phase_s": None, "J": 261.7},
}
COLOURS = {"0": "0.45", "1": "k", "2a": "#0072B2", "2b": "#E69F00", "2c": "#56B4E9"}


def v_control_frame_np(x: np.ndarray) -> np.ndarray:
    """v^C (eq:vc) of states x (n x 12), m/s."""
    phi, th, u, v, w = x[:, 3], x[:, 4], x[:, 6], x[:, 7], x[:, 8]
    cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(th), np.sin(th)
    return np.column_stack([ct * u + sf * st * v + cf * st * w, cf * v - sf * w, -st * u + sf * ct * v + cf * ct * w])


def to_dict(sol: Solution, command: str) -> dict:
    vc = v_control_frame_np(sol.x)
    return {
        "case": sol.case,
        "nodes_per_phase": sol.nodes,
        "command": command,
        "t_f_s": sol.t_f,
        "J": sol.J,
        "phase_s": sol.phase_s,
        "phase_names": PHASE_NAMES,
        "ipopt_status": sol.status,
        "iterations": sol.iterations,
        "solve_s": sol.solve_s,
        "paper": PAPER.get(sol.case),
        "series": {
            "t_s": sol.t_s.tolist(),
            "x": {n: sol.x[:, i].tolist() for i, n in enumerate(STATE_NAMES)},
            "v_c_mps": vc.tolist(),
            "controls": {n: sol.u[:, i].tolist() for i, n in enumerate(sol.control_names)},
            "x_ext": {n: sol.x_ext[:, i].tolist() for i, n in enumerate(sol.ext_names)}
            if sol.x_ext is not None
            else {},
            "actuators_15": sol.u15.tolist(),
        },
        **sol.extra,
    }


def write_result(sol: Solution, out_dir: str, command: str) -> str:
    """DIR/ocp_<case>.json of a successful solve; refuses a failed one (ValueError)."""
    if not sol.success:
        raise ValueError(f"case {sol.case}: solve failed ({sol.status}); no result file written")
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"ocp_{sol.case}.json")
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(to_dict(sol, command), fh, indent=1)
    os.replace(tmp, path)
    return path


def load_results(out_dir: str) -> list[dict]:
    order = list(PAPER)
    res = []
    for p in glob.glob(os.path.join(out_dir, "ocp_*.json")):
        with open(p) as fh:
            res.append(json.load(fh))
    return sorted(res, key=lambda r: order.index(r["case"]) if r["case"] in order else 99)


def table(results: list[dict]) -> str:
    """Markdown table: each case's t_f, J, phase durations beside the paper's, solve time, iterations."""
    lines = [
        "| case | t_f (s) | paper t_f (s) | J | paper J | phases (s) | paper phases (s) | iterations | solve: wall (CPU) s | IPOPT |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        p = r.get("paper") or {}
        ph = " / ".join(f"{v:.1f}" for v in r["phase_s"])
        pph = " / ".join(f"{v:.1f}" for v in p["phase_s"]) if p.get("phase_s") else "-"
        lines.append(
            f"| {r['case']} | {r['t_f_s']:.1f} | {p.get('t_f', '-')} | {r['J']:.1f} | {p.get('J', '-')} "
            f"| {ph} | {pph} | {r['iterations']} | {r['solve_s']:.1f} ({r.get('solve_cpu_s', float('nan')):.1f}) "
            f"| {r['ipopt_status']} |"
        )
    return "\n".join(lines)


def figure(results: list[dict], path: str) -> str:
    """fig:results_ocp over normalised time t / t_f: v^C_x, h, phi (commanded dashed: case 1's
    reference-model input, cases 2a-c's command-filter output) and
    the inputs (inceptors where the case has them, else tilt and T_sum / (m g))."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(4, 1, figsize=(7.5, 9.0), sharex=True)
    for r in results:
        c = COLOURS.get(r["case"], "m")
        s = r["series"]
        t = np.asarray(s["t_s"]) / r["t_f_s"]
        vc = np.asarray(s["v_c_mps"])
        x = s["x"]
        lab = f"case {r['case']} (t_f = {r['t_f_s']:.1f} s)"
        ax[0].plot(t, vc[:, 0], color=c, label=lab)
        ax[1].plot(t, -np.asarray(x["r_n_z_m"]), color=c)
        ax[2].plot(t, np.degrees(x["phi_rad"]), color=c)
        ctrl = s["controls"]
        if "vx_d" in ctrl:  # case 1: the reference model's input, commanded (dashed)
            ax[0].plot(t, ctrl["vx_d"], color=c, ls="--", lw=0.8)
            ax[2].plot(t, np.degrees(ctrl["phi_d"]), color=c, ls="--", lw=0.8)
        cmd = r.get("commanded")
        if cmd:  # cases 2a-c: the command filter's output, commanded (dashed)
            ax[0].plot(t, cmd["v_x_d_mps"], color=c, ls="--", lw=0.8)
            ax[1].plot(t, cmd["h_com_m"], color=c, ls="--", lw=0.8)
            ax[2].plot(t, np.degrees(cmd["phi_d_rad"]), color=c, ls="--", lw=0.8)
        if "delta_x" in ctrl:
            ax[3].plot(t, ctrl["delta_x"], color=c)
            ax[3].plot(t, ctrl["delta_y"], color=c)
            ax[3].plot(t, ctrl["delta_h"], color=c, ls="--")
            ax[3].plot(t, ctrl["delta_z"], color=c, ls="--")
        else:
            u15 = np.asarray(s["actuators_15"])
            ax[3].plot(t, np.degrees(u15[:, 8]) / 90.0, color=c)
            ax[3].plot(t, u15[:, :8].sum(axis=1) / (750.0 * 9.80665), color=c, ls="--")
    ax[0].set_ylabel("v^C_x (m/s)")
    ax[1].set_ylabel("h (m)")
    ax[2].set_ylabel("phi (deg)")
    ax[3].set_ylabel("inputs (1)")
    ax[3].set_xlabel("t / t_f (1)")
    ax[3].set_title(
        "cases without inceptors (0, 1): front tilt / 90 deg (solid), T_sum / (m g) (dashed); "
        "with inceptors (2a-c): delta_x, delta_y (solid), delta_h, delta_z (dashed)",
        fontsize=7,
    )
    ax[0].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("fig:results_ocp on this airframe (tiltwing ocp)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
