"""trim_table: print the transition corridor of the tandem tilt-wing from hover to 70 m/s.

Each row is a level-flight trim at fuselage pitch 0 of the continuous branch (trim.trim_corridor:
continuation in speed from hover in steps of --dv, tilt step bounded, in cruise at V_t/c): tilt,
front/rear thrust, elevons, total thrust / weight; and the pitch corridor: the range of tilt angles
over which the least-effort trim of that one speed (trim_cruise) exists within the actuator limits
when the fuselage pitch varies in [-theta_max, theta_max]. Degrees at this edge only.

    trim_table [--params params/aircraft.yaml] [--step 5] [--dv 0.5] [--theta-max-deg 10]
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from .trim import trim_corridor, trim_cruise
from .vehicle import load_vehicle


def corridor(vehicle, v_mps: float, theta_max_rad: float, n: int = 5) -> tuple[float, float] | None:
    """(min, max) trim tilt (rad) over fuselage pitch in [-theta_max, theta_max]; None if none trims."""
    tilts = [
        r.u[8]
        for r in (trim_cruise(vehicle, v_mps, th) for th in np.linspace(-theta_max_rad, theta_max_rad, n))
        if r.ok
    ]
    return (min(tilts), max(tilts)) if tilts else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--params", default=None, help="aircraft parameter file (default params/aircraft.yaml)")
    ap.add_argument("--step", type=float, default=5.0, help="airspeed step of the printed rows, m/s")
    ap.add_argument(
        "--dv", type=float, default=0.5, help="airspeed step of the continuation, m/s (made a divisor of --step)"
    )
    ap.add_argument("--v-max", type=float, default=70.0, help="highest airspeed, m/s")
    ap.add_argument("--theta-max-deg", type=float, default=10.0, help="fuselage pitch range of the corridor, deg")
    ap.add_argument("--no-corridor", action="store_true", help="only the pitch-0 trims (faster)")
    a = ap.parse_args(argv)
    try:
        vehicle = load_vehicle(a.params)
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    w = vehicle.mass_kg * vehicle.g_mps2
    if not (a.step > 0.0 and a.dv > 0.0 and a.v_max > 0.0):
        print("error: --step, --dv and --v-max must be > 0", file=sys.stderr)
        return 2
    print(
        f"Transition corridor of the tandem tilt-wing, {vehicle.mass_kg:g} kg, level flight at 100 m (ISA), "
        f"fuselage pitch 0 (continuation in steps of {a.step / max(1, round(a.step / a.dv)):g} m/s)"
    )
    print(
        f"{'V m/s':>6} {'tilt deg':>9} {'T_front N':>10} {'T_rear N':>9} {'sum T/W':>8} "
        f"{'elev_f deg':>10} {'elev_r deg':>10} {'within limits':>13}  corridor tilt deg (pitch +-{a.theta_max_deg:g})"
    )
    per_row = max(1, round(a.step / a.dv))
    branch = trim_corridor(vehicle, a.v_max, a.step / per_row)
    rows = [r for k, r in enumerate(branch) if k % per_row == 0 or k == len(branch) - 1]
    for r in rows:
        v = r.v_mps
        cor = "" if a.no_corridor or v == 0.0 else corridor(vehicle, float(v), math.radians(a.theta_max_deg))
        cor_s = (
            ""
            if cor == ""
            else ("none" if cor is None else f"{math.degrees(cor[0]):5.1f} .. {math.degrees(cor[1]):5.1f}")
        )
        u = r.u
        print(
            f"{v:6.1f} {math.degrees(u[8]):9.2f} {u[0]:10.1f} {u[4]:9.1f} {u[:8].sum() / w:8.3f} "
            f"{math.degrees(u[10]):10.2f} {math.degrees(u[12]):10.2f} {'yes' if r.ok else 'NO':>13}  {cor_s}"
        )
    if branch[-1].v_mps < a.v_max - 1e-9:
        print(f"no continuous trim beyond {branch[-1].v_mps:g} m/s", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
