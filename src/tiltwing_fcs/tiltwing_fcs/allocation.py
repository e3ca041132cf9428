"""Control allocation of the pseudo-controls onto thrusts, elevons and air brake (sec:fdm, fig:cascade).

Pseudo-controls nu = [f_x, f_z (N), m_x, m_y, m_z (N m)] in the body frame B. The allocated
actuators are the 8 thrusts, 4 elevons and the air brake (13 of the 15 entries of u, layout in
tiltwing_common.actuator_layout); the tilt is commanded by feedback (tilt_control), not allocated.

Problem per step (B: effectiveness d nu / d u at the linearisation point u_lin, 5 x 13):

    min_u  || W (B (u - u_lin) - dnu) ||^2  +  || W_p (u - u_pref) / range ||^2
    s.t.   max(lo, u_prev - rate dt) <= u <= min(hi, u_prev + rate dt)

with dnu the demanded change of nu, u_prev the last command (per-step rate bound), u_pref the
preferred setting and W = diag(priority weight / nu scale). The QP is solved in the scaled variables
s = (u - lo) / (hi - lo) in [0, 1] (OSQP's tolerances are absolute: mixing newtons and radians
ruins its accuracy), rows scaled by nu_scale.

Axis priority (which axis gives first when the demand is infeasible): the weights differ by about
an order of magnitude per level, so the least-squares residual lands on the lowest level first:
  1. roll and pitch moments m_x, m_y (attitude stability)   weight 100
  2. vertical force f_z (height)                            weight 30
  3. yaw moment m_z (heading)                               weight 10
  4. forward force f_x (speed)                              weight 1   <- gives first
(defaults; params/controller.yaml alloc.priority_weights = [f_x, f_z, m_x, m_y, m_z]).
Preferred setting: thrusts at their common mean (spreads load evenly over the 8 propellers),
elevons and air brake at 0 (the air brake is used only where thrust cannot reduce f_x).

Solved form (OSQP, set up once): variables x = [s (13), r (5)] with the scaled residual
r = (B (u - u_lin) - dnu) / nu_scale as explicit variables, so P = diag(W_p^2, W^2) is constant and
the equality rows M s - r = c hold to OSQP's tolerance whatever the priority weights (weights are
normalised to the smallest, = 1). Each step updates only the M block of A (in place, fixed dense
pattern), q, l and u, and warm-starts from the last solution. If OSQP does not report "solved"
(for example max_iter reached), the fallback is the unconstrained minimiser of the same objective
(regularised weighted pseudo-inverse) clipped to the bounds, flagged SOLVER_FALLBACK.
solve() is prepare (compiled, allocation_kernels), solve_prepared (OSQP, fallback) and finish
(compiled); the controller's compiled step calls prepare and finish itself (prepare_args,
finish_args, finish_tols: the arrays they work on) and solve_prepared between them.
"""

from __future__ import annotations

import math
import signal
import time
from dataclasses import dataclass

import numpy as np
import osqp
import scipy.sparse as sp

from tiltwing_common.private_api import osqp_extension

from .allocation_kernels import finish, prepare, warm_up

SOLVER_SOLVED, SOLVER_FALLBACK, SOLVER_ERROR = 0, 1, 2  # tiltwing_msgs/ControllerStatus
N_NU = 5


@dataclass
class AllocationResult:
    """Allocated actuator commands u (physical units, 13 entries) and solver diagnostics."""

    u: np.ndarray
    dnu_achieved: np.ndarray  # B (u - u_lin), the change of nu the model predicts, N / N m
    residual_norm: float  # || W (B (u - u_lin) - dnu) ||, dimensionless
    status: int  # SOLVER_*
    status_text: str
    iterations: int
    solve_time_s: float  # wall time of the solve (OSQP's own solve time, or fallback)
    at_position_limit: np.ndarray  # bool per variable
    at_rate_limit: np.ndarray  # bool per variable


@dataclass
class AllocatorConfig:
    """Bounds (physical units per variable), weights and OSQP settings of the allocation QP."""

    lo: np.ndarray
    hi: np.ndarray
    rate_max: np.ndarray  # per second
    nu_scale: np.ndarray  # 5 row scales, N and N m
    priority_weights: np.ndarray  # 5, dimensionless (see module docstring)
    pref_weights: np.ndarray  # per variable, dimensionless
    eps_abs: float = 1e-5
    eps_rel: float = 1e-5
    max_iter: int = 4000
    rho: float = 0.1
    check_termination: int = 25  # iterations between OSQP's termination checks


class Allocator:
    """The allocation QP of the module docstring, built once, updated in place each step."""

    def __init__(self, cfg: AllocatorConfig, dt_s: float):
        self.cfg = cfg
        self.dt = float(dt_s)
        self.lo = np.asarray(cfg.lo, float)
        self.hi = np.asarray(cfg.hi, float)
        self.range = self.hi - self.lo
        if np.any(self.range <= 0.0):
            raise ValueError("allocation: every actuator needs hi > lo")
        self.n = self.lo.size
        self.rate_step = np.asarray(cfg.rate_max, float) * self.dt
        self.nu_scale = np.asarray(cfg.nu_scale, float)
        self._m_scale = self.range[None, :] / self.nu_scale[:, None]
        w = np.asarray(cfg.priority_weights, float)
        self.w_nu = w / self.nu_scale  # residual weight in physical units
        self.w_r2 = (w / w.min()) ** 2  # residual weight of the scaled residual
        self.wp2 = (np.asarray(cfg.pref_weights, float) / w.min()) ** 2
        if np.any(self.wp2 <= 0.0):
            raise ValueError("allocation: preferred-setting weights must be > 0 (keeps P definite)")
        n, m = self.n, N_NU
        # variables x = [s (n, scaled actuators), r (5, scaled residual)]; rows: M s - r = c, box on s
        self._p_diag = np.concatenate((self.wp2, self.w_r2))
        a_dense = np.zeros((m + n, n + m))
        a_dense[:m, :n] = 1.0  # pattern of M (dense, updated in place)
        a_dense[:m, n:] = -np.eye(m)
        a_dense[m:, :n] = np.eye(n)
        A = sp.csc_matrix(a_dense)
        # positions of M's entries in A's CSC data (column-major, rows 0..m-1 first in each column)
        self._m_idx = np.concatenate([A.indptr[j] + np.arange(m) for j in range(n)])
        self._a_data = A.data.copy()
        # column j of A holds M[:, j] then its box row: M^T is a strided view of the CSC data
        self._a_mt = self._a_data[: n * (m + 1)].reshape(n, m + 1)[:, :m]
        if not np.array_equal(self._m_idx, (np.arange(n)[:, None] * (m + 1) + np.arange(m)).ravel()):
            raise RuntimeError("allocation: unexpected CSC layout of the constraint matrix")
        self._l = np.zeros(m + n)
        self._u = np.zeros(m + n)
        self._q = np.zeros(n + m)
        # per-step work arrays and constants (no allocation in solve beyond the returned result)
        self._m_scale_t = np.ascontiguousarray(self._m_scale.T)
        self._inv_range = 1.0 / self.range
        self._neg_wp2 = -self.wp2
        tol = 1e-6 * self.range
        self._lo_tol, self._hi_tol, self._tol = self.lo + tol, self.hi - tol, tol
        self._blo, self._bhi = np.empty(n), np.empty(n)
        # the arrays prepare() writes into and finish() reads, in their argument order after the
        # step's data (allocation_kernels)
        self.prepare_args = (
            self.lo, self.hi, self._inv_range, self.rate_step, self.nu_scale, self._m_scale_t, self._neg_wp2,
            self._a_mt, self._l, self._u, self._q, self._blo, self._bhi,
        )  # fmt: skip
        self.finish_args = (self.range, self.lo, self._blo, self._bhi)
        self.finish_tols = (self.w_nu, self._lo_tol, self._hi_tol, self._tol)
        warm_up()  # compiled data preparation (allocation_kernels.py)
        self.solver = osqp.OSQP()
        self.solver.setup(
            P=sp.diags(self._p_diag, format="csc"),
            q=self._q,
            A=A,
            l=self._l,
            u=self._u + 1.0,
            eps_abs=cfg.eps_abs,
            eps_rel=cfg.eps_rel,
            max_iter=int(cfg.max_iter),
            rho=cfg.rho,
            check_termination=int(cfg.check_termination),
            polishing=False,
            warm_starting=True,
            verbose=False,
        )

    def pseudo_inverse(self, M: np.ndarray, c: np.ndarray, s_pref: np.ndarray) -> np.ndarray:
        """Unconstrained minimiser of the same objective in scaled variables (regularised weighted
        pseudo-inverse): s = s_pref + Wp^-2 M^T (M Wp^-2 M^T + W_r^-2)^-1 (c - M s_pref)."""
        mw = M / self.wp2[None, :]
        K = M @ mw.T
        K[np.diag_indices(N_NU)] += 1.0 / self.w_r2
        return s_pref + mw.T @ np.linalg.solve(K, c - M @ s_pref)

    def bounds(self, u_prev: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-step box in physical units: position limits intersected with the rate limits."""
        lo = np.maximum(self.lo, u_prev - self.rate_step)
        hi = np.minimum(self.hi, u_prev + self.rate_step)
        return np.minimum(lo, hi), np.maximum(lo, hi)

    def solve(
        self, B: np.ndarray, dnu: np.ndarray, u_lin: np.ndarray, u_prev: np.ndarray, u_pref: np.ndarray
    ) -> AllocationResult:
        """Allocate dnu (5, N / N m) with effectiveness B (5 x n) around u_lin (n); see module.
        The QP data are written in place into the arrays OSQP was set up with (compiled,
        allocation_kernels.prepare); the solution is read out by allocation_kernels.finish."""
        prepare(B, dnu, u_lin, u_prev, u_pref, *self.prepare_args)
        s, status, text, iters, t_solve = self.solve_prepared(u_prev, u_pref)
        u, dnu_ach, at_pos, at_rate, r_norm = finish(s, *self.finish_args, B, u_lin, dnu, *self.finish_tols)
        return AllocationResult(u, dnu_ach, r_norm, status, text, iters, t_solve, at_pos, at_rate)

    def solve_prepared(self, u_prev: np.ndarray, u_pref: np.ndarray) -> tuple:
        """Solve the QP whose data prepare() has written (solve(), or a caller that runs prepare
        itself with ``prepare_args``): (scaled solution s, status, status text, iterations,
        solve wall time in s); the fallback of the module docstring if OSQP does not solve it.
        finish() (with ``finish_args``, ``finish_tols``) turns s into the commands."""
        l_, u_, lo = self._l, self._u, self.lo
        t0 = time.perf_counter()
        s, ok, text, iters = self._osqp()
        t_solve = time.perf_counter() - t0
        status = SOLVER_SOLVED
        if not ok or not math.isfinite(float(s.sum())):
            t0 = time.perf_counter()
            sl, su = l_[N_NU:], u_[N_NU:]
            s_pref = (u_pref - lo) * self._inv_range
            s = np.clip(self.pseudo_inverse(self._a_mt.T, l_[:N_NU], s_pref), sl, su)
            t_solve += time.perf_counter() - t0
            status, text = SOLVER_FALLBACK, f"fallback (osqp: {text})"
            if not np.all(np.isfinite(s)):
                s = np.clip((u_prev - lo) / self.range, sl, su)
                status, text = SOLVER_ERROR, "no finite solution; last command held"
        return s, status, text, iters, t_solve

    def _osqp(self) -> tuple[np.ndarray, bool, str, int]:
        """Hand the in-place QP data to OSQP, solve (warm start): (x[:n], solved, status, iterations).
        Calls the extension's update/solve directly: the Python wrapper's copies, clipping to its
        infinity and result namespace cost more than the solve here (all data are finite);
        the private handle is taken in tiltwing_common.private_api."""
        ext = osqp_extension(self.solver)
        ext.update_data_vec(q=self._q, l=self._l, u=self._u)
        ext.update_data_mat(P_x=None, P_i=None, A_x=self._a_data, A_i=None)
        ext.solve()
        info = ext.info
        for _ in range(3):
            if info.status_val != osqp.SolverStatus.OSQP_SIGINT:
                break
            # OSQP holds its own Ctrl-C handler while it solves and swallows the signal: hand it on
            # to the process's handler (a campaign's stop request, rclpy's shutdown, or
            # KeyboardInterrupt) as if it had come a moment later, and solve the same QP again, so
            # that a Ctrl-C does not change the step it fell into
            signal.raise_signal(signal.SIGINT)
            ext.solve()
            info = ext.info
        return (
            ext.solution.x[: self.n].copy(),
            info.status_val == osqp.SolverStatus.OSQP_SOLVED,
            info.status,
            int(info.iter),
        )
