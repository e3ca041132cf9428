"""Each optimum re-flown in the simulation's in-process chain, and how close it comes.

Case 0: the optimal actuator history (linear between the nodes) is commanded to the
simulation's TiltwingModel at its own step (100 Hz, first-order actuators, RK4), open loop.
Case 1: the optimal reference input sigma_d is commanded to the simulation's controller
(tiltwing_fcs, through sim.run_closed_loop) flying the TiltwingModel; the heading input is
corrected by the controller's own turn-coordination offset, which the problem's heading input
already contains (closed_loop module docstring).

The report gives, at the optimum's phase ends, the simulated state against x_1, x_2, x_3
(r_z, v^C, phi, psi) and the largest deviation from the optimal trajectory. REPRODUCED_TOL says
when a re-flight counts as reproducing the optimum; one that does not is flagged, and its t_f
is not a result of the simulation.
"""

from __future__ import annotations

import math

import numpy as np

from . import sim
from .collocation import Solution
from .report import v_control_frame_np

# a re-flight reproduces the optimum if at every boundary node x_1..x_3 it is within these of the
# boundary condition: 5 m height, 2 m/s in v^C, 5 deg in roll and heading (a pilot's tolerance
# for "reached the segment", the same order as the mission report's segment checks)
REPRODUCED_TOL = {"r_n_z_m": 5.0, "v_c_mps": 2.0, "phi_rad": math.radians(5.0), "psi_rad": math.radians(5.0)}


def _interp_rows(t, t_nodes, rows):
    return np.array([np.interp(t, t_nodes, rows[:, j]) for j in range(rows.shape[1])]).T


def refly(sol: Solution, boundary: list[dict], dt_s: float = 0.01) -> dict:
    """Fly the optimum in the simulation (module docstring) and compare; a dict for the result file."""
    vehicle = sim.load_vehicle()
    t_nodes = _unique_times(sol.t_s)
    x0 = sol.x[0]
    reset = dict(
        r_n_m=tuple(x0[0:3]),
        euler_rad=tuple(x0[3:6]),
        v_b_mps=tuple(x0[6:9]),
        omega_b_radps=tuple(x0[9:12]),
        u=np.clip(sol.u15[0], *sim.actuator_limits(vehicle)[:2]),
    )
    t_f = sol.t_f
    note = ""
    try:
        if sol.case == "0":
            t, X = _fly_open_loop(vehicle, sol, reset, t_nodes, dt_s)
        elif sol.case == "1":
            t, X = _fly_closed_loop(vehicle, sol, reset, t_nodes, dt_s)
        elif sol.case in ("2a", "2b", "2c"):
            t, X = _fly_piloted(sol, reset, t_nodes, dt_s)
        else:
            return {"done": False, "note": f"no re-flight for case {sol.case}"}
    except sim.NonFiniteStateError as exc:
        return {"done": True, "reproduced": False, "note": f"simulation diverged: {exc}"}
    vc = v_control_frame_np(X)
    ends = np.cumsum(sol.phase_s)
    at = []
    reproduced = True
    for k, te in enumerate(ends, start=1):
        i = min(int(round(te / dt_s)), len(t) - 1)
        bc = boundary[k]
        d = {
            "t_s": float(t[i]),
            "r_n_z_m": float(X[i, 2] - bc["r_n_z_m"]),
            "v_c_mps": float(np.linalg.norm(vc[i] - np.asarray(bc["v_c_mps"]))),
            "phi_rad": float(X[i, 3] - bc["phi_rad"]),
            "psi_rad": float(_wrap(X[i, 5] - bc["psi_rad"])),
        }
        ok = all(abs(d[n]) <= tol for n, tol in REPRODUCED_TOL.items())
        d["within_tol"] = ok
        reproduced &= ok
        at.append(d)
    # deviation from the optimal trajectory over time
    x_opt = _interp_rows(t, t_nodes, _unique_rows(sol.t_s, sol.x))
    vc_opt = v_control_frame_np(x_opt)
    dev = {
        "position_m": float(np.max(np.linalg.norm(X[:, :3] - x_opt[:, :3], axis=1))),
        "v_c_mps": float(np.max(np.linalg.norm(vc - vc_opt, axis=1))),
        "phi_rad": float(np.max(np.abs(X[:, 3] - x_opt[:, 3]))),
        "psi_rad": float(np.max(np.abs(_wrap(X[:, 5] - x_opt[:, 5])))),
    }
    # how long the re-flight stays with the optimum: the first time it leaves the tolerances
    off = (
        (np.abs(X[:, 2] - x_opt[:, 2]) > REPRODUCED_TOL["r_n_z_m"])
        | (np.linalg.norm(vc - vc_opt, axis=1) > REPRODUCED_TOL["v_c_mps"])
        | (np.abs(X[:, 3] - x_opt[:, 3]) > REPRODUCED_TOL["phi_rad"])
        | (np.abs(_wrap(X[:, 5] - x_opt[:, 5])) > REPRODUCED_TOL["psi_rad"])
    )
    dev["follows_until_s"] = float(t[int(np.argmax(off))]) if off.any() else float(t[-1])
    if not reproduced:
        note = "NOT reproduced by the simulation: its t_f is the optimum's only, not a simulated result"
    return {
        "done": True,
        "reproduced": bool(reproduced),
        "tolerance": REPRODUCED_TOL,
        "t_f_s": t_f,
        "at_boundaries": at,
        "max_deviation": dev,
        "note": note,
        "series": {
            "t_s": t[::10].tolist(),
            "r_n_z_m": X[::10, 2].tolist(),
            "v_c_x_mps": vc[::10, 0].tolist(),
            "phi_rad": X[::10, 3].tolist(),
        },
    }


def solution_from_file(path: str) -> tuple[Solution, list]:
    """(Solution, boundary conditions) of a result file DIR/ocp_<case>.json, for a re-flight."""
    import json

    from .bounds import boundary_conditions
    from .dynamics import STATE_NAMES

    with open(path) as fh:
        r = json.load(fh)
    s = r["series"]
    names = list(s["controls"])
    ext = s.get("x_ext") or {}
    sol = Solution(
        case=r["case"],
        success=True,
        status=r["ipopt_status"],
        iterations=r["iterations"],
        solve_s=r["solve_s"],
        J=r["J"],
        phase_s=r["phase_s"],
        t_s=np.asarray(s["t_s"]),
        x=np.column_stack([s["x"][n] for n in STATE_NAMES]),
        u=np.column_stack([s["controls"][n] for n in names]),
        u15=np.asarray(s["actuators_15"]),
        control_names=names,
        nodes=r["nodes_per_phase"],
        x_ext=np.column_stack([ext[n] for n in ext]) if ext else None,
        ext_names=list(ext),
    )
    return sol, boundary_conditions()


def _fly_open_loop(vehicle, sol, reset, t_nodes, dt_s):
    model = sim.TiltwingModel(vehicle, dt_s)
    model.reset(**reset)
    u_rows = _unique_rows(sol.t_s, sol.u15)
    n = int(round(sol.t_f / dt_s))
    t, X = np.empty(n + 1), np.empty((n + 1, 12))
    t[0], X[0] = 0.0, model.x
    for k in range(n):
        model.step(_interp_rows(model.t_s + dt_s, t_nodes, u_rows))
        t[k + 1], X[k + 1] = model.t_s, model.x
    return t, X


def _fly_closed_loop(vehicle, sol, reset, t_nodes, dt_s):
    names = sol.control_names
    idx = [names.index(n) for n in ("vx_d", "vz_d", "phi_d", "theta_d", "psi_d")]
    d_rows = _unique_rows(sol.t_s, sol.u[:, idx])
    ctrl = sim.make_controller(vehicle, dt_s)

    def commander(t_s, y):
        vx, vz, phi, th, psi = _interp_rows(t_s, t_nodes, d_rows)
        return sim.FilterOutput(
            t_s=t_s, v_c_d_mps=np.array([vx, 0.0, vz]), euler_d_rad=np.array([phi, th, psi - ctrl.ref.psi_coord])
        )

    log = sim.run_closed_loop(commander, sol.t_f, controller=ctrl, vehicle=vehicle, dt_s=dt_s, reset=reset)
    X = np.column_stack([log["y.r_n_m"], log["y.euler_rad"], log["y.v_b_mps"], log["y.omega_b_radps"]])
    return log["t"], X


# the hand holds each position of the heave switch for at least this long (s): a pulse of the
# climb or sink rate (at most 4 m/s) moves the commanded height by at most 0.4 m
HEAVE_PULSE_S = 0.1


class TabulatedHand:
    """A recorded hand input: the optimum's inceptor history held on the active stick
    (HandInput.holding, MODE_POSITION through the grip). Deflections beyond the stick's +-1
    (case 2c's bound) are held at the stick's end.

    Between the nodes the problem knows only the nodes: its trapezoidal rule takes the command
    filter's input as linear between the nodes' conditioned (dead-zoned) deflections. The hand
    therefore holds, between two nodes, the deflection whose conditioned value is linear between
    theirs (the dead zone inverted, stick.dead_zone); a deflection linear between the nodes would
    give the filter less, the dead zone being convex on each side.

    The heave input is a three-position switch (-1, 0, +1; force_feedback.virtual_stick), the
    optimum's delta_h is continuous: the hand pulses the switch so that its mean follows the
    optimum's conditioned delta_h (first-order sigma-delta, a position held HEAVE_PULSE_S at a
    time). The altitude filter's climb rate is linear in it on each side of 0
    (altitude.climb_rate_command), so the commanded height follows the optimum's to about a
    pulse's 0.4 m."""

    def __init__(self, t_nodes, d_rows, dead_zone: float | None = None):
        w = sim.command_filter_params()["stick.dead_zone"] if dead_zone is None else float(dead_zone)
        d = np.clip(d_rows, -1.0, 1.0)
        self.w = w
        self.t, self.c = t_nodes, np.sign(d) * np.maximum(np.abs(d) - w, 0.0) / (1.0 - w)
        self._carry, self._dh, self._t_next = 0.0, 0.0, -math.inf

    def step(self, t_s, outputs):
        cx, cy, cz, ch = _interp_rows(t_s, self.t, self.c)
        dx, dy, dz = (float(np.sign(c) * (abs(c) * (1.0 - self.w) + self.w)) if c != 0.0 else 0.0 for c in (cx, cy, cz))
        if t_s >= self._t_next - 1e-9:
            self._dh = float(np.clip(np.round(self._carry + ch), -1.0, 1.0))
            self._carry += ch - self._dh
            self._t_next = t_s + HEAVE_PULSE_S
        return sim.HandInput.holding(dx, dy, dz, self._dh)


def _fly_piloted(sol, reset, t_nodes, dt_s):
    """Cases 2a-2c: the inceptor history through the piloted chain (sim.fly: pilot -> active
    stick with its cue laws -> command filter -> controller -> model, params/ files)."""
    names = sol.control_names
    idx = [names.index(f"delta_{i}") for i in ("x", "y", "z", "h")]
    pilot = TabulatedHand(t_nodes, _unique_rows(sol.t_s, sol.u[:, idx]))
    log = sim.fly(pilot, sol.t_f, dt_s=dt_s, reset=reset)
    X = np.column_stack([log["y.r_n_m"], log["y.euler_rad"], log["y.v_b_mps"], log["y.omega_b_radps"]])
    return log["t"], X


def _unique_times(t):
    """Node times with the duplicated phase-boundary nodes dropped (np.interp needs increasing t)."""
    keep = np.r_[True, np.diff(t) > 1e-12]
    return t[keep]


def _unique_rows(t, rows):
    keep = np.r_[True, np.diff(t) > 1e-12]
    return rows[keep]


def _wrap(a):
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi
