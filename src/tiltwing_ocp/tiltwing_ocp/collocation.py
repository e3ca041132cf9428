"""Direct collocation of the three-phase problem of sec:res:ocp (trapezoidal, equidistant grid).

Phases (i) accelerating climbing transition x_0 -> x_1, (ii) coordinated turn x_1 -> x_2,
(iii) decelerating sinking transition x_2 -> x_3, each on N equidistant nodes with its own
duration T_p; t_f = T_1 + T_2 + T_3 in [1, 300] s. All node states, controls and the durations are
NLP variables (scaled to order one). Constraints, each block named (so that a failed solve can
name the most violated one):
  defect      x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0, h = T_p / (N - 1)
  path        at every node: state_rate, f(x_k, u_k) within tab:Vars' rate bounds of the states;
              thrust, every propeller 0 <= T_i <= T_max (the mixed thrust variables); and the
              case extension's own (case 1: exact tracking of the reference model)
  interval    the case extension's constraints on the two nodes of each interval (cases 2a-2c:
              the forward filter's crossing of V_h/t, tiltwing_ocp.piloted)
  ctrl_rate   (u_{k+1} - u_k) / h within tab:Vars' rate bounds of the controls
  link        states and controls continuous across the phase boundaries
  v_c         v^C (eq:vc) at x_1, x_2, x_3
  t_f         1 s <= t_f <= 300 s
Simple bounds (tab:Vars values and the other boundary conditions) are IPOPT variable bounds.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import sim
from .bounds import ProblemSpec, check_feasible, thrust_mixer
from .dynamics import SymbolicModel

N_PHASES = 3
PHASE_NAMES = ["accelerating climbing transition", "coordinated turn", "decelerating sinking transition"]
X_SCALE = np.array([300.0, 300.0, 100.0, 0.5, 0.2, 1.0, 50.0, 5.0, 10.0, 0.3, 0.2, 0.2])
T_SCALE_S = 30.0


@dataclass
class Solution:
    """A solved (or failed) problem: status, cost, phase durations (s), time series."""

    case: str
    success: bool
    status: str
    iterations: int
    solve_s: float
    J: float
    phase_s: list
    t_s: np.ndarray
    x: np.ndarray  # (n, 12) aircraft states
    u: np.ndarray  # (n, n_controls)
    u15: np.ndarray  # (n, 15) the simulation's actuators
    control_names: list
    nodes: int
    worst: str = ""
    extra: dict = field(default_factory=dict)
    x_ext: np.ndarray | None = None  # (n, nx - 12) the case extension's states
    ext_names: list = field(default_factory=list)

    @property
    def t_f(self) -> float:
        return float(sum(self.phase_s))


class Transcription:
    """The NLP of one case on N nodes per phase for a vehicle and a ProblemSpec.

    The aircraft's 12 states and the 11 actuator controls of case 0 come first in the state and
    control vectors; a case extension ``ext`` (case 1: closed_loop.ClosedLoop) appends its own
    states and controls and supplies their dynamics, path constraints and initial conditions."""

    def __init__(self, model: SymbolicModel, spec: ProblemSpec, nodes: int, case: str = "0", ext=None) -> None:
        if nodes < 3:
            raise ValueError("nodes per phase must be >= 3")
        check_feasible(spec, N_PHASES)
        self.model, self.spec, self.N, self.case, self.ext = model, spec, int(nodes), case, ext
        # IPOPT's Hessian: "exact", or "limited-memory" (L-BFGS) where the case extension asks for
        # it (ext.hessian: the piloted cases, whose exact Hessian leaves the KKT system near singular)
        self.hessian = getattr(ext, "hessian", "exact")
        self.mix = thrust_mixer(model.vehicle)
        self.nx, self.nu = len(spec.states), len(spec.controls)
        self.x_scale = np.concatenate([X_SCALE, [max(abs(b.lo), abs(b.hi), 1e-3) for b in spec.states[12:]]])
        self.u_scale = np.array([max(abs(b.lo), abs(b.hi), 1e-3) for b in spec.controls])
        self._build()

    # ---- actuators of the simulation from the case-0 controls ---------------------------------
    def u15(self, u):
        """The 15 simulation actuators from the case-0 controls (bounds module docstring)."""
        M = self.mix
        if isinstance(u, np.ndarray):
            return np.concatenate([M @ u[:4], u[4:11]])
        return ca.vertcat(ca.mtimes(ca.DM(M), u[:4]), u[4:11])

    def _node_functions(self):
        """F(x, u) = dx/dt of the whole state and P(x, u) = path constraints at one node, with
        their bounds and names."""
        x = ca.SX.sym("x", self.nx)
        u = ca.SX.sym("u", self.nu)
        f = self.model.derivative(x[:12], self.u15(u), smooth=True)
        path = [("thrust", ca.mtimes(ca.DM(self.mix), u[:4]) / self.spec.thrust_max_n, 0.0, 1.0)]
        if self.ext is not None:
            f = ca.vertcat(f, self.ext.f(x, u, f))
            path += self.ext.path(x, u, f)
        rlo = np.array([b.rate_lo for b in self.spec.states])
        rhi = np.array([b.rate_hi for b in self.spec.states])
        idx = [i for i in range(self.nx) if math.isfinite(rlo[i]) and math.isfinite(rhi[i])]
        rs = np.maximum(np.abs(rlo[idx]), np.abs(rhi[idx]))
        path.insert(0, ("state_rate", f[idx] / rs, rlo[idx] / rs, rhi[idx] / rs))
        names, exprs, lo, hi = [], [], [], []
        for name, e, lo_e, h in path:
            n = e.shape[0]
            names += [f"{name}[{i}]" for i in range(n)]
            exprs.append(e)
            lo.append(np.broadcast_to(np.asarray(lo_e, float), (n,)))
            hi.append(np.broadcast_to(np.asarray(h, float), (n,)))
        F = ca.Function("F", [x, u], [f])
        P = ca.Function("P", [x, u], [ca.vertcat(*exprs)])
        return F, P, names, np.concatenate(lo), np.concatenate(hi)

    def _build(self) -> None:
        N, nx, nu, spec = self.N, self.nx, self.nu, self.spec
        T = ca.MX.sym("T", N_PHASES)
        Zx = [ca.MX.sym(f"zx{p}", nx, N) for p in range(N_PHASES)]
        Zu = [ca.MX.sym(f"zu{p}", nu, N) for p in range(N_PHASES)]
        self.w = ca.vertcat(T, *[ca.vec(z) for z in Zx], *[ca.vec(z) for z in Zu])
        cn = [b.name for b in spec.controls]
        self.w_names = (
            [f"T phase {p + 1}" for p in range(N_PHASES)]
            + [f"{b.name} phase {p + 1} node {k}" for p in range(N_PHASES) for k in range(N) for b in spec.states]
            + [f"{c} phase {p + 1} node {k}" for p in range(N_PHASES) for k in range(N) for c in cn]
        )
        sx, su = ca.DM(self.x_scale), ca.DM(self.u_scale)
        # variable bounds (scaled)
        lbx_s = np.array([b.lo for b in spec.states]) / self.x_scale
        ubx_s = np.array([b.hi for b in spec.states]) / self.x_scale
        lbu_s = np.array([b.lo for b in spec.controls]) / self.u_scale
        ubu_s = np.array([b.hi for b in spec.controls]) / self.u_scale
        LX = [np.tile(lbx_s[:, None], (1, N)) for _ in range(N_PHASES)]
        UX = [np.tile(ubx_s[:, None], (1, N)) for _ in range(N_PHASES)]
        names = [b.name for b in spec.states]
        node_of = [(0, 0), (0, N - 1), (1, N - 1), (2, N - 1)]
        for k, bc in enumerate(spec.boundary):
            p, j = node_of[k]
            for name, val in bc.items():
                if name == "v_c_mps":
                    continue
                i = names.index(name)
                LX[p][i, j] = UX[p][i, j] = val / self.x_scale[i]
        self.lbw = np.concatenate(
            [
                np.full(N_PHASES, spec.phase_lo_s / T_SCALE_S),
                *[m.ravel(order="F") for m in LX],
                *[np.tile(lbu_s[:, None], (1, N)).ravel(order="F") for _ in range(N_PHASES)],
            ]
        )
        self.ubw = np.concatenate(
            [
                np.full(N_PHASES, spec.tf_hi / T_SCALE_S),
                *[u.ravel(order="F") for u in UX],
                *[np.tile(ubu_s[:, None], (1, N)).ravel(order="F") for _ in range(N_PHASES)],
            ]
        )
        # constraints
        g, lbg, ubg, self.g_names = [], [], [], []

        def add(name, expr, lo, hi, entry_names=None):
            expr = ca.vec(expr)
            n = expr.shape[0]
            g.append(expr)
            lbg.append(np.broadcast_to(np.asarray(lo, float).ravel(order="F"), (n,)).copy())
            ubg.append(np.broadcast_to(np.asarray(hi, float).ravel(order="F"), (n,)).copy())
            self.g_names.extend([(name, entry_names[i] if entry_names else i) for i in range(n)])

        F, P, p_names, p_lo, p_hi = self._node_functions()
        f_map, p_map = F.map(N), P.map(N)
        ur = [i for i, b in enumerate(spec.controls) if math.isfinite(b.rate_lo) and math.isfinite(b.rate_hi)]
        rate_u_lo = np.array([spec.controls[i].rate_lo for i in ur])
        rate_u_hi = np.array([spec.controls[i].rate_hi for i in ur])
        rate_u_s = np.maximum(np.abs(rate_u_lo), np.abs(rate_u_hi))
        nur = len(ur)
        Xp, Up = [], []
        L = None
        if self.ext is not None and hasattr(self.ext, "lagrange"):
            xs, us = ca.SX.sym("x", nx), ca.SX.sym("u", nu)
            le = self.ext.lagrange(xs, us)
            L = None if le is None else ca.Function("L", [xs, us], [le]).map(N)
        J_int = ca.MX(0.0)
        i_map, items = None, []
        if self.ext is not None and hasattr(self.ext, "interval"):
            xa, xb, ua, ub = (ca.SX.sym(n, m) for n, m in (("xa", nx), ("xb", nx), ("ua", nu), ("ub", nu)))
            items = self.ext.interval(xa, xb, ua, ub)
        if i_map is None and items:
            i_names = [f"{n}[{j}]" for n, e, _, _ in items for j in range(e.shape[0])]
            i_lo = np.concatenate([np.broadcast_to(np.asarray(lo, float), (e.shape[0],)) for _, e, lo, _ in items])
            i_hi = np.concatenate([np.broadcast_to(np.asarray(hi, float), (e.shape[0],)) for _, e, _, hi in items])
            i_map = ca.Function("I", [xa, xb, ua, ub], [ca.vertcat(*[e for _, e, _, _ in items])]).map(N - 1)
        for p in range(N_PHASES):
            X = ca.repmat(sx, 1, N) * Zx[p]
            U = ca.repmat(su, 1, N) * Zu[p]
            Xp.append(X)
            Up.append(U)
            Fx = f_map(X, U)
            h = T[p] * T_SCALE_S / (N - 1)
            if L is not None:
                Lk = L(X, U)
                J_int = J_int + 0.5 * h * (ca.sum2(Lk[:, 1:]) + ca.sum2(Lk[:, :-1]))
            defect = X[:, 1:] - X[:, :-1] - 0.5 * h * (Fx[:, 1:] + Fx[:, :-1])
            add(
                f"defect phase {p + 1}",
                defect / ca.repmat(sx, 1, N - 1),
                0.0,
                0.0,
                [f"{names[i % nx]} node {i // nx}" for i in range(nx * (N - 1))],
            )
            add(
                f"path phase {p + 1}",
                p_map(X, U),
                np.tile(p_lo[:, None], (1, N)),
                np.tile(p_hi[:, None], (1, N)),
                [f"{p_names[i % len(p_names)]} node {i // len(p_names)}" for i in range(len(p_names) * N)],
            )
            if i_map is not None:  # the extension's constraints on each interval's two nodes
                add(
                    f"interval phase {p + 1}",
                    i_map(X[:, :-1], X[:, 1:], U[:, :-1], U[:, 1:]),
                    np.tile(i_lo[:, None], (1, N - 1)),
                    np.tile(i_hi[:, None], (1, N - 1)),
                    [
                        f"{i_names[i % len(i_names)]} interval {i // len(i_names)}"
                        for i in range(len(i_names) * (N - 1))
                    ],
                )
            du = (U[ur, 1:] - U[ur, :-1]) / h
            add(
                f"ctrl_rate phase {p + 1}",
                du / ca.repmat(ca.DM(rate_u_s), 1, N - 1),
                np.tile((rate_u_lo / rate_u_s)[:, None], (1, N - 1)),
                np.tile((rate_u_hi / rate_u_s)[:, None], (1, N - 1)),
                [f"{spec.controls[ur[i % nur]].name} interval {i // nur}" for i in range(nur * (N - 1))],
            )
        for p in range(N_PHASES - 1):
            add(f"link x phase {p + 1}-{p + 2}", Zx[p][:, -1] - Zx[p + 1][:, 0], 0.0, 0.0, names)
            add(
                f"link u phase {p + 1}-{p + 2}",
                Zu[p][:, -1] - Zu[p + 1][:, 0],
                0.0,
                0.0,
                [b.name for b in spec.controls],
            )
        node_x = [Xp[0][:, 0], Xp[0][:, -1], Xp[1][:, -1], Xp[2][:, -1]]
        for k, bc in enumerate(spec.boundary):
            if "v_c_mps" in bc:
                vc = self.model.v_c(node_x[k][:12])
                add(f"v_c x_{k}", (vc - ca.DM(bc["v_c_mps"])) / 50.0, 0.0, 0.0, ["x", "y", "z"])
        if self.ext is not None:
            for name, e in self.ext.initial(Xp[0][:, 0], Up[0][:, 0]):
                add(name, e, 0.0, 0.0)
        tf = ca.sum1(T) * T_SCALE_S
        add("t_f", tf, spec.tf_lo, spec.tf_hi)
        self.g = ca.vertcat(*g)
        self.lbg, self.ubg = np.concatenate(lbg), np.concatenate(ubg)
        self.J = tf + J_int  # J = t_f (+ the case's running cost, trapezoidal on the same grid)
        self._unpack = ca.Function("unpack", [self.w], [T * T_SCALE_S, ca.horzcat(*Xp), ca.horzcat(*Up), self.J, J_int])

    # ---- initial guess ---------------------------------------------------------------------
    def guess(self, guess_T=(30.0, 15.0, 40.0)) -> np.ndarray:
        """Initial guess from the trim corridor (level trims at pitch 0, hover to 50 m/s): phase 1
        speeds 0 -> 50 m/s and climbs 30 -> 200 m, phase 2 turns at constant speed with the bank
        of the turn rate, phase 3 mirrors phase 1 at heading 90 deg. Controls are the trim of each
        speed projected on the case-0 controls."""
        N = self.N
        trims = [t for t in sim.trim_corridor(self.model.vehicle, 50.0) if t.ok]
        v_tab = np.array([t.v_mps for t in trims])
        u_tab = np.array([t.u for t in trims])
        th_tab = np.array([t.theta_rad for t in trims])
        pinv = np.linalg.pinv(self.mix)

        def ctrl(v):
            u15 = np.array([np.interp(v, v_tab, u_tab[:, j]) for j in range(15)])
            return np.concatenate([pinv @ u15[:8], u15[8:]]), float(np.interp(v, v_tab, th_tab))

        s = np.linspace(0.0, 1.0, N)
        X, U = np.zeros((N_PHASES, self.nx, N)), np.zeros((N_PHASES, self.nu, N))
        T0, T1, T2 = guess_T
        # phase 1
        v = 50.0 * s
        X[0, 0] = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * T0 / (N - 1))])
        X[0, 2] = -30.0 - 170.0 * s
        X[0, 6] = v
        # phase 2: turn radius from the speed and the time
        psi = 0.5 * math.pi * s
        rate = 0.5 * math.pi / T1
        R = 50.0 / rate
        x1 = X[0, 0, -1]
        X[1, 0] = x1 + R * np.sin(psi)
        X[1, 1] = R * (1.0 - np.cos(psi))
        X[1, 2] = -200.0
        X[1, 3] = math.atan(50.0 * rate / 9.81) * np.sin(math.pi * s)
        X[1, 5] = psi
        X[1, 6] = 50.0
        # phase 3
        v3 = 50.0 * (1.0 - s)
        X[2, 0] = X[1, 0, -1]
        X[2, 1] = X[1, 1, -1] + np.concatenate([[0.0], np.cumsum(0.5 * (v3[1:] + v3[:-1]) * T2 / (N - 1))])
        X[2, 2] = -200.0 + 170.0 * s
        X[2, 5] = 0.5 * math.pi
        X[2, 6] = v3
        for p, vv in enumerate((v, np.full(N, 50.0), v3)):
            for k in range(N):
                U[p, :11, k], X[p, 4, k] = ctrl(vv[k])
        X[:, 4] = 0.0  # the boundary conditions fix theta = 0 at x_0; trims are at 0
        if self.ext is not None:
            self.ext.guess(X, U)
        return self.pack(guess_T, X, U)

    def pack(self, T, X, U) -> np.ndarray:
        """NLP vector (scaled, clipped to the bounds) of phase durations T (3, s), states X
        (3 x nx x N) and controls U (3 x nu x N)."""
        zx = [(X[p] / self.x_scale[:, None]).ravel(order="F") for p in range(N_PHASES)]
        zu = [(U[p] / self.u_scale[:, None]).ravel(order="F") for p in range(N_PHASES)]
        w0 = np.concatenate([np.asarray(T, float) / T_SCALE_S, *zx, *zu])
        return np.clip(w0, self.lbw, self.ubw)

    def guess_from(self, sol: Solution) -> np.ndarray:
        """Warm start from another solution of the same case (any grid): its states and controls
        interpolated linearly in each phase's normalised time, its phase durations."""
        n_old = sol.nodes
        s_old, s_new = np.linspace(0.0, 1.0, n_old), np.linspace(0.0, 1.0, self.N)
        X, U = np.zeros((N_PHASES, self.nx, self.N)), np.zeros((N_PHASES, self.nu, self.N))
        xs = np.column_stack([sol.x, sol.x_ext]) if sol.x_ext is not None else sol.x
        for p in range(N_PHASES):
            seg = slice(p * n_old, (p + 1) * n_old)
            for i in range(self.nx):
                X[p, i] = np.interp(s_new, s_old, xs[seg, i])
            for i in range(self.nu):
                U[p, i] = np.interp(s_new, s_old, sol.u[seg, i])
        return self.pack(sol.phase_s, X, U)

    # ---- solve -----------------------------------------------------------------------------
    def solve(self, w0=None, max_iter: int = 3000, print_every: int = 25, verbose: bool = True) -> Solution:
        """IPOPT (MUMPS) from w0 (default: guess()); one progress line every print_every iterations."""
        nlp = {"x": self.w, "f": self.J / T_SCALE_S, "g": self.g}
        opts = {
            "ipopt.max_iter": int(max_iter),
            "ipopt.tol": 1e-6,
            "ipopt.acceptable_tol": 1e-4,
            "ipopt.print_level": 5 if verbose else 0,
            "ipopt.print_frequency_iter": int(print_every),
            "ipopt.mu_strategy": "adaptive",
            "ipopt.sb": "yes",
            "print_time": False,
        }
        if self.hessian != "exact":
            opts["ipopt.hessian_approximation"] = self.hessian
        opts.update(getattr(self.ext, "ipopt_options", {}))
        solver = ca.nlpsol("ocp", "ipopt", nlp, opts)
        w0 = self.guess() if w0 is None else w0
        t0, c0 = time.perf_counter(), time.process_time()
        res = solver(x0=w0, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg)
        solve_s, cpu_s = time.perf_counter() - t0, time.process_time() - c0
        st = solver.stats()
        status = str(st.get("return_status", "?"))
        success = bool(st.get("success", False)) or status == "Solved_To_Acceptable_Level"
        w = np.asarray(res["x"]).ravel()
        self.w_opt = w
        sol = self._solution(w, status, success, int(st.get("iter_count", -1)), solve_s)
        sol.extra["solve_cpu_s"] = cpu_s  # this process's CPU time: comparable on a shared machine
        sol.extra["J_integral"] = sol.J - sol.t_f
        return sol

    def most_violated(self, w) -> str:
        """Name, entry and amount of the most violated constraint or variable bound at w."""
        gv = np.asarray(ca.Function("g", [self.w], [self.g])(w)).ravel()
        vg = np.maximum(self.lbg - gv, gv - self.ubg)
        vw = np.maximum(self.lbw - w, w - self.ubw)
        i, j = int(np.argmax(vg)), int(np.argmax(vw))
        if vg[i] >= vw[j]:
            name, e = self.g_names[i]
            return f"{name} [entry {e}]: value {gv[i]:.4g} outside [{self.lbg[i]:.4g}, {self.ubg[i]:.4g}] (scaled) by {vg[i]:.3g}"
        return f"variable bound {self.w_names[j]}: value {w[j]:.4g} outside [{self.lbw[j]:.4g}, {self.ubw[j]:.4g}] (scaled) by {vw[j]:.3g}"

    def _solution(self, w, status, success, iters, solve_s) -> Solution:
        T, X, U, J, J_int = (np.asarray(a) for a in self._unpack(w))
        T = T.ravel()
        N = self.N
        t = np.concatenate([sum(T[:p]) + np.linspace(0.0, T[p], N) for p in range(N_PHASES)])
        u = U.T
        u15 = np.array([self.u15(row) for row in u])
        xt = X.T
        return Solution(
            case=self.case,
            success=success,
            status=status,
            iterations=iters,
            solve_s=solve_s,
            J=float(np.ravel(J)[0]),
            phase_s=[float(v) for v in T],
            t_s=t,
            x=xt[:, :12],
            x_ext=xt[:, 12:] if self.nx > 12 else None,
            ext_names=[b.name for b in self.spec.states[12:]],
            u=u,
            u15=u15,
            control_names=[b.name for b in self.spec.controls],
            nodes=N,
            worst="" if success else self.most_violated(w),
        )
