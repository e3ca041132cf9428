"""The allocation in still air and in turbulence: the paper mission flown by the in-process chain
(nominal aircraft, sensors off) in still air and in light and moderate Dryden turbulence, one
seed each; per air: OSQP iterations per step, steps on the pseudo-inverse fallback, steps where
thrust 1's command reverses by more than --reversal-n two steps running (step-to-step chatter),
and the largest airborne pitch rate. Run by hand (about 30 s per row):

    python bench/allocation_in_turbulence.py [--seed 3] [--reversal-n 20]

The table of docs/robustness.md ("What the runs have in common") comes from it.
"""

from __future__ import annotations

import argparse

import numpy as np

from tiltwing_tools.sim_chain import ChainParams, fly_mission


def row(intensity: str, seed: int, reversal_n: float) -> str:
    P = ChainParams.from_dir()
    P.environment.update({"turbulence.intensity": intensity, "turbulence.seed": seed})
    traj, _ = fly_mission(params=P, t_end_s=400.0)
    d = np.diff(traj["u_cmd"][:, 0])
    rev = (np.sign(d[1:]) * np.sign(d[:-1]) < 0) & (np.abs(d[1:]) > reversal_n) & (np.abs(d[:-1]) > reversal_n)
    it = np.asarray(traj["status.iterations"], float)
    fb = sum(1 for s in traj["status.solver_status_text"] if s.startswith("fallback"))
    air = ~np.asarray(traj["y.on_ground"], bool)
    q = np.degrees(np.abs(traj["y.omega_b_radps"][air, 1]).max())
    name = "still" if intensity == "off" else f"{intensity} turbulence"
    return f"| {name} | {np.median(it):.0f} / {it.mean():.0f} | {fb} of {len(it)} | {int(rev.sum())} | {q:.1f} deg/s |"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--seed", type=int, default=3, help="turbulence seed (default 3)")
    p.add_argument("--reversal-n", type=float, default=20.0, help="smallest step change counted, N (default 20)")
    a = p.parse_args(argv)
    print(
        "| air | OSQP iterations per step, median / mean | steps on the fallback | thrust-1 reversals | max abs omega_y airborne |"
    )
    print("|---|---|---|---|---|")
    for intensity in ("off", "light", "moderate"):
        print(row(intensity, a.seed, a.reversal_n), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
