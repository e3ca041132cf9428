"""Compiled (numba) arithmetic of the controller's air step (controller.Controller.step).

Three kernels, on float64 arrays the controller holds (loop state, parameters, work buffers):

* ``pt2_step`` and ``inner_step``: the reference models, reference_model.LimitedSecondOrder and
  InnerReference (re-exported by reference_kernels, whose module docstring describes them);
* ``prepare``, ``finish`` (``finish_into``): the allocation QP's data and read-out, allocation.py
  (re-exported by allocation_kernels, whose module docstring gives the algebra);
* ``tilt_step``: tilt_control.TiltControl.step (force-direction tilt feedback, pitch support);
* ``pre_qp``: everything before the allocation QP (CONTROLLER.md steps 1-4): the hover roll
  correction, the hedged reference models (reference_kernels.inner_step), the velocity loop with
  its integrators, the required and measured specific force (ndi.py), the angular-rate loop's
  desired moment, the force residual's low-pass (force_now), the tilt step and the
  allocation's data (demanded change dnu, credited effectiveness, linearisation point, preferred
  setting, last command);
* ``post_qp``: after it (step 5): the command u, the hedge for the next step, the status numbers
  and the saturation flags.

Each line follows the Python it replaces (ndi.py, tilt_control.py, reference_model.py, the
controller's step) term by term and in the same order of operations, and ``min``/``max`` are
written as the comparisons Python's builtins make (``_mn``, ``_mx``), so the compiled step gives
the interpreter's numbers (tests compare). Three-vectors are scalars here: per step these are some
five hundred scalar operations, which the interpreter spends most of its time dispatching.

All in one file for numba's cache (cache=True, __pycache__ next to this file): numba keys a cached
function on its own file only, so a kernel calling one defined in another file would keep the
old compiled code after that file changed; the controller's step calls the reference models'
and the tilt's kernels, so they are here. NUMBA_DISABLE_JIT=1
runs them as plain Python; ``<kernel>.py_func`` is the interpreted reference.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True)

# --- layout of the controller's arrays ------------------------------------------------------------
# inputs (Controller._gather): command v^C_d, v_dot^C_d, Theta_d, Theta_dot_d; state r^N, Theta,
# v^B, omega^B (these four contiguous: the effectiveness's x), v^C, v_dot^B; actual actuators u
I_VD, I_VDD, I_ED, I_EDD, I_RN, I_EUL, I_VB, I_OM, I_VC, I_VBD, I_U = (0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30)
N_IN = 45
# loop state: velocity integrators, hedge, pitch support, force residual (valid flag, f_x, f_z)
S_INT, S_HEDGE, S_SUP, S_FRV, S_FRX, S_FRZ = 0, 3, 9, 10, 11, 12
N_STATE = 13
# parameters: mass, g, dt, turn-coordination fade of the roll correction, live gains (LIVE_GAINS),
# inertia and its inverse (row-major), tilt and support constants
(
    P_M,
    P_G,
    P_DT,
    P_CVMIN,
    P_CVSPAN,
    P_KVY,
    P_LIM,
    P_IMAX,
    P_RGAIN,
    P_RELAX,
    P_TSUMMAX,
    P_CTILT,
    P_H0,
    P_H1,
    P_TLO,
    P_THI,
) = range(16)
P_KV, P_KI, P_KP, P_KD, P_HMAX, P_J, P_JINV = 16, 19, 22, 25, 28, 34, 43
N_PAR = 52
# work buffer written by pre_qp and read by post_qp: desired nu, present nu plus the tilt's share,
# the demanded change, the tilt step's outputs (command, support, demand)
W_NUDES, W_NUNOW, W_DNU, W_TILT = 0, 5, 10, 15
N_WORK = 18
# status numbers (post_qp's new array): nu_desired, nu_achieved, hedge, v^C_ref, Theta_ref
O_NUDES, O_NUACH, O_HEDGE, O_VREF, O_EREF = 0, 5, 10, 16, 19
N_OUT = 22
# tilt_control arrays: constants; the schedule is two more arrays; the state is [delta_cmd]
T_LO, T_HI, T_RATE, T_KPS, T_SUPMAX, T_STEPMAX, T_FREF, T_WSCHED, T_VFULL, T_VOFF = range(10)
N_TPAR = 10
# u layout (tiltwing_common.actuator_layout): thrusts 0..7, tilts 8, 9, elevons 10..13, air brake 14
TILT_FRONT, TILT_REAR, ELEVON0 = 8, 9, 10


# --- reference models (reference_model.py) ---------------------------------------------------------
# rows of the parameter array: value, rate and acceleration bounds, then the rate gain
# k_rate = omega_0 / (2 zeta) and the acceleration gain k_acc = 2 zeta omega_0
LO, HI, RATE_LO, RATE_HI, ACC_LO, ACC_HI, K_RATE, K_ACC = range(8)


@_jit
def pt2_step(x, par, inp, dt, out):
    """Advance every channel i by dt (s) in place and write its outputs at the current step.

    x (2, n): sigma, sigma_dot (updated); par (8, n): rows LO..K_ACC; inp (4, n): sigma_d,
    sigma_dot_d, hedge (on sigma_ddot), hedge_rate (on sigma_dot); out (3, n): sigma, the
    reported sigma_dot (hedged, bounded) and sigma_ddot of the current step."""
    sqrt = math.sqrt
    for i in range(x.shape[1]):
        s, sd = x[0, i], x[1, i]
        sdi, sddi, hi_, hri = inp[0, i], inp[1, i], inp[2, i], inp[3, i]
        lo, hi, r_lo, r_hi = par[LO, i], par[HI, i], par[RATE_LO, i], par[RATE_HI, i]
        a_lo, a_hi, kr, ka = par[ACC_LO, i], par[ACC_HI, i], par[K_RATE, i], par[K_ACC, i]
        # clip(x, a, b) written as two comparisons
        v = lo if sdi < lo else sdi
        e = (hi if v > hi else v) - s
        v = kr * e + sddi
        v = r_lo if v < r_lo else v
        rate_c = r_hi if v > r_hi else v
        v = ka * (rate_c - sd)
        v = a_lo if v < a_lo else v
        acc = (a_hi if v > a_hi else v) - hi_
        # exact rate limit on sigma_dot after the step, hedge included, tightened near the value
        # bounds to the braking rate b(d) = min(k d, sqrt(a d)) (k d for d <= 0): no overshoot
        s_pred = s + sd * dt
        d = hi - s_pred
        up = kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d))
        up = r_lo if up < r_lo else (r_hi if up > r_hi else up)
        d = s_pred - lo
        dn = -(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d)))
        dn = r_hi if dn > r_hi else (r_lo if dn < r_lo else dn)
        v = (dn - sd) / dt
        acc = v if acc < v else acc
        v = (up - sd) / dt
        acc = v if acc > v else acc
        sd_next = sd + acc * dt
        # the hedged rate obeys the same bounds (the reference never outruns tab:Vars)
        d = hi - s
        up = kr * d if d <= 0.0 else min(kr * d, sqrt(-a_lo * d))
        up = r_lo if up < r_lo else (r_hi if up > r_hi else up)
        d = s - lo
        dn = -(kr * d if d <= 0.0 else min(kr * d, sqrt(a_hi * d)))
        dn = r_hi if dn > r_hi else (r_lo if dn < r_lo else dn)
        v = sd - hri
        v = dn if v < dn else v
        out[0, i] = s
        out[1, i] = up if v > up else v
        out[2, i] = acc
        v = 0.5 * (sd + sd_next) - hri
        v = dn if v < dn else v
        x[0, i] = s + (up if v > up else v) * dt
        x[1, i] = sd_next


# entries of InnerReference's constant array: turn-coordination fade speeds, configured roll bounds, g
C_VMIN, C_VFULL, C_PHI_LO, C_PHI_HI, C_G = range(5)


@_jit
def inner_step(vx, vpar, vin, vout, ax, apar, ain, aout, cst, psi, dt, v_d, v_dot_d, e_d, e_dot_d, hedge6):
    """One step of InnerReference (reference_model.InnerReference.step_lists, module docstring
    there): velocity model vx/vpar with the hedge on its rate, Euler model ax/apar with the hedge on
    its acceleration; psi_d unwrapped onto the running heading reference, the roll value bound set
    to the coordinated roll bound, the coordination rate (bounded by the psi rate bound) added to
    the heading output and integrated in psi[0]. vin/ain (4, 3) are work arrays; the outputs are
    vout/aout (3, 3): sigma, sigma_dot, sigma_ddot per channel."""
    for i in range(3):
        vin[0, i] = v_d[i]
        vin[1, i] = v_dot_d[i]
        vin[2, i] = 0.0
        vin[3, i] = hedge6[i]
    pt2_step(vx, vpar, vin, dt, vout)
    psi_model = ax[0, 2]
    a = e_d[2] - psi_model
    e2 = psi_model + ((a + math.pi) % (2.0 * math.pi) - math.pi)  # frames.wrap_pi
    v_min, v_full, g = cst[C_VMIN], cst[C_VFULL], cst[C_G]
    span = v_full - v_min
    span = 1e-9 if 1e-9 > span else span
    v0 = vout[0, 0]
    v_eff = v_min if v_min > v0 else v0  # max(v, v_min)
    # coordinated roll bound (InnerReference.coordinated_roll_bound)
    w = (v0 - v_min) / span
    w = 0.0 if 0.0 > w else w
    w = 1.0 if 1.0 < w else w
    phi_lo, phi_hi = cst[C_PHI_LO], cst[C_PHI_HI]
    full = -phi_lo
    full = phi_hi if phi_hi > full else full
    if w == 0.0:
        b = full
    else:
        b = math.atan(apar[RATE_HI, 2] * v_eff / (g * w))
        b = b if b < full else full
    apar[LO, 0] = -b if -b > phi_lo else phi_lo
    apar[HI, 0] = b if b < phi_hi else phi_hi
    for i in range(3):
        ain[0, i] = e_d[i]
        ain[1, i] = e_dot_d[i]
        ain[2, i] = hedge6[3 + i]
        ain[3, i] = 0.0
    ain[0, 2] = e2
    pt2_step(ax, apar, ain, dt, aout)
    # turn coordination (reference_model.coordination_rate), within the psi rate bound
    rate = 0.0 if w == 0.0 else w * g * math.tan(aout[0, 0]) / v_eff
    lo = apar[RATE_LO, 2] - aout[1, 2]
    rate = lo if lo > rate else rate
    hi = apar[RATE_HI, 2] - aout[1, 2]
    rate = hi if hi < rate else rate
    aout[0, 2] += psi[0]
    aout[1, 2] += rate
    psi[0] += rate * dt


# --- allocation QP data and read-out (allocation.py, allocation_kernels' module docstring) ---------
@_jit
def prepare(
    B,
    dnu,
    u_lin,
    u_prev,
    u_pref,
    lo,
    hi,
    inv_range,
    rate_step,
    nu_scale,
    m_scale_t,
    neg_wp2,
    a_mt,
    l_,
    u_,
    q_,
    blo,
    bhi,
):
    """Write the step's QP data in place: a_mt (n x 5 view of A's data) = M^T, l_/u_ rows 0..4 = c,
    rows 5.. = scaled box, q_[:n] = -W_p^2 s_pref (q_[n:], the residual part, stays 0); blo/bhi = the box in physical units."""
    n, m = lo.shape[0], dnu.shape[0]
    for j in range(n):
        for i in range(m):
            a_mt[j, i] = B[i, j] * m_scale_t[j, i]
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += B[i, j] * (lo[j] - u_lin[j])
        c = (dnu[i] - acc) / nu_scale[i]
        l_[i] = c
        u_[i] = c
    for j in range(n):
        q_[j] = neg_wp2[j] * ((u_pref[j] - lo[j]) * inv_range[j])
        b_lo = max(lo[j], u_prev[j] - rate_step[j])
        b_hi = min(hi[j], u_prev[j] + rate_step[j])
        blo[j] = min(b_lo, b_hi)
        bhi[j] = max(b_lo, b_hi)
        l_[m + j] = (blo[j] - lo[j]) * inv_range[j]
        u_[m + j] = (bhi[j] - lo[j]) * inv_range[j]


@_jit
def finish_into(s, rng, lo, blo, bhi, B, u_lin, dnu, w_nu, lo_tol, hi_tol, tol, u, dnu_ach, at_pos, at_rate):
    """finish() writing u, dnu_achieved, at_position_limit, at_rate_limit into the given arrays;
    returns the residual norm."""
    n, m = lo.shape[0], dnu.shape[0]
    for j in range(n):
        v = min(max(rng[j] * s[j] + lo[j], blo[j]), bhi[j])
        u[j] = v
        at_pos[j] = v <= lo_tol[j] or v >= hi_tol[j]
        at_rate[j] = (v <= blo[j] + tol[j] or v >= bhi[j] - tol[j]) and not at_pos[j]
    rr = 0.0
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += B[i, j] * (u[j] - u_lin[j])
        dnu_ach[i] = acc
        r = (acc - dnu[i]) * w_nu[i]
        rr += r * r
    return math.sqrt(rr)


@_jit
def finish(s, rng, lo, blo, bhi, B, u_lin, dnu, w_nu, lo_tol, hi_tol, tol):
    """(u, dnu_achieved, at_position_limit, at_rate_limit, residual_norm) of the scaled solution s:
    u = lo + range s clipped to the box, dnu_achieved = B (u - u_lin), residual
    || w_nu (dnu_achieved - dnu) ||, flags within tol of a position / of a rate bound."""
    n, m = lo.shape[0], dnu.shape[0]
    u = np.empty(n)
    at_pos = np.empty(n, dtype=np.bool_)
    at_rate = np.empty(n, dtype=np.bool_)
    dnu_ach = np.empty(m)
    r_norm = finish_into(s, rng, lo, blo, bhi, B, u_lin, dnu, w_nu, lo_tol, hi_tol, tol, u, dnu_ach, at_pos, at_rate)
    return u, dnu_ach, at_pos, at_rate, r_norm


# --- controller ---------------------------------------------------------------------------------
@_jit
def _mx(a, b):
    """max(a, b) as Python's builtin: a unless b > a."""
    return b if b > a else a


@_jit
def _mn(a, b):
    """min(a, b) as Python's builtin: a unless b < a."""
    return b if b < a else a


@_jit
def _hypot(a, b):
    """math.hypot(a, b) as the interpreter computes it (CPython 3.10/3.11 vector_norm: scaling by
    a power of two, Veltkamp-Dekker splitting, compensated sums, one square-root correction), not
    the C library's hypot, which differs from it in the last bit for some inputs."""
    x0, x1 = abs(a), abs(b)
    mx = 0.0
    if x0 > mx:
        mx = x0
    if x1 > mx:
        mx = x1
    if math.isinf(mx):
        return mx
    if math.isnan(x0) or math.isnan(x1):
        return math.nan
    if mx == 0.0:
        return mx
    _, max_e = math.frexp(mx)
    csum, frac1, frac2, frac3 = 1.0, 0.0, 0.0, 0.0
    if max_e < -1023:  # subnormal maximum: the plain compensated sum of (x / max)^2
        for x in (x0, x1):
            x = x / mx
            x = x * x
            old = csum
            csum += x
            frac1 += (old - csum) + x
        return mx * math.sqrt(csum - 1.0 + frac1)
    scale = math.ldexp(1.0, -max_e)
    for x in (x0, x1):
        x = x * scale
        t = x * 134217729.0  # Veltkamp constant 2^27 + 1
        hi = t - (t - x)
        lo = x - hi
        v = hi * hi
        old = csum
        csum += v
        frac1 += (old - csum) + v
        v = 2.0 * hi * lo
        old = csum
        csum += v
        frac2 += (old - csum) + v
        frac3 += lo * lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    t = h * 134217729.0
    hi = t - (t - h)
    lo = h - hi
    v = -hi * hi
    old = csum
    csum += v
    frac1 += (old - csum) + v
    v = -2.0 * hi * lo
    old = csum
    csum += v
    frac2 += (old - csum) + v
    v = -lo * lo
    old = csum
    csum += v
    frac3 += (old - csum) + v
    v = csum - 1.0 + (frac1 + frac2 + frac3)
    return (h + v / (2.0 * h)) / scale


@_jit
def tilt_step(tp, sched_v, sched_d, ts, e_x, e_z, bT_x, bT_z, bd_x, bd_z, t_sum, t_sum_max, delta, theta, theta_d, v_x):
    """TiltControl.step (tilt_control.py, module docstring there): advances ts[0] (delta_cmd) and
    returns (delta_cmd, theta_support, iota_d), rad. tp: the T_* constants; sched_v/sched_d the
    preferred-tilt schedule (m/s, rad)."""
    # scheduled tilt (TiltControl.scheduled: linear, held at the ends)
    n = sched_v.shape[0]
    if v_x <= sched_v[0]:
        d_s = sched_d[0]
    else:
        i = 0
        while i < n and sched_v[i] < v_x:  # bisect_left
            i += 1
        if i == n:
            d_s = sched_d[n - 1]
        else:
            f = (v_x - sched_v[i - 1]) / (sched_v[i] - sched_v[i - 1])
            d_s = sched_d[i - 1] + f * (sched_d[i] - sched_d[i - 1])
    d_pref = d_s - delta
    v_full, v_off, step_max, fr = tp[T_VFULL], tp[T_VOFF], tp[T_STEPMAX], tp[T_FREF]
    r = v_x / v_full
    w = tp[T_WSCHED] * _mn(1.0, r * r)
    # Newton step (TiltControl.newton_tilt_step)
    lam = 1e-4
    a11 = bT_x * bT_x + bT_z * bT_z + lam
    a12 = (bT_x * bd_x + bT_z * bd_z) / fr
    a22 = (bd_x * bd_x + bd_z * bd_z) / (fr * fr) + w
    r1 = bT_x * e_x + bT_z * e_z
    r2 = (bd_x * e_x + bd_z * e_z) / fr + w * fr * d_pref
    det = a11 * a22 - a12 * a12
    if not det > 0.0:
        d_newton = 0.0
    else:
        d_t = (a22 * r1 - a12 * r2) / det
        d_scaled = (a11 * r2 - a12 * r1) / det
        if not 0.0 <= t_sum + d_t <= t_sum_max:
            d_t = _mn(_mx(t_sum + d_t, 0.0), t_sum_max) - t_sum
            d_scaled = (r2 - a12 * d_t) / a22
        d_newton = _mx(-step_max, _mn(step_max, d_scaled / fr))
    beta = _mn(_mx((v_off - v_x) / (v_off - v_full), 0.0), 1.0)
    beta *= beta
    d_delta = d_newton
    if beta > 0.0:
        # direction law (TiltControl.direction_tilt_step)
        cd, sd = math.cos(delta), math.sin(delta)
        fx = e_x + t_sum * cd
        fz = e_z - t_sum * sd
        nrm = _hypot(fx, fz)
        if nrm == 0.0:
            d_dir = 0.0
        else:
            sin_a = (-fz * cd - fx * sd) / nrm
            d_dir = math.asin(_mx(-1.0, _mn(1.0, sin_a))) * _mn(1.0, nrm / (0.1 * fr))
        d_delta = (1.0 - beta) * d_newton + beta * _mx(-step_max, _mn(step_max, d_dir))
    iota = delta + d_delta + (theta - theta_d)
    target = _mn(_mx(iota, tp[T_LO]), tp[T_HI])
    prev = ts[0]
    cmd = _mn(_mx(target, prev - tp[T_RATE]), prev + tp[T_RATE])
    ts[0] = cmd
    sup = tp[T_KPS] * _mn(_mx(iota - cmd, -tp[T_SUPMAX]), tp[T_SUPMAX])
    if not math.isfinite(sup):
        sup = 0.0
    return cmd, sup, iota


@_jit
def check_inputs(x, on_ground, h_dot_com, liftoff_hdot, level):
    """-1 if an input is not finite (nothing is changed: the caller raises), 1 for the ground hold
    (weight on wheels, no climb commanded, roll and pitch within ``level``), 0 for the air law."""
    for i in range(x.shape[0]):
        if not math.isfinite(x[i]):
            return -1
    if on_ground and not h_dot_com > liftoff_hdot and abs(x[I_EUL]) <= level and abs(x[I_EUL + 1]) <= level:
        return 1
    return 0


@_jit
def force_now(st, par, f_x_meas, f_z_meas, f_x_model, f_z_model, on_gear):
    """Body force f_x, f_z (N) the velocity loop takes as the present one: the onboard model's
    force at the actual actuators (f_*_model) plus the low-passed measured-minus-model residual
    (gain par[P_RGAIN] = 1 - exp(-dt / ndi.force_residual_tau_s), state st[S_FRV, S_FRX, S_FRZ]:
    whether a residual is held, and its f_x, f_z). The model part answers the actuators within the
    step, the residual carries wind, gusts and model error at the filter's bandwidth; tau = 0
    gives the measured force itself (purely incremental). With weight on the gear (a lift-off
    under way) the measured force is taken as it is and not remembered: the gear's reaction is no
    disturbance to average, it ends at lift-off, where the filter starts from the first airborne
    residual. CONTROLLER.md step 2."""
    if on_gear:
        st[S_FRV] = 0.0
        return f_x_meas, f_z_meas
    rx, rz = f_x_meas - f_x_model, f_z_meas - f_z_model
    if st[S_FRV] != 0.0:
        k, ox, oz = par[P_RGAIN], st[S_FRX], st[S_FRZ]
        rx, rz = ox + k * (rx - ox), oz + k * (rz - oz)
    st[S_FRV], st[S_FRX], st[S_FRZ] = 1.0, rx, rz
    return f_x_model + rx, f_z_model + rz


@_jit
def pre_qp(
    x,
    nu_model,
    B,
    st,
    par,
    u_prev,
    on_gear,
    support_share,
    rvx,
    rvpar,
    rvin,
    rvout,
    rax,
    rapar,
    rain,
    raout,
    rcst,
    rpsi,
    tp,
    sched_v,
    sched_d,
    ts,
    alloc_idx,
    credit_alloc,
    work,
    b_alloc,
    u_lin,
    u_prev_a,
    u_pref,
    qp_lo,
    qp_hi,
    qp_inv_range,
    qp_rate_step,
    qp_nu_scale,
    qp_m_scale_t,
    qp_neg_wp2,
    qp_a_mt,
    qp_l,
    qp_u,
    qp_q,
    qp_blo,
    qp_bhi,
):
    """Steps 1-4 of the air law (module docstring) on the checked inputs x (I_* layout) with the
    onboard model's nu (5) and B (5 x 15) at the actual actuators. Advances the reference models,
    the integrators, the force residual, the tilt command and the pitch support (st, ts); writes
    work (W_*), the allocation's data b_alloc (5 x 13), u_lin, u_prev_a, u_pref (13 each) and from
    them the QP's data (prepare; qp_lo .. qp_bhi are Allocator.prepare_args)."""
    m, g, dt = par[P_M], par[P_G], par[P_DT]
    phi, th = x[I_EUL], x[I_EUL + 1]
    p_, q_, r_ = x[I_OM], x[I_OM + 1], x[I_OM + 2]
    vc0, vc1 = x[I_VC], x[I_VC + 1]
    sf, cf, ct, st_, tt = math.sin(phi), math.cos(phi), math.cos(th), math.sin(th), math.tan(th)
    # Euler rates (frames.euler_rates)
    sq_cr = sf * q_ + cf * r_
    ed0, ed1, ed2 = p_ + sq_cr * tt, cf * q_ - sf * r_, sq_cr / ct

    # 1. hover roll correction (frame rotation), pitch support, reference models (hedged)
    fade = _mn(_mx((rvx[0, 0] - par[P_CVMIN]) / par[P_CVSPAN], 0.0), 1.0)
    e_vy = rvx[0, 1] - vc1
    lim = par[P_LIM]
    a_y_corr = ed2 * vc0 + par[P_KVY] * e_vy
    roll_corr = (1.0 - fade) * _mn(_mx(math.atan(a_y_corr / g), -lim), lim)
    euler_d = np.empty(3)
    euler_d[0] = x[I_ED] + roll_corr
    euler_d[1] = x[I_ED + 1] + st[S_SUP]
    euler_d[2] = x[I_ED + 2]
    # no outward feed-forward at or beyond the velocity reference's bound (Controller.step)
    v_dot_d = np.empty(3)
    for i in range(3):
        vd, vdd = x[I_VD + i], x[I_VDD + i]
        if (vd <= rvpar[0, i] and vdd < 0.0) or (vd >= rvpar[1, i] and vdd > 0.0):
            v_dot_d[i] = 0.0
        else:
            v_dot_d[i] = vdd
    inner_step(
        rvx,
        rvpar,
        rvin,
        rvout,
        rax,
        rapar,
        rain,
        raout,
        rcst,
        rpsi,
        dt,
        x[I_VD : I_VD + 3],
        v_dot_d,
        euler_d,
        x[I_EDD : I_EDD + 3],
        st[S_HEDGE : S_HEDGE + 6],
    )

    # 2a. velocity loop (incremental): required specific force (ndi.required_specific_force_b)
    imax = par[P_IMAX]
    a_c = np.empty(3)
    for i in range(3):
        e_v = rvout[0, i] - x[I_VC + i]
        st[S_INT + i] = _mn(_mx(st[S_INT + i] + e_v * dt, -imax), imax)
        a_c[i] = rvout[1, i] + par[P_KV + i] * e_v + par[P_KI + i] * st[S_INT + i]
    sx, sy, sz = a_c[0] - ed2 * vc1, a_c[1] + ed2 * vc0, a_c[2] - g
    s_des0 = ct * sx - st_ * sz
    s_des2 = cf * st_ * sx - sf * sy + cf * ct * sz
    # measured specific force (ndi.specific_force_measured, ndi.gravity_b)
    vb0, vb1, vb2 = x[I_VB], x[I_VB + 1], x[I_VB + 2]
    c0 = q_ * vb2 - r_ * vb1
    c2 = p_ * vb1 - q_ * vb0
    gb0 = -g * math.sin(th)
    gb2 = g * math.cos(phi) * ct
    s_meas0 = x[I_VBD] + c0 - gb0
    s_meas2 = x[I_VBD + 2] + c2 - gb2

    # 2b. angular-rate loop (model-based): ndi.desired_moment
    e0 = raout[0, 0] - x[I_EUL]
    e1 = raout[0, 1] - x[I_EUL + 1]
    a = raout[0, 2] - x[I_EUL + 2]
    e2 = (a + math.pi) % (2.0 * math.pi) - math.pi  # frames.wrap_pi
    tdd0 = raout[2, 0] + par[P_KD] * (raout[1, 0] - ed0) + par[P_KP] * e0
    tdd1 = raout[2, 1] + par[P_KD + 1] * (raout[1, 1] - ed1) + par[P_KP + 1] * e1
    tdd2 = raout[2, 2] + par[P_KD + 2] * (raout[1, 2] - ed2) + par[P_KP + 2] * e2
    tt2, sec2 = st_ / ct, 1.0 / (ct * ct)
    e_dot0, e_dot1 = p_ + (sf * q_ + cf * r_) * tt2, cf * q_ - sf * r_
    w0 = (cf * q_ - sf * r_) * tt2 * e_dot0 + (sf * q_ + cf * r_) * sec2 * e_dot1
    w1 = (-sf * q_ - cf * r_) * e_dot0
    w2 = (cf * q_ - sf * r_) / ct * e_dot0 + (sf * q_ + cf * r_) * tt2 / ct * e_dot1
    a0, a1, a2 = tdd0 - w0, tdd1 - w1, tdd2 - w2
    od0, od1, od2 = a0 - st_ * a2, cf * a1 + sf * ct * a2, -sf * a1 + cf * ct * a2
    J = par[P_J : P_J + 9]
    jw0 = J[0] * p_ + J[1] * q_ + J[2] * r_
    jw1 = J[3] * p_ + J[4] * q_ + J[5] * r_
    jw2 = J[6] * p_ + J[7] * q_ + J[8] * r_
    jwd0 = J[0] * od0 + J[1] * od1 + J[2] * od2
    jwd1 = J[3] * od0 + J[4] * od1 + J[5] * od2
    jwd2 = J[6] * od0 + J[7] * od1 + J[8] * od2
    nu_des = work[W_NUDES : W_NUDES + 5]
    nu_des[0] = m * s_des0
    nu_des[1] = m * s_des2
    nu_des[2] = jwd0 + (q_ * jw2 - r_ * jw1)
    nu_des[3] = jwd1 + (r_ * jw0 - p_ * jw2)
    nu_des[4] = jwd2 + (p_ * jw1 - q_ * jw0)

    # 3. present force, tilt from the force direction, pitch support
    fx_now, fz_now = force_now(st, par, m * s_meas0, m * s_meas2, nu_model[0], nu_model[1], on_gear)
    u = x[I_U : I_U + 15]
    se_x, se_z, t_sum, bt_x, bt_z = 0.0, 0.0, 0.0, 0.0, 0.0
    for j in range(ELEVON0, ELEVON0 + 4):
        se_x += B[0, j] * u[j]
        se_z += B[1, j] * u[j]
    for j in range(8):
        t_sum += u[j]
        bt_x += B[0, j]
        bt_z += B[1, j]
    cmd, sup, iota = tilt_step(
        tp,
        sched_v,
        sched_d,
        ts,
        nu_des[0] - fx_now + se_x,
        nu_des[1] - fz_now + se_z,
        bt_x / 8.0,
        bt_z / 8.0,
        B[0, TILT_FRONT] + B[0, TILT_REAR],
        B[1, TILT_FRONT] + B[1, TILT_REAR],
        t_sum,
        par[P_TSUMMAX],
        0.5 * (u[TILT_FRONT] + u[TILT_REAR]),
        th,
        x[I_ED + 1],
        vc0,
    )
    st[S_SUP] = sup * support_share
    work[W_TILT], work[W_TILT + 1], work[W_TILT + 2] = cmd, sup, iota

    # 4. allocation data: the remaining change, each actuator credited with its in-step share
    ctl = par[P_CTILT]
    d_t1, d_t2 = (cmd - u[TILT_FRONT]) * ctl, (cmd - u[TILT_REAR]) * ctl
    for i in range(5):
        nu_now = nu_model[i]
        if i == 0:
            nu_now = fx_now
        elif i == 1:
            nu_now = fz_now
        nu_tilt = B[i, TILT_FRONT] * d_t1 + B[i, TILT_REAR] * d_t2
        work[W_NUNOW + i] = nu_now + nu_tilt
        work[W_DNU + i] = nu_des[i] - nu_now - nu_tilt
    t_mean = t_sum / 8.0
    for k in range(alloc_idx.shape[0]):
        j = alloc_idx[k]
        for i in range(5):
            b_alloc[i, k] = B[i, j] * credit_alloc[k]
        u_lin[k] = u[j]
        u_prev_a[k] = u_prev[j]
        u_pref[k] = t_mean if k < 8 else 0.0
    prepare(
        b_alloc,
        work[W_DNU : W_DNU + 5],
        u_lin,
        u_prev_a,
        u_pref,
        qp_lo,
        qp_hi,
        qp_inv_range,
        qp_rate_step,
        qp_nu_scale,
        qp_m_scale_t,
        qp_neg_wp2,
        qp_a_mt,
        qp_l,
        qp_u,
        qp_q,
        qp_blo,
        qp_bhi,
    )


@_jit
def post_qp(
    x,
    st,
    par,
    work,
    u_prev,
    alloc_idx,
    s,
    rng,
    lo,
    blo,
    bhi,
    b_alloc,
    u_lin,
    w_nu,
    lo_tol,
    hi_tol,
    tol,
    rvout,
    raout,
    u_cmd,
    out,
):
    """Step 5 (module docstring) after the allocation QP's scaled solution s (13): the allocated
    commands, their achieved pseudo-control change and limit flags (finish_into; rng .. bhi and
    w_nu .. tol are Allocator.finish_args and finish_tols), the command u_cmd (15), the status
    numbers out (O_* layout) and the hedge in st: the relaxed, bounded pseudo-control deficit as
    control-frame and Euler acceleration (frames.c_from_b, ndi.euler_accel_deficit). Returns
    (saturated-flag bit mask over u's entries, allocation residual norm)."""
    m = par[P_M]
    n = alloc_idx.shape[0]
    u_alloc, dnu_ach = np.empty(n), np.empty(5)
    at_pos, at_rate = np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.bool_)
    r_norm = finish_into(
        s, rng, lo, blo, bhi, b_alloc, u_lin, work[W_DNU : W_DNU + 5], w_nu, lo_tol, hi_tol, tol,
        u_alloc, dnu_ach, at_pos, at_rate,
    )  # fmt: skip
    for j in range(u_prev.shape[0]):
        u_cmd[j] = u_prev[j]
    mask = 0
    for k in range(n):
        u_cmd[alloc_idx[k]] = u_alloc[k]
        if at_pos[k] or at_rate[k]:
            mask |= 1 << alloc_idx[k]
    cmd = work[W_TILT]
    u_cmd[TILT_FRONT] = cmd
    u_cmd[TILT_REAR] = cmd
    if cmd <= par[P_TLO] or cmd >= par[P_THI] or abs(work[W_TILT + 2] - cmd) > 1e-6:
        mask |= (1 << TILT_FRONT) | (1 << TILT_REAR)
    d = np.empty(5)
    for i in range(5):
        d[i] = work[W_DNU + i] - dnu_ach[i]
    phi, th = x[I_EUL], x[I_EUL + 1]
    cf, sf, ct, st_ = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
    vx, vy, vz = d[0] / m, 0.0, d[1] / m
    h = np.empty(6)
    h[0] = ct * vx + sf * st_ * vy + cf * st_ * vz
    h[1] = cf * vy - sf * vz
    h[2] = -st_ * vx + sf * ct * vy + cf * ct * vz
    Ji = par[P_JINV : P_JINV + 9]
    p_ = Ji[0] * d[2] + Ji[1] * d[3] + Ji[2] * d[4]
    q_ = Ji[3] * d[2] + Ji[4] * d[3] + Ji[5] * d[4]
    r_ = Ji[6] * d[2] + Ji[7] * d[3] + Ji[8] * d[4]
    sq_cr = sf * q_ + cf * r_
    h[3], h[4], h[5] = p_ + sq_cr * math.tan(th), cf * q_ - sf * r_, sq_cr / ct
    k = par[P_RELAX]
    for i in range(6):
        ho = st[S_HEDGE + i]
        hm = par[P_HMAX + i]
        v = _mn(_mx(ho + k * (h[i] - ho), -hm), hm)
        st[S_HEDGE + i] = v
        out[O_HEDGE + i] = v
    for i in range(5):
        out[O_NUDES + i] = work[W_NUDES + i]
        out[O_NUACH + i] = work[W_NUNOW + i] + dnu_ach[i]
    for i in range(3):
        out[O_VREF + i] = rvout[0, i]
        out[O_EREF + i] = raout[0, i]
    return mask, r_norm


def warm_up_reference() -> None:
    """Compile (first run: a few s) or load from the cache the reference models' kernels, with the
    argument types LimitedSecondOrder and InnerReference pass (C-ordered float64 arrays, float dt)."""
    n = 3
    par = np.ones((8, n))
    par[LO], par[RATE_LO], par[ACC_LO] = -1.0, -1.0, -1.0
    pt2_step(np.zeros((2, n)), par, np.zeros((4, n)), 0.01, np.zeros((3, n)))
    cst = np.array([10.0, 20.0, -0.5, 0.5, 9.81])
    v3 = np.zeros(3)
    for _ in range(2):  # first with fresh arrays, then with views (the controller's buffer slices)
        inner_step(
            np.zeros((2, n)), par.copy(), np.zeros((4, n)), np.zeros((3, n)),
            np.zeros((2, n)), par.copy(), np.zeros((4, n)), np.zeros((3, n)),
            cst, np.zeros(1), 0.01, v3, v3, v3, v3, np.zeros(6),
        )  # fmt: skip
        v3 = np.zeros(12)[3:6]


def warm_up_allocation() -> None:
    """Compile (first run: a few s) or load from the cache the allocation kernels, with the argument
    types allocation.Allocator passes (float64 arrays; a_mt a strided view; B C- or Fortran-ordered)."""
    n, m = 13, 5
    B, v5, vn = np.ones((m, n)), np.ones(m), np.ones(n)
    data = np.zeros(n * (m + 1) + m)
    a_mt = data[: n * (m + 1)].reshape(n, m + 1)[:, :m]
    l_, u_, q_ = np.zeros(m + n), np.zeros(m + n), np.zeros(n + m)
    blo, bhi = np.zeros(n), np.zeros(n)
    for b in (B, np.asfortranarray(B)):  # the controller's B[:, ALLOC_IDX] is Fortran-ordered
        prepare(b, v5, vn, vn, vn, vn * 0.0, vn, vn, vn, v5, np.ones((n, m)), -vn, a_mt, l_, u_, q_, blo, bhi)
        finish(vn * 0.5, vn, vn * 0.0, blo, bhi, b, vn, v5, v5, vn * 1e-6, vn, vn * 1e-6)


def warm_up() -> None:
    """Compile (first run: some 10 s) or load from the cache the kernels, with the argument types
    the controller passes (float64 arrays, some of them views; int64 indices; bool flags)."""
    warm_up_reference()
    x = np.zeros(N_IN)
    x[I_U + 8 : I_U + 10] = 1.0
    par = np.ones(N_PAR)
    par3 = np.ones((8, 3))
    par3[0], par3[2], par3[4] = -1.0, -1.0, -1.0
    tp = np.ones(N_TPAR)
    tp[T_LO], tp[T_VOFF] = 0.0, 2.0
    sv, sd = np.array([0.0, 1.0]), np.array([1.0, 0.5])
    idx = np.arange(13)
    idx[8:] = np.arange(10, 15)
    st, ts, work = np.zeros(N_STATE), np.ones(1), np.zeros(N_WORK)
    B = np.asfortranarray(np.ones((5, 15)))  # the onboard model's effectiveness is B^T transposed (Fortran order)
    check_inputs(x, True, 0.0, 0.1, 0.1)
    force_now(np.zeros(N_STATE), np.ones(N_PAR), 1.0, 1.0, 0.5, 0.5, False)
    tilt_step(tp, sv, sd, ts, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 0.5, 0.0, 0.0, 0.5)
    b_alloc, u13 = np.zeros((5, 13)), np.zeros(13)
    rout = (np.zeros((3, 3)), np.zeros((3, 3)))
    a_data = np.zeros(13 * 6 + 5)
    a_mt = a_data[: 13 * 6].reshape(13, 6)[:, :5]
    v13, v5 = np.ones(13), np.ones(5)
    alloc = (v13 * 0.0, v13, v13, v13, v5, np.ones((13, 5)), -v13, a_mt, np.zeros(18), np.zeros(18), np.zeros(18))
    blo, bhi = np.zeros(13), np.ones(13)
    pre_qp(
        x, np.zeros(5), B, st, par, np.zeros(15), False, 1.0,
        np.zeros((2, 3)), par3.copy(), np.zeros((4, 3)), rout[0],
        np.zeros((2, 3)), par3.copy(), np.zeros((4, 3)), rout[1],
        np.array([1.0, 2.0, -1.0, 1.0, 9.81]), np.zeros(1),
        tp, sv, sd, ts, idx, np.ones(13), work, b_alloc, u13, u13.copy(), u13.copy(), *alloc, blo, bhi,
    )  # fmt: skip
    post_qp(
        x, st, par, work, np.zeros(15), idx, v13 * 0.5, v13, v13 * 0.0, blo, bhi, b_alloc, u13, v5,
        v13 * 1e-6, v13, v13 * 1e-6, rout[0], rout[1], np.zeros(15), np.zeros(N_OUT),
    )  # fmt: skip
