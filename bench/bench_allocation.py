"""Benchmark of the control-allocation QP (tiltwing_fcs.allocation) on recorded problems.

Records every allocation problem of a closed-loop run (hover steps, transition to 50 m/s and back)
and solves the same problems, in the same scaled variables, with
  * OSQP as configured in the controller (warm-started, updated in place: Allocator.solve),
  * DAQP (exact active set) and quadprog (Goldfarb-Idnani) on the condensed QP
    min 1/2 s' H s + f' s,  s_lo <= s <= s_hi,  H = 2 (M' W_r^2 M + W_p^2),
  * the unconstrained weighted pseudo-inverse (the fallback without its clipping) as the floor.
Prints median and p99 solve time in microseconds (Python wall time around each call), the ratio to
DAQP, the worst bound violation in % of the actuator range and the objective relative to DAQP.

    python bench/bench_allocation.py [--seconds 40]
"""

from __future__ import annotations

import argparse
import time

import daqp
import numpy as np
import quadprog

from tiltwing_fcs import allocation
from tiltwing_fcs.controller import Controller
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.sim_chain import run_closed_loop


def commander(t, y):
    """Hover steps, then accelerate to 50 m/s at 2 m/s^2, hold, decelerate to hover."""
    if t < 4.0:
        vx, a = (1.0 if t > 1.0 else 0.0), 0.0
    elif t < 29.0:
        vx, a = 1.0 + 2.0 * (t - 4.0), 2.0
    elif t < 33.0:
        vx, a = 51.0, 0.0
    else:
        vx, a = max(51.0 - 2.0 * (t - 33.0), 0.0), -2.0 if t < 58.5 else 0.0
    vz = float(np.clip(-0.5 * (100.0 - y.altitude_m), -3.0, 3.0))
    return FilterOutput(t_s=t, v_c_d_mps=np.array([vx, 0.0, vz]), v_c_dot_d_mps2=np.array([a, 0.0, 0.0]))


def record(seconds: float):
    veh = load_vehicle()
    ctl = Controller(OnboardModel.from_file(), {}, 0.01)
    problems = []
    solve = ctl.alloc.solve

    def recording(B, dnu, u_lin, u_prev, u_pref):
        problems.append((B.copy(), dnu.copy(), u_lin.copy(), u_prev.copy(), u_pref.copy()))
        return solve(B, dnu, u_lin, u_prev, u_pref)

    ctl.alloc.solve = recording
    tr = trim_hover(veh)
    x = tr.state()
    run_closed_loop(
        commander,
        seconds,
        controller=ctl,
        vehicle=veh,
        log=False,
        reset=dict(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u),
    )
    return ctl, problems


def condensed(alloc, B, dnu, u_lin, u_prev, u_pref):
    D = alloc.range
    M = B * (D[None, :] / alloc.nu_scale[:, None])
    c = (dnu - B @ (alloc.lo - u_lin)) / alloc.nu_scale
    s_pref = (u_pref - alloc.lo) / D
    blo, bhi = alloc.bounds(u_prev)
    H = 2.0 * (M.T @ (alloc.w_r2[:, None] * M) + np.diag(alloc.wp2))
    f = -2.0 * (M.T @ (alloc.w_r2 * c) + alloc.wp2 * s_pref)
    return H, f, (blo - alloc.lo) / D, (bhi - alloc.lo) / D, M, c, s_pref


def objective(alloc, s, M, c, s_pref):
    r = M @ s - c
    return float(np.sum(alloc.w_r2 * r * r) + np.sum(alloc.wp2 * (s - s_pref) ** 2))


def violation_pct(s, sl, su):
    return 100.0 * float(max(np.max(sl - s), np.max(s - su), 0.0))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=62.0, help="closed-loop run to record, s")
    a = ap.parse_args(argv)
    ctl, problems = record(a.seconds)
    cfg = ctl.alloc.cfg
    print(
        f"{len(problems)} allocation problems recorded ({ctl.alloc.n} variables, 5 pseudo-controls), "
        f"OSQP eps_abs {cfg.eps_abs:g} eps_rel {cfg.eps_rel:g}"
    )
    fresh = allocation.Allocator(cfg, ctl.dt)
    cond = [condensed(fresh, *p) for p in problems]
    res = {}

    def run(name, fn):
        """fn(problem) -> scaled solution; timed from the raw recorded problem (each solver builds
        its own data: OSQP updates its matrices in place, the others get the condensed QP)."""
        times, viol, obj = [], [], []
        for p, (_H, _f, sl, su, M, c, sp) in zip(problems, cond):
            t0 = time.perf_counter()
            s_opt = fn(p)
            times.append(time.perf_counter() - t0)
            viol.append(violation_pct(s_opt, sl, su))
            obj.append(objective(fresh, s_opt, M, c, sp))
        res[name] = (np.array(times) * 1e6, np.array(viol), np.array(obj))

    raw = {"t": [], "iter": [], "status": []}
    orig_osqp = fresh._osqp

    def keep_x():  # OSQP's own solution, before the controller's final clip
        t0 = time.perf_counter()
        x, ok, status, iters = out = orig_osqp()
        raw["t"].append(time.perf_counter() - t0)
        raw["x"] = x.copy()
        raw["iter"].append(iters)
        raw["status"].append(status)
        return out

    fresh._osqp = keep_x

    def osqp_fn(p):
        fresh.solve(*p)
        return raw["x"]

    def daqp_fn(p):
        H, f, sl, su, *_ = condensed(fresh, *p)
        return daqp.solve(H, f, np.zeros((0, len(f))), su, sl)[0]

    eye = np.eye(fresh.n)
    Cq = np.hstack((eye, -eye))

    def quadprog_fn(p):
        H, f, sl, su, *_ = condensed(fresh, *p)
        return quadprog.solve_qp(H, -f, Cq, np.concatenate((sl, -su)))[0]

    def pinv_fn(p):
        B, dnu, u_lin, _, u_pref = p
        M = B * (fresh.range[None, :] / fresh.nu_scale[:, None])
        c = (dnu - B @ (fresh.lo - u_lin)) / fresh.nu_scale
        return fresh.pseudo_inverse(M, c, (u_pref - fresh.lo) / fresh.range)

    run("OSQP (as configured, warm start)", osqp_fn)
    t_raw = np.array(raw["t"]) * 1e6
    iters = np.array(raw["iter"])
    n_bad = sum(st != "solved" for st in raw["status"])
    run("DAQP", daqp_fn)
    run("quadprog", quadprog_fn)
    run("weighted pseudo-inverse (no bounds)", pinv_fn)

    ref_t = np.median(res["DAQP"][0])
    ref_obj = res["DAQP"][2]
    print(
        f"\n{'solver':38s} {'median us':>10s} {'p99 us':>9s} {'x DAQP':>7s} {'max viol % range':>17s} "
        f"{'obj / DAQP (median, max)':>25s}"
    )
    for name, (t, v, o) in res.items():
        rel = o / np.maximum(ref_obj, 1e-30)
        print(
            f"{name:38s} {np.median(t):10.1f} {np.percentile(t, 99):9.1f} {np.median(t) / ref_t:7.2f} "
            f"{v.max():17.4f} {np.median(rel):12.4f} {rel.max():12.4f}"
        )
    print(
        f"{'  OSQP update + solve calls only':38s} {np.median(t_raw):10.1f} {np.percentile(t_raw, 99):9.1f} "
        f"{np.median(t_raw) / ref_t:7.2f}"
    )
    print(
        f"\nOSQP iterations: median {np.median(iters):.0f}, p99 {np.percentile(iters, 99):.0f}, max {iters.max()}; "
        f"not 'solved' (fallback used) in {n_bad} of {len(iters)} problems"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
