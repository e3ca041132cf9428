"""``tiltwing ocp``: solve the optimal-control cases of sec:res:ocp and write results and figure.

    tiltwing ocp [--case 0|1|2a|2b|2c|all] [--nodes 60] [--out DIR]

Per case: the feasibility pre-check (contradicting bounds are named, exit 2), IPOPT with one
progress line every --print-every iterations, status, iterations and solve time; on success
DIR/ocp_<case>.json and DIR/ocp.png (every case in DIR), and the table beside the paper's. A
failed solve prints IPOPT's status and the most violated constraint, writes no result file and
exits 1. Case 2b starts from the trim guess (with --coarse-start from its own coarse solve), 2c and
2a from 2b's result (solved in the same run or found in DIR; --no-warm: the trim guess). Case 2a
is solved with a small regularisation of its J = t_f (--eps-2a, tiltwing_ocp.piloted); its
result reports J = t_f and the regularisation term apart. --start FILE: warm start from a stored
result instead.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

CASES = ("0", "1", "2a", "2b", "2c")
BUILT = ("0", "1", "2b", "2c", "2a")  # the order of --case all: each warm start before its case


def build(case: str, nodes: int, model, eps_2a: float | None = None):
    """The Transcription of one case (eps_2a: case 2a's regularisation weight, None: EPS_2A)."""
    from .bounds import case0_spec
    from .collocation import Transcription

    if case == "0":
        return Transcription(model, case0_spec(model.vehicle), nodes, case="0")
    if case == "1":
        from .closed_loop import ClosedLoop

        cl = ClosedLoop()
        return Transcription(model, cl.spec(model.vehicle), nodes, case="1", ext=cl)
    if case in ("2a", "2b", "2c"):
        from .piloted import EPS_2A, Piloted

        pl = Piloted(case, eps_2a=EPS_2A if eps_2a is None else eps_2a)
        return Transcription(model, pl.spec(model.vehicle), nodes, case=case, ext=pl)
    raise NotImplementedError(f"case {case} is not built (docs/ocp.md says which cases are done)")


def solve_and_write(
    tr,
    out_dir: str,
    command: str,
    max_iter: int = 3000,
    print_every: int = 25,
    verbose: bool = True,
    refly: bool = False,
    coarse: int = 0,
    warm=None,
):
    """Solve one Transcription; on success write DIR/ocp_<case>.json and return (0, solution), on
    failure print IPOPT's status and the most violated constraint to stderr, write nothing, return
    (1, None). ``warm``: a solution of the previous case (WARM_FROM) to start from, else the trim
    guess; with ``coarse`` the case is first solved on that many nodes per phase from there."""
    from .report import write_result

    case = tr.case
    print(f"case {case}: {tr.N} nodes per phase, {tr.w.shape[0]} variables, {tr.g.shape[0]} constraints", flush=True)
    w0, pre = None, None
    if warm is not None:
        print(f"case {case}: warm start from case {warm.case} ({warm.nodes} nodes per phase)", flush=True)
    if coarse and coarse < tr.N:
        from .collocation import Transcription

        ext = tr.ext.coarse() if hasattr(tr.ext, "coarse") else tr.ext  # cases 2a-c: no crossing constraint
        tc = Transcription(tr.model, tr.spec, coarse, case=case, ext=ext)
        pre = tc.solve(w0=_warm_guess(tc, warm), max_iter=max_iter, print_every=print_every, verbose=False)
        print(
            f"case {case}: warm start from {coarse} nodes per phase: IPOPT {pre.status}, "
            f"{pre.iterations} iterations, {pre.solve_s:.1f} s, t_f = {pre.t_f:.2f} s",
            flush=True,
        )
        if pre.success:
            w0 = tr.guess_from(pre)
    elif warm is not None:
        w0 = _warm_guess(tr, warm)
    sol = tr.solve(w0=w0, max_iter=max_iter, print_every=print_every, verbose=verbose)
    if case == "2a":  # J_2a = t_f; IPOPT minimised t_f + the regularisation (tiltwing_ocp.piloted)
        sol.extra["regularisation"] = {"eps_per_s": tr.ext.eps_2a, "term": sol.J - sol.t_f}
        sol.J = sol.t_f
    if pre is not None and pre.success:
        sol.extra["warm_start"] = {
            "nodes_per_phase": coarse,
            "iterations": pre.iterations,
            "solve_s": pre.solve_s,
            "t_f_s": pre.t_f,
            "solve_cpu_s": pre.extra.get("solve_cpu_s"),
        }
    if warm is not None:
        sol.extra["warm_start_from_case"] = warm.case
    print(
        f"case {case}: IPOPT {sol.status} after {sol.iterations} iterations, {sol.solve_s:.1f} s "
        f"({sol.extra['solve_cpu_s']:.1f} s CPU)",
        flush=True,
    )
    if not sol.success:
        stale = os.path.join(out_dir, f"ocp_{case}.json")
        if os.path.exists(stale):
            os.remove(stale)  # an older result would look like this run's
        print(
            f"case {case}: FAILED, IPOPT status {sol.status}; most violated: {sol.worst}; no result file written",
            file=sys.stderr,
        )
        return 1, None
    from .dynamics import difference_along

    if hasattr(tr.ext, "commanded"):
        from .piloted import filter_difference_along

        sol.extra["commanded"] = tr.ext.commanded(sol)
        sol.extra["filter_smoothing_along_optimum"] = fd = filter_difference_along(tr.ext, sol)
        print(
            f"case {case}: command filter and cue laws' stand-ins along the optimum, largest difference "
            "from the simulation's: " + ", ".join(f"{k} {v:.3g}" for k, v in fd.items()),
            flush=True,
        )

    sol.extra["smoothing_along_optimum"] = difference_along(tr.model, sol.x, sol.u15)
    print(
        f"case {case}: smooth stand-ins along the optimum: largest relative difference from the "
        f"simulation's derivative {sol.extra['smoothing_along_optimum']['smooth_rel']:.2e} "
        f"({sol.extra['smoothing_along_optimum']['worst_component']})",
        flush=True,
    )
    if refly:
        from .refly import refly as fly

        r = fly(sol, tr.spec.boundary)
        sol.extra["refly"] = r
        _print_refly(case, r)
    path = write_result(sol, out_dir, command)
    print(
        f"case {case}: t_f = {sol.t_f:.2f} s, J = {sol.J:.2f}, phases "
        + " / ".join(f"{v:.1f}" for v in sol.phase_s)
        + f" s -> {path}",
        flush=True,
    )
    return 0, sol


# the case each case is warm-started from (the issue allows warm starts from the previous case)
WARM_FROM = {"2c": "2b", "2a": "2b"}


def _warm_guess(tr, warm):
    """NLP start of tr from a solution of its WARM_FROM case (None: the trim guess)."""
    if warm is None:
        return None
    if warm.case == tr.case or (warm.case != "1" and tr.case != "1" and warm.x_ext is not None):
        return tr.guess_from(warm)
    return tr.ext.guess_from_case1(tr, warm)


def cases_of(arg: str) -> tuple:
    return BUILT if arg == "all" else (arg,)


def _print_refly(case: str, r: dict) -> None:
    if not r.get("done"):
        print(f"case {case}: {r.get('note', 'not re-flown')}", flush=True)
        return
    print(
        f"case {case}: re-flown in the simulation: "
        + ("reproduced" if r.get("reproduced") else "NOT REPRODUCED (flagged)")
        + "".join(
            f"; at x_{k + 1}: dz {a['r_n_z_m']:+.1f} m, |dv^C| {a['v_c_mps']:.1f} m/s, "
            f"dphi {math.degrees(a['phi_rad']):+.1f} deg, dpsi {math.degrees(a['psi_rad']):+.1f} deg"
            for k, a in enumerate(r.get("at_boundaries", []))
        )
        + (f"; follows the optimum for {r['max_deviation']['follows_until_s']:.1f} s" if "max_deviation" in r else "")
        + (f"; {r['note']}" if r.get("note") else ""),
        flush=True,
    )


def _refly_only(cases, out_dir: str) -> int:
    """Re-fly stored results (no solve) and write the re-flight back into each file."""
    import json

    from .refly import refly, solution_from_file

    rc = 0
    for case in cases:
        path = os.path.join(out_dir, f"ocp_{case}.json")
        if not os.path.exists(path):
            print(f"case {case}: no result file {path}", file=sys.stderr)
            rc = 2
            continue
        sol, bc = solution_from_file(path)
        r = refly(sol, bc)
        _print_refly(case, r)
        with open(path) as fh:
            data = json.load(fh)
        data["refly"] = r
        with open(path + ".tmp", "w") as fh:
            json.dump(data, fh, indent=1)
        os.replace(path + ".tmp", path)
    return rc


def _load(out_dir: str, case: str):
    """The Solution stored in DIR/ocp_<case>.json (None if there is none)."""
    path = os.path.join(out_dir, f"ocp_{case}.json")
    if not os.path.exists(path):
        return None
    from .refly import solution_from_file

    return solution_from_file(path)[0]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="tiltwing ocp", description=__doc__.split("\n")[0])
    ap.add_argument("--case", default="0", choices=CASES + ("all",))
    ap.add_argument("--nodes", type=int, default=60, help="nodes per phase (default 60, as the paper)")
    ap.add_argument("--out", default="ocp_out", help="output directory (default ./ocp_out)")
    ap.add_argument("--max-iter", type=int, default=3000)
    ap.add_argument("--print-every", type=int, default=25, help="IPOPT progress line every N iterations")
    ap.add_argument("--quiet", action="store_true", help="no IPOPT output")
    ap.add_argument("--no-refly", action="store_true", help="do not re-fly the optimum in the simulation")
    ap.add_argument(
        "--no-warm",
        action="store_true",
        help="cases 2c and 2a from the trim guess instead of case 2b's result (in DIR or solved in the same run)",
    )
    ap.add_argument(
        "--refly-only",
        action="store_true",
        help="no solve: re-fly DIR/ocp_<case>.json in the simulation and update its re-flight",
    )
    ap.add_argument(
        "--coarse-start",
        type=int,
        default=0,
        metavar="N0",
        help="warm start from the same case solved on N0 nodes per phase (0: from the trim guess)",
    )
    ap.add_argument(
        "--start",
        default=None,
        metavar="FILE",
        help="warm start from this result file (ocp_<case>.json of the same case or, for 2a-c, of a piloted case), "
        "instead of the previous case's",
    )
    ap.add_argument(
        "--eps-2a",
        type=float,
        default=None,
        help="case 2a's regularisation weight (1/s) on the integral of the squared inceptors "
        "(default tiltwing_ocp.piloted.EPS_2A; 0: J = t_f alone)",
    )
    args = ap.parse_args(argv)

    if args.refly_only:
        return _refly_only(cases_of(args.case), args.out)

    from .bounds import InfeasibleBounds
    from .dynamics import SymbolicModel
    from .report import figure, load_results, table

    cases = BUILT if args.case == "all" else (args.case,)
    if any(c not in BUILT for c in cases):
        print(
            f"case {args.case}: not built yet (built: {', '.join(BUILT)}; docs/ocp.md says what is left)",
            file=sys.stderr,
        )
        return 2
    command = "tiltwing ocp " + " ".join(argv if argv is not None else sys.argv[1:])
    model = SymbolicModel()
    rc = 0
    done = {}
    for case in cases:
        try:
            tr = build(case, args.nodes, model, eps_2a=args.eps_2a)
        except InfeasibleBounds as exc:
            print(f"case {case}: rejected before solving: {exc}", file=sys.stderr)
            return 2
        except NotImplementedError as exc:
            print(f"case {case}: {exc}", file=sys.stderr)
            return 2
        warm = None
        if args.start:
            from .refly import solution_from_file

            warm = solution_from_file(args.start)[0]
        elif case in WARM_FROM and not args.no_warm:
            warm = done.get(WARM_FROM[case]) or _load(args.out, WARM_FROM[case])
            if warm is None:
                print(f"case {case}: no result of case {WARM_FROM[case]} in {args.out}: starting from the trim guess")
        r, sol = solve_and_write(
            tr,
            args.out,
            command,
            max_iter=args.max_iter,
            print_every=args.print_every,
            verbose=not args.quiet,
            refly=not args.no_refly,
            coarse=args.coarse_start,
            warm=warm,
        )
        rc = max(rc, r)
        if sol is not None:
            done[case] = sol
    results = load_results(args.out) if os.path.isdir(args.out) else []
    if results:
        print(table(results))
        print("figure:", figure(results, os.path.join(args.out, "ocp.png")))
    return rc


if __name__ == "__main__":
    sys.exit(main())
