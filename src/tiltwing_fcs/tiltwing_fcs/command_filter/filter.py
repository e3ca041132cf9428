"""CommandFilter: the pilot command filter of sec:command_filtering (fig:comfilter_architecture).

Chains stick conditioning, the HAT funnel, the forward, altitude, lateral and yaw/course filters
and the optional position hold, and returns the desired values for the controller's reference
models (tiltwing_fcs.interfaces.FilterOutput; control frame C of eq:vc, SI units, radians).
The flight phase (sec:config) is reported only; no command semantics depends on it.
Channel modes follow tab:inceptor_assignment: v_x is a velocity command while hover damping holds
(v^C_x,d <= V_h/t) and an acceleration command above; psi is a rate command while the yaw stick
is effective (v^C_x < V_h/t), else heading/course hold; the rest are velocity/angle commands.
A released (or invalid, stale) stick is a centred stick: hover converges to stationary hover,
transition and cruise keep speed, altitude and wings-level heading (requirement 2 of sec:req).
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_common.actuator_layout import TILT
from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.phases import PhaseBoundaries, flight_phase

from ..interfaces import CMD_ACCELERATION, CMD_ANGLE, CMD_RATE, CMD_VELOCITY, FilterOutput
from . import filter_kernel as K
from .altitude import AltitudeFilter
from .conditioning import StickConditioner
from .forward import ForwardFilter
from .funnel import funnel_eta
from .lateral import LateralFilter
from .position_hold import PositionHold
from .schema import COMMAND_FILTER_SCHEMA
from .yaw import YawFilter, wind_correction_angle, yaw_fade


def _floats(v) -> list:
    """A vector (numpy array or sequence) as a list of Python floats."""
    return v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v]


def _all_finite(values) -> bool:
    return all(math.isfinite(x) for x in values)


def _check_finite(out: AircraftOutputs) -> None:
    for name in ("v_c_mps", "euler_rad", "r_n_m"):
        if not _all_finite(_floats(getattr(out, name))):
            raise ValueError(f"aircraft state {name} = {getattr(out, name)} is not finite")
    for name in ("altitude_m", "h_hat_m", "chi_rad", "beta_rad"):
        if not math.isfinite(float(getattr(out, name))):
            raise ValueError(f"aircraft state {name} = {getattr(out, name)} is not finite")
    if not _all_finite(_floats(out.actuators[TILT])):
        raise ValueError(f"aircraft state tilt = {out.actuators[TILT]} is not finite")


# gains that may change while the filter runs (CommandFilter.set_gains): the feedback gains the
# filters read every step, each mapped to (sub-filter attribute path, attribute). The boundaries,
# envelopes and stick conditioning shape the commands' meaning and are set at start-up.
LIVE_GAINS = {
    "altitude.k_h": ("altitude", "k_h"),
    "altitude.k_hdot": ("altitude", "k_hdot"),
    "lateral.trc_k_p": ("lateral.trc", "k_p"),
    "lateral.trc_k_i": ("lateral.trc", "k_i"),
    "lateral.trc_k_ff": ("lateral.trc", "k_ff"),
    "position_hold.k_p": ("hold", "k_p"),
    "position_hold.v_max_mps": ("hold", "v_max"),
}


class CommandFilter:
    """Stick + aircraft outputs -> FilterOutput, one call per controller step."""

    def __init__(self, params: dict | None = None, dt_s: float | None = None):
        p = COMMAND_FILTER_SCHEMA.resolve(params or {})
        self.p = p
        self.dt_s = float(p["dt_s"] if dt_s is None else dt_s)
        self.bounds = PhaseBoundaries(
            p["phase.v_min_mps"],
            p["phase.v_ht_mps"],
            p["phase.v_tc_mps"],
            p["phase.v_max_mps"],
            p["phase.tilt_cruise_max_rad"],
        )
        self.cond = StickConditioner(p["stick.dead_zone"], p["stick.tau_s"])
        self.forward = ForwardFilter(
            p["forward.vdot_max_mps2"],
            p["forward.vdot_min_mps2"],
            p["forward.delta_th"],
            p["forward.k_omega"],
            p["phase.v_ht_mps"],
            p["phase.v_min_mps"],
            p["phase.v_max_mps"],
            p["forward.k_envelope"],
        )
        self.altitude = AltitudeFilter(p)
        self.lateral = LateralFilter(p)
        self.yaw = YawFilter(p)
        self.hold = PositionHold(
            p["position_hold.k_p"], p["position_hold.v_max_mps"], p["position_hold.capture_speed_mps"]
        )
        self._phi_prev: float | None = None
        self._t_prev: float | None = None
        self.initialised = False
        # the sub-filters' arithmetic as one compiled kernel (filter_kernel; False: the sub-filter
        # objects step in the interpreter, as they always do with the position hold enabled)
        self.compiled = True
        self._kp = self._kernel_params()
        self._ko = np.zeros(K.N_OUT)
        K.warm_up()

    def set_gains(self, changes: dict) -> None:
        """Take new values of LIVE_GAINS (flat names) from the next step on, each checked against
        COMMAND_FILTER_SCHEMA (ParamError naming it and its range); a name outside LIVE_GAINS is a
        ValueError. The filter states carry on."""
        bad = sorted(set(changes) - set(LIVE_GAINS))
        if bad:
            raise ValueError(f"not tunable while running: {', '.join(bad)}")
        checked = COMMAND_FILTER_SCHEMA.resolve(changes, where="CommandFilter.set_gains", defaults=False)
        for name, value in checked.items():
            path, attr = LIVE_GAINS[name]
            obj = self
            for part in path.split("."):
                obj = getattr(obj, part)
            setattr(obj, attr, value)
        self.p = {**self.p, **checked}
        self._kp = self._kernel_params()

    def _kernel_params(self) -> np.ndarray:
        """filter_kernel's parameter array from the sub-filters' (and the filter's) parameters."""
        p, f, a, lat, t, y = self.p, self.forward, self.altitude, self.lateral, self.lateral.trc, self.yaw
        k = np.zeros(K.N_PAR)
        k[K.P_DEAD], k[K.P_TAU_STICK] = self.cond.width, self.cond.tau_s
        k[K.P_F_VDOT_MAX], k[K.P_F_VDOT_MIN], k[K.P_F_V_MIN], k[K.P_F_V_MAX] = f.vdot_max, f.vdot_min, f.v_min, f.v_max
        k[K.P_F_K_ENV], k[K.P_F_R_TH], k[K.P_F_K_OMEGA], k[K.P_F_K_ZETA] = f.k_env, f.hd.r_th, f.hd.k_omega, f.hd.k_zeta
        k[K.P_A_HDOT_MAX], k[K.P_A_HDOT_MIN], k[K.P_A_K_H], k[K.P_A_K_HDOT] = a.hdot_max, a.hdot_min, a.k_h, a.k_hdot
        k[K.P_A_DECEL], k[K.P_A_SINK_TD], k[K.P_A_MARGIN], k[K.P_A_H_ERR] = a.decel_funnel, a.sink_td, a.margin, a.h_err
        k[K.P_A_H_MAX], k[K.P_A_V_Z_MAX], k[K.P_A_VDOT_Z_MAX] = a.h_max, a.v_z_max, a.vdot_z_max
        k[K.P_A_VDOT_X_MIN] = a.vdot_x_min
        k[K.P_L_V_HT], k[K.P_L_V_TC], k[K.P_L_A_HOVER], k[K.P_L_PHI_TURN] = (
            lat.v_ht,
            lat.v_tc,
            lat.a_hover,
            lat.phi_turn,
        )
        k[K.P_L_V_Y_MAX], k[K.P_L_PSI_DOT_MAX], k[K.P_L_PHI_MAX] = lat.v_y_max, lat.psi_dot_max, lat.phi_max
        k[K.P_L_A_SD_MAX], k[K.P_L_R_TH], k[K.P_L_K_OMEGA] = lat.a_sd_max, lat.hd.r_th, lat.hd.k_omega
        k[K.P_L_K_ZETA] = lat.hd.k_zeta
        k[K.P_T_K_P], k[K.P_T_K_I], k[K.P_T_K_FF], k[K.P_T_TAU], k[K.P_T_A_MAX] = t.k_p, t.k_i, t.k_ff, t.tau, t.a_max
        k[K.P_Y_V_HT], k[K.P_Y_V_TC], k[K.P_Y_PSI_DOT_MAX] = y.v_ht, y.v_tc, y.psi_dot_max
        k[K.P_Y_INTEGRATE] = 1.0 if y.integrate_turn else 0.0
        k[K.P_PHI_TAU], k[K.P_V_MIN], k[K.P_V_MAX] = (
            p["limits.phi_dot_tau_s"],
            p["phase.v_min_mps"],
            p["phase.v_max_mps"],
        )
        k[K.P_V_Y_MAX], k[K.P_PHI_DOT_MAX] = p["lateral.v_y_max_mps"], p["limits.phi_dot_max_radps"]
        k[K.P_V_HT] = p["phase.v_ht_mps"]
        k[K.P_TWO] = 2.0  # the exponent of the funnels' squares (filter_kernel._squared)
        return k

    def _phi_rate(self, phi_d: float, dt: float) -> float:
        """phi_dot_d (rad/s): phi_d (rad) through the derivative filter s / (tau s + 1),
        tau = limits.phi_dot_tau_s, discretised as y_k = (phi_k - x_{k-1}) a / dt,
        x_k = x_{k-1} + a (phi_k - x_{k-1}), a = 1 - exp(-dt / tau): a ramp of phi_d gives its
        slope exactly once settled, a step decays by exp(-dt / tau) per step, and tau = 0 (a = 1)
        is the difference quotient (phi_k - phi_{k-1}) / dt. 0 at the first step after a reset."""
        x = self._phi_prev
        if x is None or dt <= 0.0:
            self._phi_prev = phi_d
            return 0.0
        tau = float(self.p["limits.phi_dot_tau_s"])
        a = 1.0 if tau <= 0.0 else 1.0 - math.exp(-dt / tau)
        e = phi_d - x
        self._phi_prev = x + a * e
        return e * a / dt

    def reset(self, outputs: AircraftOutputs) -> None:
        """Initialise every filter state with the current aircraft state (sec:pilotcontrol)."""
        _check_finite(outputs)
        v = np.asarray(outputs.v_c_mps, dtype=float)
        phi, _, psi = (float(a) for a in outputs.euler_rad)
        self.cond.reset()
        self.forward.reset(v[0])
        self.lateral.reset(v[1])
        self.altitude.reset(outputs.altitude_m)
        self.yaw.reset(psi, wind_correction_angle(psi, outputs.beta_rad, outputs.chi_rad), v[0])
        self.hold.reset()
        self._phi_prev = None
        self._t_prev = float(outputs.t_s)
        self.initialised = True
        self._kp = self._kernel_params()

    def step(self, stick, outputs: AircraftOutputs, released: bool = False, dt_s: float | None = None) -> FilterOutput:
        """One step with stick = (dx, dy, dz, dh) in [-1, 1] and the aircraft outputs at t_s.

        The step length is ``dt_s`` if given, else the time since the previous outputs when that is
        in (0, 10 dt_nominal], else the nominal dt_s. Outputs older than the previous ones (a
        restarted simulation) re-initialise the filter with the current state. A non-finite
        aircraft output is a ValueError naming the field, raised before any state changes; the
        outputs are read (and checked) once, as Python floats, and the sub-filters get floats.
        """
        v = _floats(outputs.v_c_mps)
        euler = _floats(outputs.euler_rad)
        r_n = _floats(outputs.r_n_m)
        tilt_l = _floats(outputs.actuators[TILT])
        h, h_hat = float(outputs.altitude_m), float(outputs.h_hat_m)
        chi, beta = float(outputs.chi_rad), float(outputs.beta_rad)
        if not all(map(math.isfinite, (*v, *euler, *r_n, *tilt_l, h, h_hat, chi, beta))):
            _check_finite(outputs)  # raises, naming the field
        t = float(outputs.t_s)
        if not self.initialised or (self._t_prev is not None and t < self._t_prev):
            self.reset(outputs)
        if dt_s is None:
            gap = t - self._t_prev
            dt = gap if 0.0 < gap <= 10.0 * self.dt_s else self.dt_s
        else:
            dt = float(dt_s)
        self._t_prev = t
        p = self.p
        raw = _floats(stick)
        if len(raw) != 4:
            raise ValueError(f"stick = {stick} is not 4 deflections (dx, dy, dz, dh)")
        released = released or not all(map(math.isfinite, raw))
        if released:
            self.cond.reset()
        v_x = v[0]
        psi = euler[2]
        tilt = sum(tilt_l) / len(tilt_l)
        eta = funnel_eta(max(0.0, h_hat), p["funnel.h_f_m"])
        beta_k = wind_correction_angle(psi, beta, chi)
        on_ground = bool(getattr(outputs, "on_ground", False))
        if on_ground:
            # weight on wheels (CONTROLLER.md "Ground handling"): the heading is held at the one the
            # ground imposes and the yaw stick acts from lift-off (on the skids a yaw-rate command
            # only winds the heading reference up against the friction). The forward and sideward
            # commands need nothing: the HAT funnel gives none at h_HAT = 0, and they decay smoothly
            self.yaw.reset(psi, beta_k, v_x)
            self.hold.reset()
        if self.compiled and not p["position_hold.enabled"]:
            return self._step_compiled(t, raw, released, on_ground, dt, eta, h, h_hat, v, beta_k, tilt)
        if released:
            dx = dy = dz = dh = 0.0
            cond = [0.0] * 4
        else:
            cond = self.cond.step(raw, dt)
            dx, dy, dz, dh = cond
        if on_ground:
            dz = 0.0

        forward, lateral = self.forward, self.lateral
        v_x_d, vdot_x_d = forward.step(dx, eta, dt)
        v_z_d, vdot_z_d = self.altitude.step(dh, eta, vdot_x_d, h, h_hat, v[2], dt)
        damped = forward.damped()
        dead = p["stick.dead_zone"]
        centred = released or (abs(raw[0]) <= dead and abs(raw[1]) <= dead)
        hold_active = p["position_hold.enabled"] and centred and damped and v_x <= p["phase.v_ht_mps"]
        dv_x, dv_y = self.hold.step(hold_active, r_n, psi, v)
        phi_d = lateral.step(dy, eta, v_x, v[1], vdot_z_d, dt, v_y_offset=dv_y)
        psi_d, psi_dot_d = self.yaw.step(dz, v_x, beta_k, lateral.psi_dot_c, dt)

        phi_dot_max, v_y_max = p["limits.phi_dot_max_radps"], p["lateral.v_y_max_mps"]
        phi_dot_d = self._phi_rate(phi_d, dt)
        return FilterOutput(
            t_s=t,
            v_c_d_mps=np.array(
                [
                    min(max(v_x_d + dv_x, p["phase.v_min_mps"]), p["phase.v_max_mps"]),
                    min(max(lateral.v_y_d + dv_y, -v_y_max), v_y_max),
                    v_z_d,
                ]
            ),
            v_c_dot_d_mps2=np.array([vdot_x_d, lateral.v_y_d_dot, vdot_z_d]),
            euler_d_rad=np.array([phi_d, 0.0, psi_d]),
            euler_dot_d_radps=np.array([min(max(phi_dot_d, -phi_dot_max), phi_dot_max), 0.0, psi_dot_d]),
            channel_mode=[
                CMD_VELOCITY if damped else CMD_ACCELERATION,
                CMD_VELOCITY,
                CMD_VELOCITY,
                CMD_ANGLE,
                CMD_ANGLE,
                CMD_RATE if yaw_fade(v_x, p["phase.v_ht_mps"]) > 0.0 else CMD_ANGLE,
            ],
            h_com_m=self.altitude.h_com,
            h_dot_com_mps=self.altitude.hdot_com,
            psi_dot_c_radps=lateral.psi_dot_c,
            phase=flight_phase(v_x, tilt, self.bounds),
            hat_funnel_eta=eta,
            stick_conditioned=np.array(cond),
            stick_released=bool(released),
        )

    def _step_compiled(self, t, raw, released, on_ground, dt, eta, h, h_hat, v, beta_k, tilt) -> FilterOutput:
        """The rest of step() without the position hold: the sub-filters' arithmetic in one call of
        filter_kernel.filter_step on their state, which is written back to them."""
        cond, fwd, alt, lat, trc, yaw = self.cond, self.forward, self.altitude, self.lateral, self.lateral.trc, self.yaw
        y, o = cond._y, self._ko
        phi_prev = self._phi_prev
        K.filter_step(
            self._kp, o, not released, not on_ground, *raw, *y, dt, eta, h, h_hat, *v, beta_k, fwd.hd.r, alt.h_com,
            lat.hd.r, trc.v_f.item(0), trc.integ.item(0), yaw.psi_prime, phi_prev is not None,
            0.0 if phi_prev is None else phi_prev,
        )  # fmt: skip
        (
            y0, y1, y2, y3, fwd.hd.r, fwd.vdot_com, alt.h_com, alt.hdot_com, lat.hd.r, lat.a_y_c, psi_dot_c,
            lat.a_trc, v_y_d_dot, trc.v_f[0], trc.integ[0], yaw.psi_prime, yaw.psi_dot_com, self._phi_prev,
            v_x_d, v_y_d, v_z_d, vdot_x_d, vdot_z_d, phi_d, psi_d, phi_dot_d, psi_dot_d, fade,
        ) = o.tolist()  # fmt: skip
        lat.psi_dot_c, lat.v_y_d_dot = psi_dot_c, v_y_d_dot
        cond._y = [y0, y1, y2, y3]
        self.hold.r_hold = None
        return FilterOutput(
            t_s=t,
            v_c_d_mps=np.array([v_x_d, v_y_d, v_z_d]),
            v_c_dot_d_mps2=np.array([vdot_x_d, v_y_d_dot, vdot_z_d]),
            euler_d_rad=np.array([phi_d, 0.0, psi_d]),
            euler_dot_d_radps=np.array([phi_dot_d, 0.0, psi_dot_d]),
            channel_mode=[
                CMD_VELOCITY if fwd.hd.r <= fwd.hd.r_th else CMD_ACCELERATION,
                CMD_VELOCITY,
                CMD_VELOCITY,
                CMD_ANGLE,
                CMD_ANGLE,
                CMD_RATE if fade > 0.0 else CMD_ANGLE,
            ],
            h_com_m=alt.h_com,
            h_dot_com_mps=alt.hdot_com,
            psi_dot_c_radps=psi_dot_c,
            phase=flight_phase(v[0], tilt, self.bounds),
            hat_funnel_eta=eta,
            stick_conditioned=np.array([0.0] * 4 if released else cond._y),
            stick_released=bool(released),
        )
