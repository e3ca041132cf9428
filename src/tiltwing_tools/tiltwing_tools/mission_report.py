"""The figures of docs/results.md: fly the paper mission in process and print them.

    python -m tiltwing_tools.mission_report [--mission FILE] [--plot docs/mission.png] [--ground-hold S]

Prints the MissionSummary (mission_series.summarize: duration, time per phase, max |phi|, |theta|,
|n^B_z|, touchdown speeds, segment times), then the extremes against the envelope of tab:Vars
(tiltwing_eval.envelope), the turn figures (sideslip, n^B of eq:loadfactor) and the altitude
holds (overshoot over the held altitude). With --ground-hold S, the chain saved at the touchdown
(first step on the ground after take-off) flies S more seconds with the heave switch at sink and
the stick centred, and the ground speed and drift over them are printed (CONTROLLER.md "Ground
handling"). Degrees only in the printed text.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from pilot_interface.mission_script import ScriptedPilot, load_mission
from pilot_interface.random_pilot import Piece, SequencePilot
from tiltwing_common.params import find_params_dir
from tiltwing_eval.envelope import check_envelope
from tiltwing_eval.mission_series import segment_energy, series_from_trajectory, summarize

from .chain_state import FirstTouchdown, fly_from, fly_recording

_DEG = {
    "|phi|": "deg",
    "|theta|": "deg",
    "tilt above 90 deg": "deg",
    "tilt below 0 deg": "deg",
    "|omega_x|": "deg/s",
    "|omega_y|": "deg/s",
    "|omega_z|": "deg/s",
    "|phi_dot|": "deg/s",
    "|theta_dot|": "deg/s",
    "|psi_dot|": "deg/s",
    "|tilt_rate|": "deg/s",
}


def _steady_bank_n_z(traj: dict, turn: np.ndarray) -> str:
    """n^B_z over the samples of the turn banked beyond 90 % of its largest bank, against
    -1/cos(phi) of a steady coordinated level turn (tiltwing_common.load_factor)."""
    phi = traj["y.euler_rad"][:, 0]
    banked = turn & (np.abs(phi) > 0.9 * np.abs(phi[turn]).max())
    if not banked.any():
        return "(no steady bank)"
    n_z = traj["y.n_b"][banked, 2]
    dev = np.abs(n_z + 1.0 / np.cos(phi[banked])).max()
    return f"{n_z.min():.3f}..{n_z.max():.3f} g (max |n^B_z + 1/cos phi| {dev:.4f} g)"


def _first_hover_power(traj: dict) -> float:
    """Electrical power (kW) at the first airborne sample above 5 m while |v^C| < 0.5 m/s."""
    v = np.linalg.norm(traj["y.v_c_mps"], axis=1)
    k = np.nonzero(~np.asarray(traj["y.on_ground"], bool) & (traj["y.altitude_m"] > 5.0) & (v < 0.5))[0]
    return float(traj["y.power_kw"][k[0]]) if k.size else math.nan


def report_lines(traj: dict, reached: list) -> list[str]:
    out = summarize(series_from_trajectory(traj), [(n, True, t) for n, t in reached]).lines()
    rep = check_envelope(traj)
    out.append("envelope extremes (tab:Vars):")
    for name, v in rep.max_abs.items():
        unit = _DEG.get(name, "m/s")
        out.append(f"  {name:22s}{math.degrees(v) if name in _DEG else v:9.3f} {unit}")
    out.append("  violations: " + ("; ".join(rep.violations) if rep.violations else "none"))
    t = traj["t"]
    seg = dict(reached)
    if "cruise" in seg and "roll_out" in seg:
        turn = (t >= seg["cruise"]) & (t <= seg["roll_out"])
        out.append(
            f"turn: max |beta| {math.degrees(np.abs(traj['y.beta_rad'][turn]).max()):.2f} deg, max |n^B_y| "
            f"(eq:loadfactor, specific force) {np.abs(traj['y.n_b'][turn, 1]).max():.4f} g, "
            f"n^B_z in the steady bank {_steady_bank_n_z(traj, turn)}"
        )
    air = ~np.asarray(traj["y.on_ground"], bool)
    out.append(
        f"max |n^B_z| airborne {np.abs(traj['y.n_b'][air, 2]).max():.3f} g, incl. touchdown "
        f"{np.abs(traj['y.n_b'][:, 2]).max():.3f} g"
    )
    dh, h, h_com = traj["stick.stick"][:, 3], traj["y.altitude_m"], traj["cmd.h_com_m"]
    change = list(np.nonzero(np.diff(dh) != 0)[0] + 1) + [len(dh)]
    for a, b in zip(change[:-1], change[1:]):
        if dh[a] == 0 and dh[a - 1] != 0:
            over = np.sign(dh[a - 1]) * (h[a:b] - h_com[b - 1])
            out.append(
                f"altitude hold from {t[a]:.1f} s: overshoot {max(over.max(), 0.0):.3f} m over the held "
                f"{h_com[b - 1]:.2f} m, error at end {h[b - 1] - h_com[b - 1]:+.3f} m"
            )
    above = np.nonzero(h > 30.0)[0]
    if above.size:
        a, b = above[0], above[-1]
        out.append(
            f"span comparable to the 3-phase OCP scenario of sec:res:ocp (first above 30 m climbing to last "
            f"above 30 m descending): {t[b] - t[a]:.1f} s ({t[a]:.1f} s to {t[b]:.1f} s)"
        )
    prev = 0.0
    energy = segment_energy(t, traj["y.energy_kwh"], [(n, True, t_end) for n, t_end in reached])
    for (name, t_end), e in zip(reached, energy):
        out.append(f"  segment {name:26s}{t_end - prev:7.1f} s {e:7.3f} kWh")
        prev = t_end
    p = traj["y.power_kw"]
    out.append(
        f"energy (electrical, eight motors): {traj['y.energy_kwh'][-1]:.3f} kWh in total; power max {p.max():.1f} kW, "
        f"in the hover at the first climb {_first_hover_power(traj):.1f} kW"
    )
    out.append(f"allocation fallbacks: {int(np.sum(np.asarray(traj['status.solver_status']) != 0))} of {t.size} steps")
    return out


def ground_hold_lines(touchdown, hold_s: float) -> list[str]:
    """Ground speed and drift over hold_s seconds with sink held from the touchdown state."""
    if touchdown is None:
        return ["ground hold: no touchdown"]
    tr = fly_from(touchdown, SequencePilot([Piece("step", hold_s, (0.0, 0.0, 0.0), heave=-1)]), hold_s)
    r = tr["y.r_n_m"][:, :2]
    u = tr["u_actual"][-1]
    rep = check_envelope(tr)
    return [
        f"ground hold {tr['t'][-1] - tr['t'][0]:.1f} s with sink held after the touchdown at {touchdown.t_s:.1f} s: "
        f"max ground speed {tr['y.v_gnd_mps'].max():.3f} m/s, final {tr['y.v_gnd_mps'][-1]:.3f} m/s, "
        f"drift {np.hypot(*(r - r[0]).T).max():.3f} m, on the ground throughout: {bool(tr['y.on_ground'].all())}",
        f"  at the end: thrust {u[:8].min():.0f}..{u[:8].max():.0f} N, tilt {math.degrees(u[8]):.1f} / "
        f"{math.degrees(u[9]):.1f} deg; envelope violations: " + ("; ".join(rep.violations) or "none"),
    ]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m tiltwing_tools.mission_report", description=__doc__.splitlines()[0])
    p.add_argument("--mission", type=Path, default=None, help="mission script (default: the paper mission)")
    p.add_argument("--plot", type=Path, default=None, help="also write the fig:results_sim panels to this PNG")
    p.add_argument(
        "--ground-hold",
        type=float,
        default=0.0,
        metavar="S",
        help="after the touchdown, hold the heave switch at sink for S more seconds and report the "
        "ground speed and drift (default 0: not flown)",
    )
    opts = p.parse_args(argv)
    path = opts.mission or Path(find_params_dir()) / "missions" / "paper_mission.yaml"
    pilot = ScriptedPilot(load_mission(path))
    traj, touchdowns = fly_recording(pilot, 900.0, stop=lambda t, y: pilot.progress.done, save_when=FirstTouchdown())
    print(pilot.progress.message or "mission not complete")
    print("\n".join(report_lines(traj, pilot.progress.reached)))
    if opts.ground_hold > 0.0:
        print("\n".join(ground_hold_lines(touchdowns[0] if touchdowns else None, opts.ground_hold)))
    if opts.plot:
        from tiltwing_eval.figures import plot_series

        print(f"wrote {plot_series(series_from_trajectory(traj), opts.plot, title='tiltwing: in-process mission')}")
    return 0 if pilot.progress.done and not pilot.progress.failed else 1


if __name__ == "__main__":
    sys.exit(main())
