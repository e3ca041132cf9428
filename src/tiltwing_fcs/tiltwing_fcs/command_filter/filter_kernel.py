"""Compiled (numba) arithmetic of one CommandFilter step (sec:pilotcontrol, fig:comfilter_architecture).

The laws of conditioning.py (dead zone, rescale, low-pass), forward.py (forward acceleration
command, hover damping eq:hover_damping, speed envelope), altitude.py, lateral.py (effectiveness,
eq:phi_dot_turn, hover-damped sideward speed, TRC eq:trc_filter, roll command), yaw.py and
CommandFilter._phi_rate, in that order and with the same IEEE operations, on Python floats: the
state comes from and goes back to the sub-filter objects, which stay the documented (and
separately tested) implementation of each law. min/max are written as the comparisons CPython's
min(a, b) and max(a, b) make (the first argument unless the second is smaller / larger), so the
compiled step gives the interpreted one's values (signed zeros included). The outer position hold
is not here: with it enabled CommandFilter runs the sub-filters in the interpreter.

All in one file for numba's cache (cache=True, __pycache__ next to this file). NUMBA_DISABLE_JIT=1
runs it as plain Python; ``filter_step.py_func`` is the interpreted code.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from tiltwing_common.frames import G_MPS2

_jit = numba.njit(cache=True)

# entries of the parameter array (CommandFilter._kernel_params)
(
    P_DEAD, P_TAU_STICK, P_F_VDOT_MAX, P_F_VDOT_MIN, P_F_V_MIN, P_F_V_MAX, P_F_K_ENV, P_F_R_TH, P_F_K_OMEGA,
    P_F_K_ZETA, P_A_HDOT_MAX, P_A_HDOT_MIN, P_A_K_H, P_A_K_HDOT, P_A_DECEL, P_A_SINK_TD, P_A_MARGIN,
    P_A_H_ERR, P_A_H_MAX, P_A_V_Z_MAX, P_A_VDOT_Z_MAX, P_A_VDOT_X_MIN, P_L_V_HT, P_L_V_TC, P_L_A_HOVER,
    P_L_PHI_TURN, P_L_V_Y_MAX, P_L_PSI_DOT_MAX, P_L_PHI_MAX, P_L_A_SD_MAX, P_L_R_TH, P_L_K_OMEGA, P_L_K_ZETA,
    P_T_K_P, P_T_K_I, P_T_K_FF, P_T_TAU, P_T_A_MAX, P_Y_V_HT, P_Y_V_TC, P_Y_PSI_DOT_MAX, P_Y_INTEGRATE,
    P_PHI_TAU, P_V_MIN, P_V_MAX, P_V_Y_MAX, P_PHI_DOT_MAX, P_V_HT, P_TWO,
) = range(49)  # fmt: skip
N_PAR = 49
# entries of the output array: the sub-filters' new state, then the commands
(
    O_Y0, O_Y1, O_Y2, O_Y3, O_F_R, O_F_VDOT_COM, O_A_H_COM, O_A_HDOT_COM, O_L_R, O_L_A_Y_C, O_L_PSI_DOT_C,
    O_L_A_TRC, O_L_V_Y_D_DOT, O_T_V_F, O_T_INTEG, O_Y_PSI_PRIME, O_Y_PSI_DOT_COM, O_PHI_PREV,
    O_V_X_D, O_V_Y_D, O_V_Z_D, O_VDOT_X_D, O_VDOT_Z_D, O_PHI_D, O_PSI_D, O_PHI_DOT_D, O_PSI_DOT_D, O_YAW_FADE,
) = range(28)  # fmt: skip
N_OUT = 28


@_jit
def _max(a, b):
    """CPython's max(a, b) on floats."""
    return b if b > a else a


@_jit
def _min(a, b):
    """CPython's min(a, b) on floats."""
    return b if b < a else a


@_jit
def _clip01(x):
    return _min(1.0, _max(0.0, x))


@_jit
def _squared(x, two):
    """x ** 2 as the interpreter computes it, the platform's pow(x, 2.0): with the exponent a
    run-time value (p[P_TWO] = 2.0) the compiler cannot turn it into x * x, which differs from
    pow in the last bit for about one argument in a thousand."""
    return x**two


@_jit
def _hover_damping(r, u, dt, r_th, k_omega, k_zeta):
    """HoverDamping.step: r after dt with the held input u (eq:hover_damping)."""
    if r > r_th:
        r += u * dt
    elif k_zeta <= 0.0:
        r += k_omega * (u - k_zeta * r) * dt
    else:
        r_eq = u / k_zeta
        r = r_eq + (r - r_eq) * math.exp(-k_omega * k_zeta * dt)
    return r


@_jit
def filter_step(p, out, use_stick, yaw_stick, s0, s1, s2, s3, y0, y1, y2, y3, dt, eta, h, h_hat, v_x, v_y, v_z, beta_k,
                r_f, h_com, r_l, v_f, integ, psi_prime, has_prev, phi_prev):  # fmt: skip
    """One step: p (N_PAR) the parameters, out (N_OUT) written; use_stick False = released stick
    (deflections 0, low-pass state y left as it is); yaw_stick False = the conditioned yaw input
    is not used (weight on wheels); s the raw deflections (finite), y the
    low-pass state, dt (s), eta the HAT funnel factor, h and h_HAT (m), v^C (m/s), beta^K (rad),
    then the state of the forward (r_f), altitude (h_com), lateral (r_l), TRC (v_f, integ) and
    yaw (psi') filters and of the phi_d derivative filter (has_prev False: first step)."""
    # conditioning.StickConditioner.step
    if use_stick:
        w = p[P_DEAD]
        a = 1.0 - math.exp(-dt / p[P_TAU_STICK]) if p[P_TAU_STICK] > 0.0 else 1.0
        yy = (y0, y1, y2, y3)
        ss = (s0, s1, s2, s3)
        for i in range(4):
            d = _min(_max(ss[i], -1.0), 1.0)
            mag = _max((abs(d) - w) / (1.0 - w), 0.0)
            u = mag if d > 0.0 else -mag if d < 0.0 else 0.0
            out[O_Y0 + i] = u if p[P_TAU_STICK] <= 0.0 else yy[i] + a * (u - yy[i])
        dx, dy, dz, dh = out[O_Y0], out[O_Y1], out[O_Y2], out[O_Y3]
    else:
        out[O_Y0], out[O_Y1], out[O_Y2], out[O_Y3] = y0, y1, y2, y3
        dx = dy = dz = dh = 0.0
    if not yaw_stick:
        dz = 0.0
    # forward.ForwardFilter.step
    vdot_max, vdot_min = p[P_F_VDOT_MAX], p[P_F_VDOT_MIN]
    v_old = r_f
    vdot_com = eta * (dx * vdot_max if dx >= 0.0 else -dx * vdot_min)
    r = _hover_damping(v_old, vdot_com, dt, p[P_F_R_TH], p[P_F_K_OMEGA], p[P_F_K_ZETA])
    rate = (r - v_old) / dt
    hi = _min(vdot_max, p[P_F_K_ENV] * (eta * p[P_F_V_MAX] - v_old))
    lo = _max(vdot_min, p[P_F_K_ENV] * (eta * p[P_F_V_MIN] - v_old))
    vdot_x_d = _max(_min(rate, hi), lo)
    v_x_d = v_old + vdot_x_d * dt
    out[O_F_R], out[O_F_VDOT_COM] = v_x_d, vdot_com
    # altitude.AltitudeFilter.step
    eta_dec = _squared(_clip01((vdot_x_d - p[P_A_VDOT_X_MIN]) / p[P_A_DECEL]), p[P_TWO])
    if dh >= 0.0:
        hdot_com = dh * p[P_A_HDOT_MAX]
    else:
        hdot_com = dh * _max(-p[P_A_HDOT_MIN] * eta * eta_dec, p[P_A_SINK_TD])
    upper = _min(h + p[P_A_H_ERR], p[P_A_H_MAX])
    lower = _min(_max(h - p[P_A_H_ERR], h - h_hat - p[P_A_MARGIN]), upper)
    h_com = _min(_max(h_com + hdot_com * dt, lower), upper)
    v_z_d = -p[P_A_K_H] * (h_com - h)
    vdot_z_d = -p[P_A_K_HDOT] * (hdot_com + v_z)
    v_z_d = _min(_max(v_z_d, -p[P_A_V_Z_MAX]), p[P_A_V_Z_MAX])
    vdot_z_d = _min(_max(vdot_z_d, -p[P_A_VDOT_Z_MAX]), p[P_A_VDOT_Z_MAX])
    out[O_A_H_COM], out[O_A_HDOT_COM] = h_com, hdot_com
    # lateral.LateralFilter.step (v_y_offset 0: no position hold)
    v_ht, v_tc = p[P_L_V_HT], p[P_L_V_TC]
    w_c = _clip01((v_x - v_ht) / (v_tc - v_ht))
    a_y_c = dy * ((1.0 - w_c) * p[P_L_A_HOVER] + w_c * G_MPS2 * math.tan(p[P_L_PHI_TURN]))
    psi_dot_max = p[P_L_PSI_DOT_MAX]
    psi_dot_c = 0.0 if v_x <= v_ht else _min(_max(a_y_c / v_x, -psi_dot_max), psi_dot_max)
    a_turn = psi_dot_c * v_x
    sideward = eta * (a_y_c - a_turn)
    v_old = r_l
    dv_max = p[P_L_A_SD_MAX] * dt
    v_y_d = _min(
        _max(_hover_damping(v_old, sideward, dt, p[P_L_R_TH], p[P_L_K_OMEGA], p[P_L_K_ZETA]), v_old - dv_max),
        v_old + dv_max,
    )
    v_y_d = _min(_max(v_y_d, -p[P_L_V_Y_MAX]), p[P_L_V_Y_MAX])
    v_y_d_dot = (v_y_d - v_old) / dt
    # trc.TrcFilter.step_scalar(v_y_d, v_y, dt, 1 - w_c)
    w_fb = 1.0 - w_c
    tau, k_i = p[P_T_TAU], p[P_T_K_I]
    v_d = v_y_d + 0.0  # the position hold's (zero) offset, as the interpreted step adds it
    ff = p[P_T_K_FF] * (v_d - v_f) / tau
    v_f = v_f + (1.0 - math.exp(-dt / tau)) * (v_d - v_f)
    e = v_f - v_y
    integ = integ + w_fb * e * dt
    if k_i > 0.0:
        lim = p[P_T_A_MAX] / k_i
        integ = _min(_max(integ, -lim), lim)
    a = w_fb * (p[P_T_K_P] * e + k_i * integ) + ff
    a_sd_max = p[P_L_A_SD_MAX]
    a_trc = _min(_max(a, -a_sd_max), a_sd_max)
    phi_c = math.atan(a_trc / (G_MPS2 - vdot_z_d))
    phi_d = phi_c + math.atan(psi_dot_c * v_x / G_MPS2)
    phi_d = _min(_max(phi_d, -p[P_L_PHI_MAX]), p[P_L_PHI_MAX])
    out[O_L_R], out[O_L_A_Y_C], out[O_L_PSI_DOT_C], out[O_L_A_TRC] = v_y_d, a_y_c, psi_dot_c, a_trc
    out[O_L_V_Y_D_DOT], out[O_T_V_F], out[O_T_INTEG] = v_y_d_dot, v_f, integ
    # yaw.YawFilter.step
    y_v_ht, y_psi_dot_max = p[P_Y_V_HT], p[P_Y_PSI_DOT_MAX]
    fade = _squared(_clip01(1.0 - v_x / y_v_ht), p[P_TWO])
    psi_dot_com = y_psi_dot_max * fade * dz
    rate = psi_dot_com + (psi_dot_c if p[P_Y_INTEGRATE] != 0.0 else 0.0)
    rate = _min(_max(rate, -y_psi_dot_max), y_psi_dot_max)
    psi_prime += rate * dt
    psi_d = psi_prime + _clip01((v_x - y_v_ht) / (p[P_Y_V_TC] - y_v_ht)) * beta_k
    out[O_Y_PSI_PRIME], out[O_Y_PSI_DOT_COM] = psi_prime, psi_dot_com
    # CommandFilter._phi_rate
    if not has_prev or dt <= 0.0:
        out[O_PHI_PREV] = phi_d
        phi_dot_d = 0.0
    else:
        tau = p[P_PHI_TAU]
        a = 1.0 if tau <= 0.0 else 1.0 - math.exp(-dt / tau)
        e = phi_d - phi_prev
        out[O_PHI_PREV] = phi_prev + a * e
        phi_dot_d = e * a / dt
    # the commands (CommandFilter.step, no position hold)
    out[O_V_X_D] = _min(_max(v_x_d + 0.0, p[P_V_MIN]), p[P_V_MAX])
    out[O_V_Y_D] = _min(_max(v_y_d + 0.0, -p[P_V_Y_MAX]), p[P_V_Y_MAX])
    out[O_V_Z_D], out[O_VDOT_X_D], out[O_VDOT_Z_D] = v_z_d, vdot_x_d, vdot_z_d
    out[O_PHI_D], out[O_PSI_D] = phi_d, psi_d
    out[O_PHI_DOT_D] = _min(_max(phi_dot_d, -p[P_PHI_DOT_MAX]), p[P_PHI_DOT_MAX])
    out[O_PSI_DOT_D], out[O_YAW_FADE] = rate, _squared(_clip01(1.0 - v_x / p[P_V_HT]), p[P_TWO])


def warm_up() -> None:
    """Compile (first run: a few s) or load from the cache the kernel, with the argument types
    CommandFilter passes (float64 arrays, Python floats and bools)."""
    p = np.ones(N_PAR)
    p[P_L_V_TC] = p[P_Y_V_TC] = 2.0  # V_t/c above V_h/t
    p[P_DEAD], p[P_TWO] = 0.1, 2.0
    filter_step(p, np.zeros(N_OUT), True, True, *([0.0] * 8), 0.01, *([0.0] * 13), True, 0.0)
