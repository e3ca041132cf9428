"""The inner flight controller of the tandem tilt-wing (sec:fdm, fig:cascade, sec:fcinterface).

One law from hover to cruise, no mode switch: per step
  1. reference models (reference_model.InnerReference) for v^C and the Euler angles from the
     command filter's desired values, hedged by the last step's pseudo-control deficit, with turn
     coordination; the pitch input carries the pitch support of the last step;
  2. hybrid NDI (ndi.py): incremental velocity loop -> body specific force f_x, f_z (the present
     force: onboard model plus the low-passed measured-minus-model residual,
     ndi.force_residual_tau_s); model-based angular-rate loop -> moments (see ndi.py);
  3. tilt from the desired force direction with pitch-supported tilting (tilt_control.py);
  4. OSQP allocation of the remaining pseudo-control change onto thrusts, elevons, air brake
     (allocation.py), effectiveness from the onboard model at the current state
     (onboard_model.OnboardModel.effectiveness), each column scaled by the share
     of a commanded change the first-order actuator delivers within the step (alloc.lag_credit);
  5. hedge for the next step: the deficit nu_desired - nu_achieved, as control-frame
     acceleration (v channels) and Euler acceleration (angle channels), relaxed by
     hedge.relaxation (CONTROLLER.md step 6: the whole deficit rings at a saturated actuator).
Lateral: body y force is not allocated; v^C_y is flown by the command filter's TRC (eq:trc_filter)
through phi_d. C turns with the heading, so holding v^C_y while yawing needs the lateral
acceleration psi_dot v^C_x (the y row of omega_C x v^C, eq:vc) that the TRC does not know of; in
hover the roll input gets atan((psi_dot v^C_x + k_vy e_vy) / g), bounded, faded out with the turn
coordination (in cruise a roll angle turns the aircraft instead, sec:command_filtering). Without
the frame-rotation term a 15 deg/s yaw in backward flight left a v^C_y error that the two v^C_y
feedbacks in series (TRC K_P 0.3 plus k_vy, then 0.5) turned into a growing roll oscillation
(the roll reference is acceleration limited). Behind the command filter k_vy is 0
(params/controller.yaml): a second v^C_y loop on the TRC (0.3 or 0.5) also diverged after rapid
lateral reversals in hover. The schema default 0.3 serves the controller flown without the filter.
Weight on wheels: with the state's on_ground set and no climb commanded (h_dot_com at most
ground.liftoff_hdot_mps) no loop is closed against the gear (ground hold, _ground_step: thrust to
ground idle, tilt to hover, surfaces neutral, references on the state, integrators and hedge zero);
a commanded climb runs the law above from there. Not a pilot mode: the same stick and heave mean
the same on the ground and in the air (CONTROLLER.md "Ground handling").
Parameters: CONTROLLER_SCHEMA (node 'controller', params/controller.yaml); what the controller knows
of the aircraft is its OnboardModel (onboard_model.py, params/onboard_model.yaml). SI units, radians.
Code: the air step's arithmetic is compiled (numba, controller_kernels.py): steps 1-4 up to the
allocation QP's data in pre_qp, the command, the hedge (5) and the status numbers in post_qp, with
the reference models' (reference_kernels), the tilt's (tilt_control) and the allocation's
(allocation_kernels) kernels inside; each follows the formulas of ndi.py, reference_model.py,
tilt_control.py and allocation.py operation for operation. Here stay the input check, the onboard
model's effectiveness, OSQP (Allocator.solve_prepared) and the status. The loop state (velocity
integrators, hedge, pitch support, force residual) is one float64 array (properties int_v, hedge,
theta_support, force_residual read and set it); the status's arrays are views of one new array per
step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from operator import attrgetter

import numpy as np

from tiltwing_common.actuator_layout import AIRBRAKE, ELEVON, N_U, NAMES, THRUST, TILT
from tiltwing_common.params import Param, Schema

from . import controller_kernels as K
from .allocation import SOLVER_SOLVED, Allocator, AllocatorConfig
from .interfaces import FilterOutput
from .ndi import gravity_b, specific_force_measured
from .onboard_model import OnboardModel
from .reference_model import InnerReference
from .tilt_control import TiltControl

D2R = math.pi / 180.0
P = Param
CONTROLLER_SCHEMA = Schema(
    "controller",
    [
        # reference models (sec:refmodel, eq:pt2_filter); bounds after tab:Vars (reference-model rows)
        P("ref.vel.omega_radps", [1.2, 1.5, 1.5], 0.05, 20.0, "rad/s", "omega_0 of v^C_x, v^C_y, v^C_z"),
        P("ref.vel.zeta", [0.9, 0.9, 0.9], 0.1, 3.0, "", "zeta of v^C_x, v^C_y, v^C_z"),
        P("ref.vel.lo_mps", [-5.0, -5.0, -5.0], -100.0, 0.0, "m/s", "lower bound of v^C_d (tab:Vars)"),
        P("ref.vel.hi_mps", [70.0, 5.0, 5.0], 0.0, 100.0, "m/s", "upper bound of v^C_d (V_max 70, tab:Vars)"),
        P("ref.vel.rate_lo_mps2", [-2.5, -2.5, -5.0], -50.0, 0.0, "m/s^2", "lower bound of d v^C_ref/dt (tab:Vars)"),
        P("ref.vel.rate_hi_mps2", [5.0, 2.5, 5.0], 0.0, 50.0, "m/s^2", "upper bound of d v^C_ref/dt (tab:Vars)"),
        P(
            "ref.vel.acc_max_mps3",
            [5.0, 5.0, 5.0],
            0.01,
            100.0,
            "m/s^3",
            "bound of d^2 v^C_ref/dt^2 (tab:Vars RC of v_dot_d)",
        ),
        P("ref.att.omega_radps", [2.5, 2.0, 1.5], 0.05, 30.0, "rad/s", "omega_0 of phi, theta, psi"),
        P("ref.att.zeta", [0.9, 0.9, 0.9], 0.1, 3.0, "", "zeta of phi, theta, psi"),
        P(
            "ref.att.max_rad",
            [45 * D2R, 15 * D2R],
            0.0,
            1.5,
            "rad",
            "bound of |phi_d|, |theta_d| (tab:Vars 45, 15 deg)",
            length=2,
        ),
        P(
            "ref.att.rate_max_radps",
            [30 * D2R, 5 * D2R, 15 * D2R],
            0.001,
            5.0,
            "rad/s",
            "bound of the Euler reference rates (tab:Vars 30, 5, 15 deg/s)",
        ),
        P(
            "ref.att.acc_max_radps2",
            [10 * D2R, 10 * D2R, 10 * D2R],
            0.001,
            50.0,
            "rad/s^2",
            "bound of the Euler reference accelerations (tab:Vars 10 deg/s^2)",
        ),
        P("ref.coord_v_min_mps", 10.0, 0.1, 70.0, "m/s", "turn coordination off at and below this v^C_x,ref (V_h/t)"),
        P("ref.coord_v_full_mps", 20.0, 0.1, 70.0, "m/s", "turn coordination fully on from this v^C_x,ref"),
        # hybrid NDI gains
        P("ndi.k_v_per_s", [1.2, 1.0, 1.5], 0.0, 20.0, "1/s", "velocity error gain K_v (x, y, z in C)"),
        P("ndi.k_i_v_per_s2", [0.2, 0.0, 0.3], 0.0, 20.0, "1/s^2", "velocity error integral gain K_i (x, y, z)"),
        P("ndi.int_max_mps", 3.0, 0.0, 50.0, "m/s", "bound of each velocity error integral"),
        P(
            "ndi.force_residual_tau_s",
            0.1,
            0.0,
            5.0,
            "s",
            "time constant of the low-pass on the measured-minus-model body force f_x, f_z of the velocity loop (CONTROLLER.md step 2); 0: the measured force alone, the purely incremental law",
        ),
        P("ndi.k_p_att_per_s2", [16.0, 16.0, 6.0], 0.0, 400.0, "1/s^2", "Euler angle error gain K_p"),
        P("ndi.k_d_att_per_s", [7.0, 7.0, 4.5], 0.0, 50.0, "1/s", "Euler rate error gain K_d"),
        P(
            "ndi.k_vy_roll_per_s",
            0.3,
            0.0,
            10.0,
            "1/s",
            "hover roll feedback per v^C_y error in atan((psi_dot v^C_x + k e_vy) / g), for the controller flown alone; 0 behind the command filter, whose TRC (eq:trc_filter) closes the v^C_y loop (params/controller.yaml)",
        ),
        P(
            "ndi.roll_corr_max_rad",
            10 * D2R,
            0.0,
            0.8,
            "rad",
            "bound of the hover roll correction (frame-rotation term plus any v^C_y feedback)",
        ),
        # tilt and pitch support (fig:pitch)
        P("tilt.pitch_support_gain", 1.0, 0.0, 2.0, "", "pitch per radian of tilt deficit (0 disables pitch support)"),
        P("tilt.pitch_support_max_rad", 10 * D2R, 0.0, 0.5, "rad", "bound of the pitch support"),
        P(
            "tilt.pitch_support_h_full_m",
            5.0,
            0.0,
            100.0,
            "m",
            "gear height above terrain (h_hat) from which the full pitch support is allowed; below it the support fades linearly to none at tilt.pitch_support_h_zero_m (a touchdown level on the skids, CONTROLLER.md step 4)",
        ),
        P(
            "tilt.pitch_support_h_zero_m",
            0.5,
            0.0,
            100.0,
            "m",
            "gear height above terrain at and below which the pitch support is 0",
        ),
        P(
            "tilt.schedule_v_mps",
            [0.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 35.5, 37.0, 40.0, 50.0, 60.0, 70.0],
            -10.0,
            100.0,
            "m/s",
            "speeds of the preferred-tilt schedule: the transition corridor (tiltwing_fdm.trim.trim_corridor, tiltwing trim)",
        ),
        P(
            "tilt.schedule_rad",
            [1.5708, 1.2434, 1.0666, 0.8936, 0.7362, 0.6007, 0.4889, 0.4712, 0.2094, 0.1419, 0.0791, 0.0443, 0.0234],
            0.0,
            1.6,
            "rad",
            "preferred tilt at those speeds (90, 71.2, 61.1, 51.2, 42.2, 34.4, 28.0, 27.0, 12.0, 8.1, 4.5, 2.5, 1.3 deg)",
        ),
        P(
            "tilt.schedule_weight",
            2.0,
            0.0,
            10.0,
            "",
            "weight of the pull towards the scheduled tilt (relative to the force error in units of m g), times min(1, (v^C_x / v_direction_full)^2)",
        ),
        P(
            "tilt.v_direction_full_mps",
            30.0,
            -10.0,
            100.0,
            "m/s",
            "below this v^C_x the tilt follows the thrust-direction law alone",
        ),
        P(
            "tilt.v_direction_off_mps",
            45.0,
            -10.0,
            100.0,
            "m/s",
            "above this v^C_x the tilt follows the Newton force step alone",
        ),
        P(
            "tilt.newton_step_max_rad",
            30 * D2R,
            0.0,
            1.6,
            "rad",
            "bound of the tilt demand relative to the actual tilt",
        ),
        # allocation (allocation.py)
        P(
            "alloc.priority_weights",
            [1.0, 10.0, 100.0, 100.0, 10.0],
            1e-3,
            1e4,
            "",
            "axis weights [f_x, f_z, m_x, m_y, m_z]; larger = kept longer (f_x gives first)",
            length=5,
        ),
        P(
            "alloc.nu_scale",
            [7355.0, 7355.0, 4000.0, 4000.0, 4000.0],
            1.0,
            1e6,
            "N, N m",
            "row scales of [f_x, f_z, m_x, m_y, m_z]",
            length=5,
        ),
        P(
            "alloc.pref_weight_thrust",
            1e-2,
            1e-6,
            1.0,
            "",
            "weight of thrusts at their common mean; it alone holds the thrust combinations no pseudo-control sees",
        ),
        P("alloc.pref_weight_elevon", 1e-3, 1e-6, 1.0, "", "weight of elevons at 0"),
        P("alloc.pref_weight_airbrake", 1e-2, 1e-6, 1.0, "", "weight of the air brake at 0"),
        P(
            "alloc.lag_credit",
            1.0,
            0.0,
            1.0,
            "",
            "share of the actuator lag the allocation counts: a commanded change c delivers (1 - k (1 - g)) c "
            "within the step, g = 1 - exp(-dt/tau) (0: all of c, the old assumption; 1: the first-order lag's g)",
        ),
        P(
            "alloc.eps_abs",
            1e-4,
            1e-9,
            1e-1,
            "",
            "OSQP absolute tolerance (scaled variables: 1e-4 of each actuator's range, 0.125 N of thrust; "
            "of each pseudo-control's row scale, 0.7 N and 0.4 N m)",
        ),
        P("alloc.eps_rel", 1e-4, 1e-9, 1e-1, "", "OSQP relative tolerance"),
        P("alloc.max_iter", 4000, 1, 100000, "", "OSQP iteration limit; beyond it the fallback is used"),
        P("alloc.rho", 0.1, 1e-6, 1e6, "", "OSQP ADMM step rho"),
        P(
            "alloc.check_termination",
            25,
            1,
            1000,
            "",
            "OSQP checks its termination criteria every this many iterations (OSQP's default; fewer stop a QP "
            "sooner at the same tolerances, measured in docs/performance.md)",
        ),
        # hedging
        P(
            "hedge.max",
            [3.0, 3.0, 3.0, 1.0, 1.0, 1.0],
            0.0,
            100.0,
            "m/s^2, rad/s^2",
            "bound of the hedge per channel [v_x, v_y, v_z, phi, theta, psi]",
            length=6,
        ),
        P(
            "hedge.relaxation",
            0.5,
            0.01,
            1.0,
            "",
            "share k of the last step's deficit in the hedge, h <- (1 - k) h + k deficit; 1: the deficit itself, which with a saturated actuator rings at half the step rate (CONTROLLER.md step 6)",
        ),
        # weight on wheels (CONTROLLER.md "Ground handling")
        P(
            "ground.liftoff_hdot_mps",
            0.1,
            0.0,
            3.0,
            "m/s",
            "on the ground (on_ground) the aircraft lifts off once the commanded climb rate h_dot_com exceeds this; "
            "at or below it the ground hold applies (thrust to ground idle, tilt to hover, no feedback against the gear)",
        ),
        P(
            "ground.level_rad",
            0.0872664626,
            0.0,
            0.5,
            "rad",
            "the ground hold needs the aircraft within this roll and pitch of level (5 deg): a touchdown on one skid, "
            "banked or pitched (turbulence, drift), goes on under the air law, which levels the aircraft onto both skids, "
            "instead of cutting the loop while the aircraft pivots on one (CONTROLLER.md \"Ground handling\")",
        ),
        P(
            "ground.idle_thrust_n",
            0.0,
            0.0,
            200.0,
            "N",
            "thrust per propeller at ground idle (the on-ground idle of the start)",
        ),
        P(
            "ground.thrust_down_rate_nps",
            400.0,
            10.0,
            5000.0,
            "N/s",
            "rate at which each thrust falls to ground idle in the ground hold: from hover thrust (~920 N) in 2.3 s, so the "
            "weight and with it the skid friction pass onto the gear gradually (CONTROLLER.md \"Ground handling\")",
        ),
        P(
            "ground.thrust_equalise_rate_nps",
            2000.0,
            0.0,
            20000.0,
            "N/s",
            "rate at which each thrust's difference from the mean of the eight closes in the ground hold: a moment "
            "the air law commanded at touchdown (gusts, a bounce) is not held against the gear with no loop closed "
            "(CONTROLLER.md \"Ground handling\"); 0 keeps the differences",
        ),
        # node
        P(
            "command_wait_s",
            0.2,
            0.0,
            10.0,
            "s",
            "wall time to wait for the FcsCommand of a state before using the latest one",
        ),
    ],
)

# gains that may change while the controller runs (read every step; set_gains): the NDI feedback
# gains and bounds and the hedge bounds. Everything else (reference models, tilt schedule,
# allocation set-up, ground hold) is built into the step's objects once and set at start-up.
LIVE_GAINS = (
    "ndi.k_v_per_s",
    "ndi.k_i_v_per_s2",
    "ndi.int_max_mps",
    "ndi.force_residual_tau_s",
    "ndi.k_p_att_per_s2",
    "ndi.k_d_att_per_s",
    "ndi.k_vy_roll_per_s",
    "ndi.roll_corr_max_rad",
    "hedge.max",
    "hedge.relaxation",
)

ALLOC_IDX = np.r_[np.arange(N_U)[THRUST], np.arange(N_U)[ELEVON], AIRBRAKE]  # thrusts, elevons, air brake in u
TILT_FRONT, TILT_REAR = TILT.start, TILT.start + 1  # the two wing tilts in u
ALLOC_IDX_L, THRUST_L, ELEVON_L = ALLOC_IDX.tolist(), list(range(N_U))[THRUST], list(range(N_U))[ELEVON]


@dataclass
class ControllerStatusData:
    """One step's controller status (mirrors tiltwing_msgs/ControllerStatus)."""

    t_s: float = 0.0
    state_seq: int = 0
    nu_desired: np.ndarray = field(default_factory=lambda: np.zeros(5))
    nu_achieved: np.ndarray = field(default_factory=lambda: np.zeros(5))
    residual_norm: float = 0.0
    solver_status: int = SOLVER_SOLVED
    solver_status_text: str = ""
    iterations: int = 0
    solve_time_s: float = 0.0
    hedge: np.ndarray = field(default_factory=lambda: np.zeros(6))
    tilt_desired_rad: float = 0.0
    pitch_support_rad: float = 0.0
    saturated: list = field(default_factory=list)
    # references (not in the message; logged by the runner)
    v_c_ref_mps: np.ndarray = field(default_factory=lambda: np.zeros(3))
    euler_ref_rad: np.ndarray = field(default_factory=lambda: np.zeros(3))


def _vec(params, key, n=3):
    v = np.asarray(params[key], float)
    return np.broadcast_to(v, (n,)).copy() if v.size == 1 else v


class Controller:
    """Hybrid NDI + tilt feedback + OSQP allocation (module docstring), step dt_s, with what it
    knows of the aircraft from ``model`` (its OnboardModel)."""

    def __init__(self, model: OnboardModel, params: dict | None = None, dt_s: float = 0.01):
        if not isinstance(model, OnboardModel):
            raise TypeError(f"Controller needs an OnboardModel, not {type(model).__name__}")
        p = CONTROLLER_SCHEMA.resolve(params or {}, where="Controller params")
        self.p, self.dt, self.model = p, float(dt_s), model
        self.m, self.g = model.mass_kg, model.g_mps2
        self.J = np.asarray(model.inertia_kgm2, float)
        self.J_inv = np.linalg.inv(self.J)
        lo, hi, rate = model.limits()
        self.u_lo, self.u_hi = lo, hi
        self._rate_step = (np.asarray(rate, float) * self.dt).tolist()
        self.t_sum_max = float(hi[THRUST].sum())
        att_max, rate_att, acc_att = (
            p["ref.att.max_rad"],
            _vec(p, "ref.att.rate_max_radps"),
            _vec(p, "ref.att.acc_max_radps2"),
        )
        big = 1e9
        att_lim = np.array([att_max[0], att_max[1], big])
        self.ref = InnerReference(
            self.dt,
            dict(
                omega_rad_s=p["ref.vel.omega_radps"],
                zeta=p["ref.vel.zeta"],
                lo=p["ref.vel.lo_mps"],
                hi=p["ref.vel.hi_mps"],
                rate_lo=p["ref.vel.rate_lo_mps2"],
                rate_hi=p["ref.vel.rate_hi_mps2"],
                acc_lo=-_vec(p, "ref.vel.acc_max_mps3"),
                acc_hi=_vec(p, "ref.vel.acc_max_mps3"),
            ),
            dict(
                omega_rad_s=p["ref.att.omega_radps"],
                zeta=p["ref.att.zeta"],
                lo=-att_lim,
                hi=att_lim,
                rate_lo=-rate_att,
                rate_hi=rate_att,
                acc_lo=-acc_att,
                acc_hi=acc_att,
            ),
            p["ref.coord_v_min_mps"],
            p["ref.coord_v_full_mps"],
        )
        self.k_v, self.k_i = _vec(p, "ndi.k_v_per_s"), _vec(p, "ndi.k_i_v_per_s2")
        self.k_p, self.k_d = _vec(p, "ndi.k_p_att_per_s2"), _vec(p, "ndi.k_d_att_per_s")
        self.hedge_max = np.asarray(p["hedge.max"], float)
        w = self.m * self.g
        self.tilt = TiltControl(
            lo[TILT_FRONT],
            hi[TILT_FRONT],
            rate[TILT_FRONT],
            self.dt,
            p["tilt.pitch_support_gain"],
            p["tilt.pitch_support_max_rad"],
            p["tilt.newton_step_max_rad"],
            w,
            p["tilt.schedule_v_mps"],
            p["tilt.schedule_rad"],
            p["tilt.schedule_weight"],
            p["tilt.v_direction_full_mps"],
            p["tilt.v_direction_off_mps"],
        )
        pref = np.r_[
            np.full(8, p["alloc.pref_weight_thrust"]),
            np.full(4, p["alloc.pref_weight_elevon"]),
            p["alloc.pref_weight_airbrake"],
        ]
        self.alloc = Allocator(
            AllocatorConfig(
                lo=lo[ALLOC_IDX],
                hi=hi[ALLOC_IDX],
                rate_max=rate[ALLOC_IDX],
                nu_scale=p["alloc.nu_scale"],
                priority_weights=p["alloc.priority_weights"],
                pref_weights=pref,
                eps_abs=p["alloc.eps_abs"],
                eps_rel=p["alloc.eps_rel"],
                max_iter=p["alloc.max_iter"],
                rho=p["alloc.rho"],
                check_termination=p["alloc.check_termination"],
            ),
            self.dt,
        )
        # what of a commanded change arrives within one step (first-order actuators, as the onboard model has them)
        credit = 1.0 - float(p["alloc.lag_credit"]) * (1.0 - model.step_gains(self.dt))
        self._credit_alloc, self._credit_tilt = credit[ALLOC_IDX], float(credit[TILT][0])
        self.u_prev = np.zeros(N_U)
        # loop state (controller_kernels S_*): velocity integrators, hedge, pitch support, force
        # residual (read and set through the properties int_v, hedge, theta_support, force_residual)
        self._st = np.zeros(K.N_STATE)
        self._set_residual_gain()
        self.k_v, self.k_i, self.k_p, self.k_d = (v.tolist() for v in (self.k_v, self.k_i, self.k_p, self.k_d))
        self._hedge_max = np.broadcast_to(self.hedge_max, (6,)).tolist()
        self._coord_v_min = p["ref.coord_v_min_mps"]
        self._coord_v_span = p["ref.coord_v_full_mps"] - p["ref.coord_v_min_mps"]
        self._tilt_lo_tol, self._tilt_hi_tol = float(lo[TILT_FRONT]) + 1e-9, float(hi[TILT_FRONT]) - 1e-9
        # the compiled step's parameters (controller_kernels P_*; the live gains rewritten by set_gains)
        par = np.zeros(K.N_PAR)
        par[K.P_M], par[K.P_G], par[K.P_DT] = self.m, self.g, self.dt
        par[K.P_CVMIN], par[K.P_CVSPAN] = self._coord_v_min, self._coord_v_span
        par[K.P_TSUMMAX], par[K.P_CTILT] = self.t_sum_max, self._credit_tilt
        par[K.P_TLO], par[K.P_THI] = self._tilt_lo_tol, self._tilt_hi_tol
        par[K.P_J : K.P_J + 9], par[K.P_JINV : K.P_JINV + 9] = self.J.ravel(), self.J_inv.ravel()
        self._par = par
        self._set_live_par()
        # work arrays of the step: pre_qp's results, the allocation's data (rewritten every step)
        self._work = np.zeros(K.N_WORK)
        self._b_alloc = np.zeros((5, ALLOC_IDX.size))
        self._u_lin, self._u_prev_a, self._u_pref = (
            np.zeros(ALLOC_IDX.size),
            np.zeros(ALLOC_IDX.size),
            np.zeros(ALLOC_IDX.size),
        )
        self._alloc_idx = ALLOC_IDX.astype(np.int64)
        self._credit_alloc = np.ascontiguousarray(self._credit_alloc, dtype=float)
        self._sat = {}  # bit mask of saturated u entries -> their names (allocated order, then the tilts)
        K.warm_up()
        self._support_h_zero = float(p["tilt.pitch_support_h_zero_m"])
        self._support_h_full = float(p["tilt.pitch_support_h_full_m"])
        self._liftoff_hdot = float(p["ground.liftoff_hdot_mps"])
        self._idle_thrust = float(p["ground.idle_thrust_n"])
        self._ground_level = float(p["ground.level_rad"])
        self._thrust_down_step = float(p["ground.thrust_down_rate_nps"]) * self.dt
        self._thrust_equalise_step = float(p["ground.thrust_equalise_rate_nps"]) * self.dt
        self.ground_hold = False

    def set_gains(self, changes: dict) -> None:
        """Take new values of LIVE_GAINS (flat names) from the next step on; each is checked
        against CONTROLLER_SCHEMA (ParamError naming it and its range), a name outside LIVE_GAINS
        is a ValueError. The loop states (integrators, references, hedge) carry on."""
        bad = sorted(set(changes) - set(LIVE_GAINS))
        if bad:
            raise ValueError(f"not tunable while running: {', '.join(bad)}")
        p = dict(self.p)
        p.update(CONTROLLER_SCHEMA.resolve(changes, where="Controller.set_gains", defaults=False))
        self.p = p
        self.k_v, self.k_i = _vec(p, "ndi.k_v_per_s").tolist(), _vec(p, "ndi.k_i_v_per_s2").tolist()
        self.k_p, self.k_d = _vec(p, "ndi.k_p_att_per_s2").tolist(), _vec(p, "ndi.k_d_att_per_s").tolist()
        self.hedge_max = np.asarray(p["hedge.max"], float)
        self._hedge_max = np.broadcast_to(self.hedge_max, (6,)).tolist()
        self._set_residual_gain()
        self._set_live_par()

    def _set_residual_gain(self) -> None:
        """Per-step gain 1 - exp(-dt/tau) of the force-residual low-pass (1 for tau = 0)."""
        tau = float(self.p["ndi.force_residual_tau_s"])
        self._resid_gain = 1.0 if tau <= 0.0 else 1.0 - math.exp(-self.dt / tau)

    def _set_live_par(self) -> None:
        """The LIVE_GAINS into the compiled step's parameter array."""
        par, p = self._par, self.p
        par[K.P_KVY], par[K.P_LIM] = p["ndi.k_vy_roll_per_s"], p["ndi.roll_corr_max_rad"]
        par[K.P_IMAX], par[K.P_RGAIN], par[K.P_RELAX] = p["ndi.int_max_mps"], self._resid_gain, p["hedge.relaxation"]
        for i, v in ((K.P_KV, self.k_v), (K.P_KI, self.k_i), (K.P_KP, self.k_p), (K.P_KD, self.k_d)):
            par[i : i + 3] = v
        par[K.P_HMAX : K.P_HMAX + 6] = self._hedge_max

    @property
    def int_v(self) -> list:
        """The velocity error integrals (x, y, z in C; m/s)."""
        return self._st[K.S_INT : K.S_INT + 3].tolist()

    @int_v.setter
    def int_v(self, value) -> None:
        self._st[K.S_INT : K.S_INT + 3] = value

    @property
    def hedge(self) -> np.ndarray:
        """The hedge of the next step [v_x, v_y, v_z (m/s^2), phi, theta, psi (rad/s^2)] (a copy)."""
        return self._st[K.S_HEDGE : K.S_HEDGE + 6].copy()

    @hedge.setter
    def hedge(self, value) -> None:
        self._st[K.S_HEDGE : K.S_HEDGE + 6] = value

    @property
    def theta_support(self) -> float:
        """The pitch support added to theta_d at the next step (rad)."""
        return float(self._st[K.S_SUP])

    @theta_support.setter
    def theta_support(self, value: float) -> None:
        self._st[K.S_SUP] = value

    @property
    def force_residual(self):
        """The low-passed measured-minus-model f_x, f_z (N), or None: the next one is taken as it is."""
        st = self._st
        return (float(st[K.S_FRX]), float(st[K.S_FRZ])) if st[K.S_FRV] != 0.0 else None

    @force_residual.setter
    def force_residual(self, value) -> None:
        if value is None:
            self._st[K.S_FRV] = 0.0
        else:
            self._st[K.S_FRV], self._st[K.S_FRX], self._st[K.S_FRZ] = 1.0, value[0], value[1]

    def reset(self, outputs) -> None:
        """Start from the aircraft's current state: references at rest on v^C and the attitude,
        last command = actual actuators, integrators and hedge zero."""
        self.ref.reset(outputs.v_c_mps, outputs.euler_rad)
        self.u_prev = np.array(outputs.actuators, float)
        self.tilt.reset(float(np.mean(self.u_prev[TILT])))
        self.int_v = [0.0, 0.0, 0.0]
        self.hedge = np.zeros(6)
        self.theta_support = 0.0
        self.force_residual = None

    def step(self, cmd: FilterOutput, outputs) -> tuple[np.ndarray, ControllerStatusData]:
        """Actuator command u (15, tiltwing_common.actuator_layout) and status for one step. Raises
        ValueError for a non-finite command or state, before any internal state changes.
        The inputs are gathered into one float64 array (_gather); the arithmetic before the QP
        (steps 1-4 of the module docstring) is controller_kernels.pre_qp, after it (step 5)
        controller_kernels.post_qp; here stay the onboard model's effectiveness, the allocation
        and the status."""
        x = _gather(cmd, outputs)
        on_gear = bool(getattr(outputs, "on_ground", False))
        code = K.check_inputs(x, on_gear, float(cmd.h_dot_com_mps), self._liftoff_hdot, self._ground_level)
        if code < 0:
            _inputs(cmd, outputs)  # raises the ValueError naming the first non-finite input
        self.ground_hold = code == 1
        if self.ground_hold:
            y = x.tolist()
            return self._ground_step(
                outputs, y[K.I_EUL : K.I_EUL + 3], y[K.I_VC : K.I_VC + 3], y[K.I_VB : K.I_VB + 3],
                y[K.I_OM : K.I_OM + 3], y[K.I_VBD : K.I_VBD + 3],
            )  # fmt: skip
        st, par, work, ref, tilt = self._st, self._par, self._work, self.ref, self.tilt
        vel, ang = ref.vel, ref.ang
        # 3 (first part). onboard-model effectiveness at the actual actuators
        nu_model, B = self.model.effectiveness(x[K.I_RN : K.I_RN + 12], x[K.I_U :])
        # 1-4. reference models, NDI, force residual, tilt, allocation data and the QP's (compiled)
        alloc = self.alloc
        K.pre_qp(
            x, nu_model, B, st, par, self.u_prev, on_gear, self._support_near_ground(outputs),
            vel._x, vel._par, ref._vin, vel._out, ang._x, ang._par, ref._ain, ang._out, ref._cst, ref._psi,
            tilt._par, tilt._sched_v, tilt._sched_d, tilt._state,
            self._alloc_idx, self._credit_alloc, work, self._b_alloc, self._u_lin, self._u_prev_a, self._u_pref,
            *alloc.prepare_args,
        )  # fmt: skip
        # 4. the allocation QP (OSQP; its fallback)
        s, solver_status, solver_text, iterations, t_solve = alloc.solve_prepared(self._u_prev_a, self._u_pref)
        # 5. allocated commands, command, hedge for the next step, status numbers (compiled)
        u_cmd, out = np.empty(N_U), np.empty(K.N_OUT)
        mask, r_norm = K.post_qp(
            x, st, par, work, self.u_prev, self._alloc_idx, s, *alloc.finish_args, self._b_alloc, self._u_lin,
            *alloc.finish_tols, vel._out, ang._out, u_cmd, out,
        )  # fmt: skip
        self.u_prev = u_cmd
        sat = self._sat.get(mask)
        if sat is None:
            sat = self._sat[mask] = tuple(NAMES[j] for j in (*ALLOC_IDX_L, TILT_FRONT, TILT_REAR) if mask >> j & 1)
        t_out = work[K.W_TILT : K.W_TILT + 3].tolist()
        status = ControllerStatusData(
            float(outputs.t_s),
            int(outputs.seq),
            out[K.O_NUDES : K.O_NUDES + 5],
            out[K.O_NUACH : K.O_NUACH + 5],
            r_norm,
            solver_status,
            solver_text,
            iterations,
            t_solve,
            out[K.O_HEDGE : K.O_HEDGE + 6],
            t_out[2],
            float(st[K.S_SUP]),
            list(sat),
            out[K.O_VREF : K.O_VREF + 3],
            out[K.O_EREF : K.O_EREF + 3],
        )
        return u_cmd, status

    def _support_near_ground(self, outputs) -> float:
        """Share (0..1) of the pitch support allowed at the gear's height above terrain h_hat (m):
        1 from tilt.pitch_support_h_full_m up, 0 at tilt.pitch_support_h_zero_m and below, linear
        between. Near the ground the aircraft lands level on its skids rather than pitched by
        the support (CONTROLLER.md step 4)."""
        h0, h1 = self._support_h_zero, self._support_h_full
        h = float(getattr(outputs, "h_hat_m", h1))
        if h1 <= h0:
            return 1.0 if h > h0 else 0.0
        return min(max((h - h0) / (h1 - h0), 0.0), 1.0)

    def _force_now(self, f_x_meas: float, f_z_meas: float, nu_model, on_gear: bool) -> tuple:
        """Body force f_x, f_z (N) the velocity loop takes as the present one, from the measured
        f_x, f_z and the onboard model's nu_model (N, N m), on the controller's own residual
        state: the step's compiled law (controller_kernels.force_now, CONTROLLER.md step 2)."""
        return K.force_now(self._st, self._par, f_x_meas, f_z_meas, nu_model[0], nu_model[1], on_gear)

    def _ground_step(self, outputs, euler, v_c, v_b, omega, v_b_dot) -> tuple[np.ndarray, ControllerStatusData]:
        """Ground hold (weight on wheels, no climb commanded; CONTROLLER.md "Ground handling").

        The gear fixes the height, the attitude and, through friction, the position, so no loop
        is closed against it: the thrusts' differences from their mean close at
        ground.thrust_equalise_rate_nps (no moment is held against the gear) and each falls to
        ground idle at ground.thrust_down_rate_nps,
        the wings tilt to hover (90 deg) at the tilt rate limit, elevons and air brake return to
        neutral at their rate limits. The references are set to the measured v^C and attitude,
        the velocity integrators, the hedge and the pitch support to zero, so that a lift-off
        starts from rest at the ground attitude with nothing wound up."""
        self.ref.reset(v_c, euler)
        self.int_v = [0.0, 0.0, 0.0]
        self.force_residual = None
        self.hedge = np.zeros(6)
        self.theta_support = 0.0
        u = self.u_prev.tolist()
        rs, idle, down, eq = self._rate_step, self._idle_thrust, self._thrust_down_step, self._thrust_equalise_step
        mean = sum(u[j] for j in THRUST_L) / len(THRUST_L)
        for j in THRUST_L:
            d = u[j] - mean
            t = mean + (max(d - eq, 0.0) if d > 0.0 else min(d + eq, 0.0))
            u[j] = max(t - down, idle) if t > idle else min(t + down, idle)
        self.tilt.reset(min(self.tilt.delta_cmd + rs[TILT_FRONT], self.tilt.hi))
        u[TILT_FRONT] = u[TILT_REAR] = self.tilt.delta_cmd
        for j in (*ELEVON_L, AIRBRAKE):
            u[j] = max(u[j] - rs[j], 0.0) if u[j] > 0.0 else min(u[j] + rs[j], 0.0)
        u_cmd = np.array(u)
        self.u_prev = u_cmd
        m = self.m
        s_meas = specific_force_measured(v_b_dot, omega, v_b, gravity_b(euler[0], euler[1], self.g))
        nu = np.array([m * s_meas[0], m * s_meas[2], 0.0, 0.0, 0.0])
        status = ControllerStatusData(
            t_s=float(outputs.t_s),
            state_seq=int(outputs.seq),
            nu_desired=nu,
            nu_achieved=nu.copy(),
            solver_status=SOLVER_SOLVED,
            solver_status_text="ground hold (weight on wheels)",
            tilt_desired_rad=self.tilt.delta_cmd,
            v_c_ref_mps=np.array(v_c),
            euler_ref_rad=np.array(euler),
        )
        return u_cmd, status


def _three(obj, name: str, where: str) -> tuple:
    """obj.name as 3 finite floats, or ValueError naming where.name."""
    v = getattr(obj, name)
    try:
        if isinstance(v, np.ndarray) and v.dtype == np.float64:
            t = tuple(v.tolist())  # Python floats already (a shape other than (3,) fails below)
            if len(t) != 3 or not isinstance(t[0], float):
                raise ValueError
        else:
            a, b, c = v.tolist() if isinstance(v, np.ndarray) else v
            t = (float(a), float(b), float(c))
    except (TypeError, ValueError):
        raise ValueError(f"{where}.{name} = {v} is not 3 finite numbers") from None
    if not (math.isfinite(t[0]) and math.isfinite(t[1]) and math.isfinite(t[2])):
        raise ValueError(f"{where}.{name} = {v} is not 3 finite numbers")
    return t


_CMD_FIELDS = attrgetter("v_c_d_mps", "v_c_dot_d_mps2", "euler_d_rad", "euler_dot_d_radps")
_Y_FIELDS = attrgetter("r_n_m", "euler_rad", "v_b_mps", "omega_b_radps", "v_c_mps", "v_b_dot_mps2", "actuators")
_LENGTHS = [3] * 10 + [N_U]


def _gather(cmd: FilterOutput, outputs) -> np.ndarray:
    """The controller's inputs as one float64 array in the layout controller_kernels.I_*
    (command 3-vectors, state 3-vectors, actual actuators); not yet checked for finite values
    (controller_kernels.check_inputs). Sequences of the right lengths are joined in one call;
    anything else goes through _inputs, which names the field that is not 3 (15) numbers."""
    f = _CMD_FIELDS(cmd) + _Y_FIELDS(outputs)
    try:
        if list(map(len, f)) == _LENGTHS:
            x = np.concatenate(f)
            if x.dtype == np.float64 and x.shape == (K.N_IN,):
                return x
    except (TypeError, ValueError):
        pass
    (v_d, v_dot_d, eul_d, eul_dot_d), (euler, v_c, v_b, omega, v_b_dot, r_n), u = _inputs(cmd, outputs)
    return np.array([*v_d, *v_dot_d, *eul_d, *eul_dot_d, *r_n, *euler, *v_b, *omega, *v_c, *v_b_dot, *u.tolist()])


def _inputs(cmd: FilterOutput, outputs) -> tuple:
    """The controller's inputs, checked: command 3-vectors, state 3-vectors (float tuples) and the
    actual actuators (numpy, 15); ValueError naming the first one that is not finite."""
    c = tuple(
        _three(cmd, n, "FilterOutput") for n in ("v_c_d_mps", "v_c_dot_d_mps2", "euler_d_rad", "euler_dot_d_radps")
    )
    y = tuple(
        _three(outputs, n, "AircraftOutputs")
        for n in ("euler_rad", "v_c_mps", "v_b_mps", "omega_b_radps", "v_b_dot_mps2", "r_n_m")
    )
    u = np.asarray(outputs.actuators, float)
    if u.shape != (N_U,) or not np.isfinite(u).all():
        raise ValueError(f"AircraftOutputs.actuators is not {N_U} finite numbers")
    return c, y, u
