"""The allocation in still air, in turbulence and with sensor noise: the paper mission flown by the
in-process chain (nominal aircraft) in still air, in light and moderate Dryden turbulence (one
seed each) and in still air with the shipped sensor noise (params/sensors.yaml enabled), each with
the shipped control law and with the counterfactual law (purely incremental velocity loop,
ndi.force_residual_tau_s = 0; the whole deficit as the hedge, hedge.relaxation = 1; phi_dot_d as
the difference quotient, limits.phi_dot_tau_s = 0; CONTROLLER.md steps 2 and 6). Per row: OSQP
iterations per step, steps on the pseudo-inverse fallback, steps where thrust 1's command reverses
by more than --reversal-n two steps running (step-to-step chatter), the RMS of the eight thrust
commands' step change, the largest airborne pitch rate and when the mission ended. Run by hand
(about 10-30 s per row):

    python bench/allocation_in_turbulence.py [--seed 3] [--reversal-n 20] [--shipped-only]

The table of docs/robustness.md ("What the runs have in common") comes from it.
"""

from __future__ import annotations

import argparse

import numpy as np

from tiltwing_tools.sim_chain import ChainParams, fly_mission

COUNTERFACTUAL = {"ndi.force_residual_tau_s": 0.0, "hedge.relaxation": 1.0}
COUNTERFACTUAL_FILTER = {"limits.phi_dot_tau_s": 0.0}


def row(air: str, seed: int, reversal_n: float, law: str) -> str:
    P = ChainParams.from_dir()
    if air == "sensors":
        P.sensors["sensors.enabled"] = True
    elif air != "off":
        P.environment.update({"turbulence.intensity": air, "turbulence.seed": seed})
    if law == "counterfactual":
        P.controller.update(COUNTERFACTUAL)
        P.command_filter.update(COUNTERFACTUAL_FILTER)
    traj, pilot = fly_mission(params=P, t_end_s=400.0)
    u = traj["u_cmd"]
    d = np.diff(u[:, 0])
    rev = (np.sign(d[1:]) * np.sign(d[:-1]) < 0) & (np.abs(d[1:]) > reversal_n) & (np.abs(d[:-1]) > reversal_n)
    rms = float(np.sqrt(np.mean(np.diff(u[:, :8], axis=0) ** 2)))
    it = np.asarray(traj["status.iterations"], float)
    fb = sum(1 for s in traj["status.solver_status_text"] if s.startswith("fallback"))
    air_mask = ~np.asarray(traj["y.on_ground"], bool)
    q = np.degrees(np.abs(traj["y.omega_b_radps"][air_mask, 1]).max())
    end = f"complete at {traj['t'][-1]:.1f} s" if pilot.progress.done else f"incomplete at {traj['t'][-1]:.0f} s"
    name = {"off": "still air", "sensors": "still air, shipped sensor noise"}.get(air, f"{air} turbulence")
    return (
        f"| {name} | {law} | {np.median(it):.0f} / {it.mean():.0f} | {fb} of {len(it)} | {int(rev.sum())} "
        f"| {rms:.1f} N | {q:.1f} deg/s | {end} |"
    )


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--seed", type=int, default=3, help="turbulence seed (default 3)")
    p.add_argument("--reversal-n", type=float, default=20.0, help="smallest step change counted, N (default 20)")
    p.add_argument("--shipped-only", action="store_true", help="only the shipped law, no counterfactual rows")
    a = p.parse_args(argv)
    print(
        "| air | law | OSQP iterations per step, median / mean | steps on the fallback | thrust-1 reversals "
        "| RMS thrust step | max abs omega_y airborne | mission |"
    )
    print("|---|---|---|---|---|---|---|---|")
    laws = ("shipped",) if a.shipped_only else ("shipped", "counterfactual")
    for air in ("off", "light", "moderate", "sensors"):
        for law in laws:
            print(row(air, a.seed, a.reversal_n, law), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
