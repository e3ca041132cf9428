"""Cases 2a, 2b, 2c of sec:res:ocp: the piloted aircraft, inceptors as the controls.

The command filter of sec:pilotcontrol (tiltwing_fcs.command_filter) and the force-feedback cue
laws (force_feedback.cue_laws, tab:ffb) written once symbolically, from the same parameter files
(params/command_filter.yaml, params/force_feedback.yaml, read through ``sim``), in front of the
case-1 closed loop (closed_loop.ClosedLoop: reference models, exact tracking, feasible
allocation). Controls: the 11 actuators of case 0 (the allocation's freedom, as in case 1) and
the inceptors delta_x, delta_y, delta_z, delta_h with tab:Vars' bounds (+-1, +-2 for case 2c as
its caption says) and rate bounds (+-10 /s). The reference models' desired values are no
longer controls: they are the filter's outputs (v^C_x,d, v^C_z,d, phi_d, theta_d = 0, psi_d).

States after the aircraft's 12 and case 1's 10 reference states (all SI, frame C of eq:vc):

    psi_coord      turn coordination of the heading reference (reference_model, sec:refmodel)
    v_x_d          forward filter, eq:hover_damping (m/s)
    h_com          altitude filter's commanded height (m, up)
    v_y_d          lateral filter's hover-damped sideward velocity (m/s)
    trc_v_f        TRC reference model output (m/s), eq:trc_filter
    trc_i          TRC integral (m)
    psi_p          yaw filter's heading psi'_d (rad)

Smooth stand-ins where the simulation is not smooth (each width a module constant; the largest
difference from the simulation's own functions, at random inputs, is measured by
``check_filter_against_simulation`` and written in docs/ocp.md):

* the stick conditioning's low-pass (tau = stick.tau_s = 0.1 s) is left out: the filter takes the
  dead-zoned deflection directly. Its time constant is a fraction of the grid's spacing (0.3 to
  0.7 s at 60 nodes per phase), where the trapezoidal rule would ring on it instead of
  smoothing, and a 0.1 s lag is below what the optimum's timing resolves; the inceptors' rate
  bound (10 /s) already keeps the input from jumping;
* dead zone of the stick (|delta| <= d -> 0): the two ramps max(+-delta - d, 0) as
  sp(x) = (x + sqrt(x^2 + EPS_DZ^2)) / 2;
* |x| in the sign-dependent gains (forward acceleration vdot_max / vdot_min, climb / sink rate) as
  sqrt(x^2 + EPS_ABS^2) - EPS_ABS;
* clip, min, max (funnels [.]_0^1, rate limits, the stick's +-1 for case 2c's doubled bound) as
  smooth min/max, (a + b -+ sqrt((a - b)^2 + eps^2)) / 2, each with its own width;
* the phase switches (the turn rate's v^C_x > V_h/t, the lateral cue's v^C_x > V_h/t, the sign of
  the commanded acceleration with its dead band) as tanh steps of width EPS_SWITCH_MPS (speed)
  and EPS_SIGN_MPS2 (acceleration). The sign's width, 0.1 m/s^2 (twice the cue's dead band of
  0.05 m/s^2), is wider than the other steps: with 0.02 m/s^2 case 2c's cost jumps between
  (delta_x - 1)^2 and (delta_x + 1)^2 wherever the optimum holds its speed inside the cue's speed
  band, and IPOPT wandered without reaching its acceptable level (docs/ocp.md);
* hover damping's switch r > V_h/t as a narrower tanh step (EPS_HOVER_MPS = 0.25 m/s) centred
  two widths above V_h/t, so the damped branch holds to 98 % at V_h/t and the undamped rate is
  reached (98 %) 1 m/s above it. A step centred on V_h/t gives half the undamped rate at V_h/t:
  an optimum then crossed V_h/t with a stick below the threshold delta_th, which the
  simulation's sharp switch holds in hover (its equilibrium K_eff delta / K_zeta below V_h/t),
  so its re-flight never left the hover. With the shifted step, crossing needs a damped rate
  above 0 at V_h/t as in the simulation; between V_h/t and V_h/t + 1 m/s the problem is still
  partly damped where the simulation is not (more decelerating there, on the way down);
* the step alone is not enough on the grid: an interval of about 1 s can take v^C_x,d from below
  V_h/t to above it at once (the trapezoidal rule averaging the damped rate at one node with the
  undamped rate at the next) while the stick at the next node is already below delta_th, and the
  simulation, flying the stick interpolated between the nodes, stays at the damped equilibrium.
  A constraint on each interval (``interval``) therefore keeps the forward command
  K_eff delta = eta delta_x,c vdot_max at both nodes of an interval that crosses V_h/t upwards
  at least K_zeta (V_h/t + CROSS_DV_MPS), the command whose damped equilibrium lies 3 m/s above
  V_h/t (0.93 of the stick past the dead zone): the simulation's damped branch approaches its
  equilibrium with the time constant 1 / (K_omega K_zeta) = 0.95 s, so from 7.5 m/s it passes
  V_h/t within about 0.6 s, inside the interval, as the stick between the nodes is as high. With
  the equilibrium only 5 % above V_h/t the simulation, 0.24 m/s short of V_h/t when the stick
  fell back after the interval, stayed in hover. "Crosses upwards" is the product of two tanh steps (EPS_CROSS_MPS), v_a below and v_b
  above V_h/t; the decelerating crossing (downwards) is left free.

Parts of the simulation that are bounds here instead of clips (the problem's trajectories keep
them inactive, where the simulation and the problem agree): the commanded height h_com within
h +- h_err_max (the simulation clips h_com onto that band), the TRC integral within
|K_I i| <= vdot_y_max (the simulation clips it), the heading reference's total rate (model plus
coordination) within the psi rate bound (the simulation clips the coordination rate). Idle in
the problem (shown by the bounds, not modelled): the v^C_z,d and vdot^C_z,d clips (|K_h 10 m| =
5 m/s and |K_hdot| (4 + 5) m/s < 5 m/s^2), the v^C_y,d clip (its equilibrium is at most
a_y,hover / K_zeta,vy = v_y,max), the forward filter's V_max (70 m/s, never reached) and the
position hold (off in params/command_filter.yaml). Still air: the wind-correction angle beta^K is
0, so psi_d = psi'_d. v^C_y is not a tracked channel (as case 1): the TRC sees the aircraft's
v^C_y. The reference models are case 1's PT2 stand-ins without the filter's feed-forward
sigma_dot_d (closed_loop module docstring).

Cost: J_2a = t_f (solved as t_f + EPS_2A integral sum_i delta_i^2, below); J_2b = J_2c = t_f + integral sum_i (delta_i - delta_0,i)^2, i in x, y, z, h,
with delta_0 = 0 for 2b and the cue laws' zero point for 2c (delta_0,x from v^C_x and the
commanded forward acceleration, delta_0,y from phi and v^C_x, delta_0,z = delta_0,h = 0, as
force_feedback.cue_laws). In 2c the filter sees the deflection clipped to +-1 (the simulation's
stick conditioning clips it); the doubled bound therefore only lets the optimum sit beyond the
stick's end where the penalty is smaller, which it never is (|delta_0| <= 1).

Case 2a's regularisation (a departure from the paper's J_2a = t_f): with J = t_f alone the
inceptors have directions without effect on J or the constraints (a stick inside its dead zone,
the yaw stick above V_h/t where its fade is 0), the KKT matrix is near singular and IPOPT does not converge (docs/
ocp.md). IPOPT therefore minimises t_f + EPS_2A integral sum_i delta_i^2 dt, i in x, y, z, h
(case 2b's integral with weight EPS_2A); the result reports J_2a = t_f and the regularisation
term apart. For global optima, t_f(eps) + eps I(eps) <= t_f(0) + eps I(0) bounds the change of
t_f by eps I(0) <= eps 4 t_f (|delta_i| <= 1): 0.4 % for eps = 1e-3; solving with two epsilons
measures it (docs/ocp.md).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from . import sim
from .bounds import Bound, ProblemSpec
from .closed_loop import CHANNELS, ClosedLoop

G = 9.80665
EPS_DZ = 0.02  # dead-zone corner width (deflection, 1)
EPS_ABS = 0.02  # |delta| in the sign-dependent gains (deflection, 1)
EPS_SAT = 0.02  # funnels [x]_0^1 (1) and the stick's +-1 clip (deflection, 1)
EPS_SWITCH_MPS = 0.5  # phase switches at V_h/t (m/s): tanh width
# hover damping's switch at V_h/t (m/s): a narrower tanh, centred HOVER_SHIFT widths above V_h/t so
# that at V_h/t itself the damped branch holds (98 %): crossing V_h/t then needs what the
# simulation's sharp switch needs, a damped rate above 0 there (module docstring)
EPS_HOVER_MPS = 0.25
HOVER_SHIFT = 2.0
# an interval whose v^C_x,d crosses V_h/t upwards keeps the forward command at both its nodes at
# least the damped branch's equilibrium command at V_h/t + CROSS_DV_MPS (m/s; module docstring)
CROSS_DV_MPS = 3.0
EPS_CROSS_MPS = 0.25  # the crossing's tanh steps (m/s)
EPS_SIGN_MPS2 = 0.1  # sign of the commanded forward acceleration around its dead band (m/s^2), docstring
EPS_RATE = 0.05  # rate limits of the forward and sideward filters (m/s^2)
EPS_SINK_MPS = 0.05  # floor of the sink-rate gain at the touchdown sink rate (m/s)
EPS_TURN_RADPS = 0.01  # turn-rate command's limit psi_dot_max (rad/s)
EPS_PHI_RAD = 0.02  # roll command limit phi_max (rad)
EPS_2A = 1e-3  # case 2a's regularisation weight (1/s): t_f changes by at most 0.4 % (docstring)
INCEPTORS = ("x", "y", "z", "h")
FILTER_STATES = ("psi_coord", "v_x_d", "h_com", "v_y_d", "trc_v_f", "trc_i", "psi_p")


# ---- smooth primitives (work on CasADi and on floats) ---------------------------------------------
def _sqrt(x):
    return ca.sqrt(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else math.sqrt(x)


def _tanh(x):
    return ca.tanh(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else math.tanh(x)


def _atan(x):
    return ca.atan(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else math.atan(x)


def sp(x, eps):
    """Smooth max(x, 0): (x + sqrt(x^2 + eps^2)) / 2."""
    return 0.5 * (x + _sqrt(x * x + eps * eps))


def smin(a, b, eps):
    return 0.5 * (a + b - _sqrt((a - b) * (a - b) + eps * eps))


def smax(a, b, eps):
    return 0.5 * (a + b + _sqrt((a - b) * (a - b) + eps * eps))


def sclip(x, lo, hi, eps):
    return smin(smax(x, lo, eps), hi, eps)


def sabs(x, eps):
    return _sqrt(x * x + eps * eps) - eps


def step(x, width):
    """Smooth Heaviside of x (> 0: 1) with a tanh of the given width."""
    return 0.5 * (1.0 + _tanh(x / width))


def sat01(x, eps=EPS_SAT):
    return sclip(x, 0.0, 1.0, eps)


# ---- parameters -----------------------------------------------------------------------------------
class FilterParams:
    """The command filter's and cue laws' parameters, SI, from params/command_filter.yaml and
    params/force_feedback.yaml (validated by their schemas, sim.command_filter_params and
    sim.cue_params), and the controller's turn coordination (params/controller.yaml)."""

    def __init__(self, cf: dict | None = None, cue=None, ctrl: dict | None = None) -> None:
        p = sim.command_filter_params() if cf is None else cf
        self.p = p
        self.cue = sim.cue_params() if cue is None else cue
        c = sim.controller_params() if ctrl is None else ctrl
        self.coord_v_min, self.coord_v_full = c["ref.coord_v_min_mps"], c["ref.coord_v_full_mps"]
        self.psi_rate_max = min(c["ref.att.rate_max_radps"][2], math.radians(15.0))
        self.dz_w, self.tau = p["stick.dead_zone"], p["stick.tau_s"]
        self.v_ht, self.v_tc, self.v_min = p["phase.v_ht_mps"], p["phase.v_tc_mps"], p["phase.v_min_mps"]
        self.v_max, self.h_f = p["phase.v_max_mps"], p["funnel.h_f_m"]
        self.vdot_max, self.vdot_min = p["forward.vdot_max_mps2"], p["forward.vdot_min_mps2"]
        self.k_omega_x, self.k_env = p["forward.k_omega"], p["forward.k_envelope"]
        self.k_zeta_x = self.vdot_max * p["forward.delta_th"] / self.v_ht
        self.a_hover, self.phi_turn = p["lateral.a_y_hover_max_mps2"], p["lateral.phi_turn_max_rad"]
        self.v_y_max, self.k_omega_y = p["lateral.v_y_max_mps"], p["lateral.k_omega"]
        self.k_zeta_y = self.a_hover / self.v_y_max
        self.trc_kp, self.trc_ki, self.trc_kff = p["lateral.trc_k_p"], p["lateral.trc_k_i"], p["lateral.trc_k_ff"]
        self.trc_tau, self.a_sd_max = p["lateral.trc_tau_s"], p["lateral.vdot_y_max_mps2"]
        self.hdot_max, self.hdot_min = p["altitude.hdot_max_mps"], p["altitude.hdot_min_mps"]
        self.k_h, self.k_hdot = p["altitude.k_h"], p["altitude.k_hdot"]
        self.decel_funnel, self.sink_td = p["altitude.decel_funnel_mps2"], p["altitude.sink_touchdown_mps"]
        self.h_err = p["altitude.h_err_max_m"]
        self.psi_dot_max, self.phi_max = p["yaw.psi_dot_max_radps"], p["limits.phi_max_rad"]
        if p["yaw.integrate_turn_rate"] or p["position_hold.enabled"]:
            raise ValueError("tiltwing_ocp.piloted models yaw.integrate_turn_rate = false and no position hold")


# ---- the filter's parts, smooth (each mirrors one function of tiltwing_fcs.command_filter) --------
def dead_zone_s(d, w):
    """conditioning.dead_zone: sign(d) max(|d| - w, 0) / (1 - w), smooth corners (EPS_DZ)."""
    return (sp(d - w, EPS_DZ) - sp(-d - w, EPS_DZ)) / (1.0 - w)


def stick_clip_s(d):
    """The conditioning's clip of the raw deflection to [-1, 1] (case 2c's doubled bound)."""
    return sclip(d, -1.0, 1.0, EPS_SAT)


def funnel_s(x, x_f):
    """funnel.funnel_eta: ([x / x_f]_0^1)^2."""
    s = sat01(x / x_f)
    return s * s


def forward_command_s(dx, eta, fp: FilterParams):
    """forward.forward_acceleration_command: eta (dx vdot_max, dx >= 0; -dx vdot_min, dx < 0)."""
    a, b = 0.5 * (fp.vdot_max - fp.vdot_min), 0.5 * (fp.vdot_max + fp.vdot_min)
    return eta * (a * dx + b * sabs(dx, EPS_ABS))


def forward_rate_s(dx, eta, v_x_d, fp: FilterParams):
    """d v^C_x,d/dt of the forward filter (eq:hover_damping with its envelope), m/s^2."""
    u = forward_command_s(dx, eta, fp)
    s = step(v_x_d - fp.v_ht - HOVER_SHIFT * EPS_HOVER_MPS, EPS_HOVER_MPS)
    rate = s * u + (1.0 - s) * fp.k_omega_x * (u - fp.k_zeta_x * v_x_d)
    hi = smin(fp.vdot_max, fp.k_env * (eta * fp.v_max - v_x_d), EPS_RATE)
    lo = smax(fp.vdot_min, fp.k_env * (eta * fp.v_min - v_x_d), EPS_RATE)
    return smax(smin(rate, hi, EPS_RATE), lo, EPS_RATE)  # as the simulation: lo wins above a funnel limit


def climb_rate_s(dh, eta_hat, vdot_x_d, fp: FilterParams):
    """altitude.climb_rate_command with eta_dec of the commanded deceleration, m/s (+ up)."""
    eta_dec = funnel_s(vdot_x_d - fp.vdot_min, fp.decel_funnel)
    k_neg = smax(-fp.hdot_min * eta_hat * eta_dec, fp.sink_td, EPS_SINK_MPS)
    return dh * 0.5 * (fp.hdot_max + k_neg) + sabs(dh, EPS_ABS) * 0.5 * (fp.hdot_max - k_neg)


def course_blend_s(v, fp: FilterParams):
    return sat01((v - fp.v_ht) / (fp.v_tc - fp.v_ht))


def lateral_s(dy, eta, v, fp: FilterParams):
    """(a_y,c, psi_dot_c, sideward acceleration) of the lateral filter (eq:phi_dot_turn)."""
    w = course_blend_s(v, fp)
    a_y_c = dy * ((1.0 - w) * fp.a_hover + w * G * math.tan(fp.phi_turn))
    on = step(v - fp.v_ht, EPS_SWITCH_MPS)
    psi_dot_c = on * sclip(a_y_c / smax(v, fp.v_ht, EPS_SWITCH_MPS), -fp.psi_dot_max, fp.psi_dot_max, EPS_TURN_RADPS)
    return a_y_c, psi_dot_c, eta * (a_y_c - psi_dot_c * v)


def yaw_fade_s(v, fp: FilterParams):
    s = sat01(1.0 - v / fp.v_ht)
    return s * s


def roll_command_s(a_trc, vdot_z_d, psi_dot_c, v, fp: FilterParams):
    """lateral.roll_command: phi_d (rad), limited to +-phi_max (smooth)."""
    phi = _atan(a_trc / (G - vdot_z_d)) + _atan(psi_dot_c * v / G)
    return sclip(phi, -fp.phi_max, fp.phi_max, EPS_PHI_RAD)


def cue_s(v, phi, vdot_cmd, fp: FilterParams):
    """(delta_0,x, delta_0,y) of force_feedback.cue_laws (tab:ffb), smooth; delta_0,z = 0."""
    c = fp.cue
    lo0, hi0, dv = c.v_ht_mps - c.capture_margin_mps, c.v_tc_mps + c.capture_margin_mps, c.dv_ffb_mps
    shape = sat01((v - lo0) / dv) * sat01((hi0 - v) / dv)
    db = c.accel_sign_deadband_mps2
    sgn = 0.5 * (_tanh((vdot_cmd - db) / EPS_SIGN_MPS2) + _tanh((vdot_cmd + db) / EPS_SIGN_MPS2))
    d0x = sgn * shape
    on = step(v - c.v_ht_mps, EPS_SWITCH_MPS)
    ramp = (sp(phi - c.phi_lim_rad, EPS_PHI_RAD) - sp(-phi - c.phi_lim_rad, EPS_PHI_RAD)) / (
        c.phi_max_rad - c.phi_lim_rad
    )
    return d0x, c.lat_sign * on * ramp


def _tracked_vc(x):
    phi, th, ub, vb, wb = x[3], x[4], x[6], x[7], x[8]
    cf, sf, ct, st = ca.cos(phi), ca.sin(phi), ca.cos(th), ca.sin(th)
    return ct * ub + sf * st * vb + cf * st * wb, cf * vb - sf * wb, -st * ub + sf * ct * vb + cf * ct * wb


class Piloted(ClosedLoop):
    """Case 2a/2b/2c extension of the collocation (module docstring).

    IPOPT runs with a limited-memory (L-BFGS) Hessian here: with the exact Hessian it needed a
    regularisation of 1e9-1e13 and stalled (docs/ocp.md, "Cases 2a-2c: solver status")."""

    hessian = "limited-memory"
    # L-BFGS brings the constraints down but not the dual infeasibility to IPOPT's 1e-6: a point
    # is accepted (status Solved_To_Acceptable_Level, said in the result) once for 10 iterations
    # the scaled constraint violation is below 1e-3 (0.3 m in position, 0.05 m/s in speed at the
    # scales of collocation.X_SCALE), the overall error below 0.1 and J changes by less than
    # 1e-5 relative
    ipopt_options = {
        "ipopt.acceptable_tol": 1e-1,
        "ipopt.acceptable_constr_viol_tol": 1e-3,
        "ipopt.acceptable_obj_change_tol": 1e-5,
        "ipopt.acceptable_iter": 10,
    }

    def __init__(
        self,
        case: str = "2a",
        params: dict | None = None,
        fp: FilterParams | None = None,
        eps_2a: float = EPS_2A,
        crossing: bool = True,
    ) -> None:
        if case not in ("2a", "2b", "2c"):
            raise ValueError(f"case {case}: not a piloted case")
        super().__init__(params)
        self.case = case
        self.eps_2a = float(eps_2a)
        self.crossing = bool(crossing)
        self.fp = FilterParams() if fp is None else fp
        self.d_lim = 2.0 if case == "2c" else 1.0
        self.n_ref = 2 * len(CHANNELS)

    # ---- variables ---------------------------------------------------------------------------
    def states(self) -> list[Bound]:
        fp = self.fp
        ti = fp.a_sd_max / fp.trc_ki if fp.trc_ki > 0 else 1e4
        ref = super().states()
        for b in ref:  # the heading reference within its physical range (also the NLP's scale)
            if b.name == "ref_psi":
                b.lo, b.hi = -2.0 * math.pi, 2.0 * math.pi
        return ref + [
            # angles and height within their physical ranges: the bounds also scale the NLP
            Bound("psi_coord", "rad", -2.0 * math.pi, 2.0 * math.pi),
            Bound("v_x_d", "m/s", fp.v_min, fp.v_max),
            Bound("h_com", "m", -50.0, 400.0),
            Bound("v_y_d", "m/s", -fp.v_y_max, fp.v_y_max),
            Bound("trc_v_f", "m/s", -fp.v_y_max, fp.v_y_max),
            Bound("trc_i", "m", -ti, ti),
            Bound("psi_p", "rad", -2.0 * math.pi, 2.0 * math.pi),
        ]

    def controls(self) -> list[Bound]:
        """tab:Vars' inceptor rows: +-1 (+-2 for the force-feedback case), +-10 /s."""
        return [Bound(f"delta_{i}", "1", -self.d_lim, self.d_lim, -10.0, 10.0) for i in INCEPTORS]

    def spec(self, vehicle) -> ProblemSpec:
        from .bounds import case0_spec

        s = case0_spec(vehicle)
        s.states = s.states + self.states()
        s.controls = s.controls + self.controls()
        return s

    def _i(self, name):
        return 12 + self.n_ref + FILTER_STATES.index(name)

    # ---- the filter's outputs at one node ----------------------------------------------------
    def outputs(self, x, u):
        """dict of the filter's signals at state x and controls u (symbolic)."""
        fp = self.fp
        X = {n: x[self._i(n)] for n in FILTER_STATES}
        v_cx, v_cy, v_cz = _tracked_vc(x)
        h = -x[2]
        eta = funnel_s(h, fp.h_f)
        raw = [u[11 + k] for k in range(4)]
        if self.d_lim > 1.0:
            raw = [stick_clip_s(r) for r in raw]
        cond_in = [dead_zone_s(r, fp.dz_w) for r in raw]
        dx, dy, dz, dh = cond_in
        vdot_x_d = forward_rate_s(dx, eta, X["v_x_d"], fp)
        hdot_com = climb_rate_s(dh, eta, vdot_x_d, fp)
        v_z_d = -fp.k_h * (X["h_com"] - h)
        vdot_z_d = -fp.k_hdot * (hdot_com + v_cz)
        a_y_c, psi_dot_c, sideward = lateral_s(dy, eta, v_cx, fp)
        v_y_rate = sclip(fp.k_omega_y * (sideward - fp.k_zeta_y * X["v_y_d"]), -fp.a_sd_max, fp.a_sd_max, EPS_RATE)
        w_fb = 1.0 - course_blend_s(v_cx, fp)
        e = X["trc_v_f"] - v_cy
        ff = fp.trc_kff * (X["v_y_d"] - X["trc_v_f"]) / fp.trc_tau
        a_trc = sclip(w_fb * (fp.trc_kp * e + fp.trc_ki * X["trc_i"]) + ff, -fp.a_sd_max, fp.a_sd_max, EPS_RATE)
        phi_d = roll_command_s(a_trc, vdot_z_d, psi_dot_c, v_cx, fp)
        psi_rate = fp.psi_dot_max * yaw_fade_s(v_cx, fp) * dz
        return {
            "cond_in": cond_in,
            "vdot_x_d": vdot_x_d,
            "hdot_com": hdot_com,
            "v_x_d": X["v_x_d"],
            "v_z_d": v_z_d,
            "v_y_rate": v_y_rate,
            "e": e,
            "w_fb": w_fb,
            "phi_d": phi_d,
            "psi_d": X["psi_p"],
            "psi_rate": psi_rate,
            "v_cx": v_cx,
        }

    def desired(self, x, u):
        o = self.outputs(x, u)
        return [o["v_x_d"], o["v_z_d"], o["phi_d"], 0.0, o["psi_d"]], o

    def coordination_rate(self, x):
        """d psi_coord/dt (reference_model.coordination_rate) from the roll and v_x references."""
        fp = self.fp
        vx, phi = x[12], x[16]
        w = sat01((vx - fp.coord_v_min) / (fp.coord_v_full - fp.coord_v_min))
        return w * G * ca.tan(phi) / smax(vx, fp.coord_v_min, EPS_SWITCH_MPS)

    # ---- the parts the collocation calls -------------------------------------------------------
    def f(self, x, u, f_aircraft):
        sdes, o = self.desired(x, u)
        fp = self.fp
        out = []
        for k, c in enumerate(CHANNELS):
            s, sd = x[12 + 2 * k], x[13 + 2 * k]
            w0, z = self.lim[c][6], self.lim[c][7]
            out += [sd, w0 * w0 * (sdes[k] - s) - 2.0 * z * w0 * sd]
        X = {n: x[self._i(n)] for n in FILTER_STATES}
        out.append(self.coordination_rate(x))
        out += [
            o["vdot_x_d"],
            o["hdot_com"],
            o["v_y_rate"],
            (X["v_y_d"] - X["trc_v_f"]) / fp.trc_tau,
            o["w_fb"] * o["e"],
            o["psi_rate"],
        ]
        return ca.vertcat(*out)

    def path(self, x, u, f):
        fp = self.fp
        ref = ca.vertcat(*[x[12 + 2 * k] for k in range(len(CHANNELS))])
        ref[4] = ref[4] + x[self._i("psi_coord")]
        scale = ca.DM([10.0, 5.0, 0.3, 0.2, 0.5])
        band = (x[self._i("h_com")] + x[2]) / fp.h_err
        total = (x[21] + self.coordination_rate(x)) / self.fp.psi_rate_max
        return [
            ("tracking", (self.tracked(x) - ref) / scale, 0.0, 0.0),
            ("h_com band", band, -1.0, 1.0),
            ("heading reference rate", total, -1.0, 1.0),
        ]

    def interval(self, xa, xb, ua, ub):
        """Constraints on an interval's two nodes (a, b): the forward filter's upward crossing of
        V_h/t keeps the forward command high (module docstring), as
        w (K_eff delta - K_zeta (V_h/t + CROSS_DV_MPS)) / vdot_max >= 0 at a and at b, w the
        smooth indicator of v^C_x,d,a < V_h/t < v^C_x,d,b. None without the crossing constraint
        (``coarse``)."""
        if not self.crossing:
            return []
        fp = self.fp
        i = self._i("v_x_d")
        w = step(xb[i] - fp.v_ht, EPS_CROSS_MPS) * step(fp.v_ht - xa[i], EPS_CROSS_MPS)
        need = fp.k_zeta_x * (fp.v_ht + CROSS_DV_MPS)
        out = []
        for x, u in ((xa, ua), (xb, ub)):
            raw = stick_clip_s(u[11]) if self.d_lim > 1.0 else u[11]
            cmd = forward_command_s(dead_zone_s(raw, fp.dz_w), funnel_s(-x[2], fp.h_f), fp)
            out.append(w * (cmd - need) / fp.vdot_max)
        return [("hover-damping crossing", ca.vertcat(*out), 0.0, ca.inf)]

    def coarse(self) -> Piloted:
        """The same case without the crossing constraint, for a coarse grid: on 8 nodes per phase
        (an interval of 8-10 s, about ten time constants of the damped forward filter) the
        trapezoidal step across V_h/t with the forward command above its threshold at both nodes
        puts v^C_x,d near 40 m/s after one interval, and IPOPT finds the problem locally
        infeasible (docs/ocp.md). A coarse point is a warm start and a test of the rest of the
        problem, not a result (its re-flight cannot follow a filter the grid does not resolve)."""
        c = Piloted(self.case, fp=self.fp, eps_2a=self.eps_2a, crossing=False)
        c.lim = self.lim
        return c

    def initial(self, x0, u0):
        """Controller and command filter reset to the aircraft at x_0 (Controller.reset,
        CommandFilter.reset): references at rest, no coordination offset, v^C_x,d = v^C_x, h_com = h, v_y,d = v_f = v^C_y, integral 0, psi'_d = psi."""
        i = self._i
        v_cx, v_cy, _ = _tracked_vc(x0)
        return [
            ("reference at rest x_0", ca.vertcat(*[x0[13 + 2 * k] for k in range(len(CHANNELS))])),
            (
                "command filter reset x_0",
                ca.vertcat(
                    x0[i("psi_coord")],
                    x0[i("v_x_d")] - v_cx,
                    (x0[i("h_com")] + x0[2]) / 10.0,
                    x0[i("v_y_d")] - v_cy,
                    x0[i("trc_v_f")] - v_cy,
                    x0[i("trc_i")],
                    x0[i("psi_p")] - x0[5],
                ),
            ),
        ]

    def lagrange(self, x, u):
        """The running cost of J_2b/J_2c: sum_i (delta_i - delta_0,i)^2; for 2a the regularisation
        EPS_2A sum_i delta_i^2 (module docstring; None if eps_2a is 0)."""
        d = [u[11 + k] for k in range(4)]
        if self.case == "2a":
            return None if self.eps_2a == 0.0 else self.eps_2a * sum(dk * dk for dk in d)
        d0 = [0.0, 0.0, 0.0, 0.0]
        if self.case == "2c":
            o = self.outputs(x, u)
            d0x, d0y = cue_s(o["v_cx"], x[3], o["vdot_x_d"], self.fp)
            d0 = [d0x, d0y, 0.0, 0.0]
        return sum((d[k] - d0[k]) ** 2 for k in range(4))

    def commanded(self, sol) -> dict:
        """The filter's commands and the stick's zero point at every node of a solution (numeric,
        for the result file and the figure): v^C_x,d (m/s), h_com (m), phi_d (rad), psi_d + the
        coordination offset (rad), vdot^C_x,d (m/s^2), delta_0,x and delta_0,y (1; 0 but for 2c)."""
        nx = 12 + len(self.states())
        xs, us = ca.SX.sym("x", nx), ca.SX.sym("u", 11 + 4)
        o = self.outputs(xs, us)
        d0x, d0y = cue_s(o["v_cx"], xs[3], o["vdot_x_d"], self.fp)
        if self.case != "2c":
            d0x, d0y = 0.0 * d0x, 0.0 * d0y
        F = ca.Function(
            "cmd",
            [xs, us],
            [o["v_x_d"], xs[self._i("h_com")], o["phi_d"], xs[20] + xs[self._i("psi_coord")], o["vdot_x_d"], d0x, d0y],
        )
        X = np.column_stack([sol.x, sol.x_ext])
        rows = np.array([[float(v) for v in F(X[k], sol.u[k])] for k in range(len(X))])
        keys = ("v_x_d_mps", "h_com_m", "phi_d_rad", "psi_ref_rad", "vdot_x_d_mps2", "delta_0_x", "delta_0_y")
        return {k: rows[:, j].tolist() for j, k in enumerate(keys)}

    # ---- initial guess -----------------------------------------------------------------------
    def guess(self, X, U) -> None:
        """Filter states and inceptors of an initial guess from its aircraft states (in place):
        the references as case 1's guess, v_x_d = v^C_x, h_com = h, heading filter = psi,
        inceptors 0 (sec:pilotcontrol: a centred stick holds the state) but for the forward
        stick of the accelerating transition, which is held at full deflection up to the first
        node above V_h/t, as the crossing constraint (``interval``) asks."""
        nref = self.n_ref
        Xc = X[:, : 12 + nref]
        Uc = np.zeros((U.shape[0], 11 + len(CHANNELS), U.shape[2]))
        Uc[:, :11] = U[:, :11]
        super().guess(Xc, Uc)
        X[:, : 12 + nref] = Xc
        self._fill_filter(X)
        U[:, 11:] = 0.0
        fp = self.fp
        below = np.flatnonzero(X[0, self._i("v_x_d")] <= fp.v_ht)
        last = min(int(below[-1]) + 1 if below.size else 0, U.shape[2] - 1)
        U[0, 11, : last + 1] = 1.0

    def _fill_filter(self, X) -> None:
        """Filter states from aircraft and reference states (in place): the heading reference's
        model part and psi'_d held at the initial heading (the yaw stick fades out at speed), the
        coordination offset the rest of the heading."""
        i = self._i
        psi0 = X[0, 5, 0]
        for p in range(X.shape[0]):
            X[p, i("v_x_d")] = X[p, 12]
            X[p, i("h_com")] = -X[p, 2]
            X[p, 20], X[p, 21] = psi0, 0.0
            X[p, i("psi_p")] = psi0
            X[p, i("psi_coord")] = X[p, 5] - psi0
            for n in ("v_y_d", "trc_v_f", "trc_i"):
                X[p, i(n)] = 0.0

    def guess_from_case1(self, tr, sol1) -> np.ndarray:
        """Warm start from a case-1 solution (any grid): aircraft and reference states
        interpolated onto tr's grid, the filter's states from them (_fill_filter: the heading
        reference's model part taken as the whole, the coordination offset the rest), the
        inceptors from the case-1 references' desired values: delta_x from the forward
        acceleration of sigma_d, delta_h from the climb, delta_y from the turn rate, delta_z 0."""
        from .collocation import N_PHASES

        fp = self.fp
        n_old, N = sol1.nodes, tr.N
        s_old, s_new = np.linspace(0.0, 1.0, n_old), np.linspace(0.0, 1.0, N)
        xs = np.column_stack([sol1.x, sol1.x_ext])
        X, U = np.zeros((N_PHASES, tr.nx, N)), np.zeros((N_PHASES, tr.nu, N))
        for p in range(N_PHASES):
            seg = slice(p * n_old, (p + 1) * n_old)
            for k in range(12 + self.n_ref):
                X[p, k] = np.interp(s_new, s_old, xs[seg, k])
            for k in range(11):
                U[p, k] = np.interp(s_new, s_old, sol1.u[seg, k])
            T = sol1.phase_s[p]
            dt = T / (N - 1)
            vx = X[p, 12]
            acc = np.gradient(vx, dt)
            dx = np.where(acc >= 0.0, acc / fp.vdot_max, acc / -fp.vdot_min)
            hdot = np.gradient(-X[p, 2], dt)
            dh = np.where(hdot >= 0.0, hdot / fp.hdot_max, hdot / -fp.hdot_min)
            psid = np.gradient(X[p, 5], dt)
            a_max = G * math.tan(fp.phi_turn)
            dy = psid * np.maximum(vx, fp.v_ht) / a_max
            for k, d in enumerate((dx, dy, np.zeros(N), dh)):
                U[p, 11 + k] = np.clip(d * 1.1, -1.0, 1.0)
        self._fill_filter(X)
        return tr.pack(sol1.phase_s, X, U)


# ---- the statements against the simulation --------------------------------------------------------
def check_filter_against_simulation(n: int = 300, seed: int = 2, fp: FilterParams | None = None) -> dict:
    """Largest difference of each smooth statement from the simulation's own function at n random
    inputs (the simulation's functions through sim): name -> (largest |difference|, largest
    |difference| away from the statement's switches, unit). A switch (a jump of the simulation's
    function) cannot be matched by a smooth stand-in next to it; "away" leaves out the inputs
    within 3 widths (EPS_SWITCH_MPS, EPS_SIGN_MPS2) of each switch."""
    fp = FilterParams() if fp is None else fp
    rng = np.random.default_rng(seed)
    S = sim.filter_functions()
    out = {}

    def worst(name, unit, fn_sim, fn_s, *ranges, near=()):
        m = m_away = 0.0
        for _ in range(n):
            args = [lo + (hi - lo) * rng.random() for lo, hi in ranges]
            d = abs(float(fn_sim(*args)) - float(fn_s(*args)))
            m = max(m, d)
            if not any(abs(args[i] - at) < band for i, at, band in near):
                m_away = max(m_away, d)
        out[name] = (m, m_away, unit)

    sw = 3.0 * EPS_SWITCH_MPS
    sg = 3.0 * EPS_SIGN_MPS2
    db = fp.cue.accel_sign_deadband_mps2

    worst(
        "dead zone",
        "1",
        lambda d: float(S["dead_zone"](d, fp.dz_w)),
        lambda d: dead_zone_s(d, fp.dz_w),
        (-1.0, 1.0),
    )
    worst("HAT funnel", "1", lambda h: S["funnel_eta"](h, fp.h_f), lambda h: funnel_s(h, fp.h_f), (0.0, 60.0))
    worst(
        "forward acceleration command",
        "m/s^2",
        lambda d, e: S["forward_acceleration_command"](d, e, fp.vdot_max, fp.vdot_min),
        lambda d, e: forward_command_s(d, e, fp),
        (-1.0, 1.0),
        (0.0, 1.0),
    )

    def fwd_sim(d, e, v):
        u = S["forward_acceleration_command"](d, e, fp.vdot_max, fp.vdot_min)
        r = S["hover_damping_rate"](v, u, fp.v_ht, fp.k_omega_x, fp.k_zeta_x)
        hi = min(fp.vdot_max, fp.k_env * (e * fp.v_max - v))
        lo = max(fp.vdot_min, fp.k_env * (e * fp.v_min - v))
        return max(min(r, hi), lo)

    worst(
        "forward filter rate (hover damping, envelope)",
        "m/s^2",
        fwd_sim,
        lambda d, e, v: forward_rate_s(d, e, v, fp),
        (-1.0, 1.0),
        (0.5, 1.0),
        (-5.0, 60.0),
        # the simulation's switch at V_h/t and the stand-in's step, 3 widths about V_h/t + 0.5 m/s
        near=((2, fp.v_ht + HOVER_SHIFT * EPS_HOVER_MPS, 3.0 * EPS_HOVER_MPS + HOVER_SHIFT * EPS_HOVER_MPS),),
    )

    def climb_sim(d, e, a):
        eta_dec = S["funnel_eta"](a - fp.vdot_min, fp.decel_funnel)
        return S["climb_rate_command"](d, e, eta_dec, fp.hdot_max, fp.hdot_min, fp.sink_td)

    worst(
        "climb-rate command",
        "m/s",
        climb_sim,
        lambda d, e, a: climb_rate_s(d, e, a, fp),
        (-1.0, 1.0),
        (0.0, 1.0),
        (-2.5, 5.0),
    )
    worst(
        "turn rate command psi_dot_c",
        "rad/s",
        lambda d, v: S["turn_rate_command"](
            d * S["lateral_effectiveness"](v, fp.a_hover, fp.phi_turn, fp.v_ht, fp.v_tc), v, fp.v_ht, fp.psi_dot_max
        ),
        lambda d, v: lateral_s(d, 1.0, v, fp)[1],
        (-1.0, 1.0),
        (0.0, 60.0),
        near=((1, fp.v_ht, sw),),
    )
    worst(
        "yaw-stick fade",
        "1",
        lambda v: S["yaw_fade"](v, fp.v_ht),
        lambda v: yaw_fade_s(v, fp),
        (-5.0, 60.0),
    )
    worst(
        "roll command phi_d",
        "rad",
        lambda a, z, r, v: S["roll_command"](a, z, r, v, fp.phi_max)[1],
        lambda a, z, r, v: roll_command_s(a, z, r, v, fp),
        (-5.0, 5.0),
        (-2.0, 2.0),
        (-0.25, 0.25),
        (0.0, 60.0),
    )
    worst(
        "cue law delta_0,x",
        "1",
        lambda v, a: S["longitudinal_cue"](v, a, fp.cue)[0],
        lambda v, a: cue_s(v, 0.0, a, fp)[0],
        (-5.0, 60.0),
        (-2.5, 5.0),
        near=((1, db, sg), (1, -db, sg)),
    )
    worst(
        "cue law delta_0,y",
        "1",
        lambda v, ph: S["lateral_cue"](v, ph, fp.cue)[0],
        lambda v, ph: cue_s(v, ph, 0.0, fp)[1],
        (-5.0, 60.0),
        (-0.8, 0.8),
        near=((0, fp.cue.v_ht_mps, sw),),
    )
    return out


def filter_difference_along(ext: Piloted, sol) -> dict:
    """The smooth statements against the simulation's functions along an optimum (every node):
    name -> largest |difference| there (units as check_filter_against_simulation). Inputs are
    the node's own: deflections, height, v^C_x, the filter's v^C_x,d, roll, commanded
    acceleration."""
    from .report import v_control_frame_np

    fp = ext.fp
    S = sim.filter_functions()
    names = sol.control_names
    d = sol.u[:, [names.index(f"delta_{i}") for i in INCEPTORS]]
    X = np.column_stack([sol.x, sol.x_ext])
    vcx = v_control_frame_np(sol.x)[:, 0]
    h = -sol.x[:, 2]
    v_x_d = X[:, ext._i("v_x_d")]
    cmd = ext.commanded(sol)
    vdot = np.asarray(cmd["vdot_x_d_mps2"])
    out = {k: 0.0 for k in ("dead zone", "HAT funnel", "forward filter rate", "climb-rate command", "turn rate")}
    out.update({"cue law delta_0,x": 0.0, "cue law delta_0,y": 0.0})
    for k in range(len(X)):
        raw = np.clip(d[k], -1.0, 1.0)
        dz_sim = np.asarray(S["dead_zone"](raw, fp.dz_w), float)
        dz_s = np.array([float(dead_zone_s(float(r), fp.dz_w)) for r in raw])
        out["dead zone"] = max(out["dead zone"], float(np.max(np.abs(dz_sim - dz_s))))
        eta_sim, eta_s = S["funnel_eta"](h[k], fp.h_f), funnel_s(h[k], fp.h_f)
        out["HAT funnel"] = max(out["HAT funnel"], abs(eta_sim - eta_s))
        u = S["forward_acceleration_command"](dz_sim[0], eta_sim, fp.vdot_max, fp.vdot_min)
        r = S["hover_damping_rate"](v_x_d[k], u, fp.v_ht, fp.k_omega_x, fp.k_zeta_x)
        hi = min(fp.vdot_max, fp.k_env * (eta_sim * fp.v_max - v_x_d[k]))
        lo = max(fp.vdot_min, fp.k_env * (eta_sim * fp.v_min - v_x_d[k]))
        r_sim = max(min(r, hi), lo)
        out["forward filter rate"] = max(out["forward filter rate"], abs(r_sim - vdot[k]))
        eta_dec = S["funnel_eta"](r_sim - fp.vdot_min, fp.decel_funnel)
        c_sim = S["climb_rate_command"](dz_sim[3], eta_sim, eta_dec, fp.hdot_max, fp.hdot_min, fp.sink_td)
        c_s = float(climb_rate_s(dz_s[3], eta_s, vdot[k], fp))
        out["climb-rate command"] = max(out["climb-rate command"], abs(c_sim - c_s))
        a_y = dz_sim[1] * S["lateral_effectiveness"](vcx[k], fp.a_hover, fp.phi_turn, fp.v_ht, fp.v_tc)
        t_sim = S["turn_rate_command"](a_y, vcx[k], fp.v_ht, fp.psi_dot_max)
        t_s = float(lateral_s(dz_s[1], eta_s, vcx[k], fp)[1])
        out["turn rate"] = max(out["turn rate"], abs(t_sim - t_s))
        if ext.case == "2c":
            lx = S["longitudinal_cue"](vcx[k], r_sim, fp.cue)[0]
            ly = S["lateral_cue"](vcx[k], sol.x[k, 3], fp.cue)[0]
            out["cue law delta_0,x"] = max(out["cue law delta_0,x"], abs(lx - cmd["delta_0_x"][k]))
            out["cue law delta_0,y"] = max(out["cue law delta_0,y"], abs(ly - cmd["delta_0_y"][k]))
    return out
