"""Compiled kernels of the flight dynamics (numba): loads, eq:sys6dof, RK4, actuators, outputs, B.

The model's inner loops (8 propeller/strip stations and 4 gear points per load evaluation, 4
evaluations per RK4 step, 8 station passes per effectiveness matrix) cost far more per call as
Python on floats than compiled with numba (bench/bench_fdm.py, docs/decisions.md). The Python classes
and functions in forces.py, ground.py, rigid_body.py, actuators.py, model.py and effectiveness.py
keep their signatures and call these kernels. The algebra is the same, line by line, as the plain
Python it replaced. aero.py, propulsion.py, atmosphere.py and rigid_body.rotation_nb stay the
reference statements; test_fdm_aero_prop.py and test_fdm_kernels.py (test/fdm) check the copies
here against them, and the compiled kernels against the same code run by the interpreter.

Everything compiled lives in this one file on purpose: numba's on-disk cache (cache=True, in
__pycache__ next to this file) is invalidated when the file of a kernel changes, but not when a
kernel it calls changes in another file; one file means an edit here recompiles all of it.

Inputs are float64 numpy arrays and floats; the constants are packed once per vehicle:
  st  (8, 6)   stations: pivot x, y, z (m, B), spin (+-1), wing (0 front, 1 rear), elevon (0..3)
  prm (N_PRM)  load-model and ISA constants, named by the indices K_SS ... ISA_EXP below
  gp  (4, 3)   gear contact points in B, m
  rbp (20)     rigid body: mass (kg), g (m/s^2), J (9, row-major, kg m^2), J^-1 (9)
  act (4, 15)  actuators: lo, hi, gain 1 - exp(-dt/tau), rate limit * dt (tiltwing_common.actuator_layout)
Frames: N = North-East-Down, B = body, W = tilted wing frame (aero.py). SI units, radians.

NUMBA_DISABLE_JIT=1 runs every kernel as plain Python (slow; for debugging). pure_python() does
the same within one process for tests and benchmarks. warm_up() compiles (or loads from the
cache) every kernel the Python wrappers call, once per process.
"""
from __future__ import annotations

import contextlib
import math

import numba
import numpy as np

_jit = numba.njit(cache=True)

# ---- indices of prm (load-model constants, packed by forces.ForceModel) -------------------------
(K_SS, ETA, S_STRIP, CHORD,                       # slipstream factor, immersed fraction, strip S, c
 CL_A, ALPHA0, ALPHA_S, BLEND, CD0, K_I, CD90, CM0, TAU_E, CM_E, TAU_ES,   # aero.AeroCoeffs order
 L_HUB, DISC, K_Q, DTK_STEP,                      # hub offset, disc area, Q/T, 0.5 N as T/(2A)
 CDA, FIN_SA, FIN_X, FIN_Z, AB_SCW, AB_X, AB_Z,   # fuselage C_D S, fin S a and centre, brake S C_W
 GEAR_K, GEAR_C, GEAR_MU, GEAR_EPS2, GEAR_REACH,  # gear spring, damper, mu, v_eps^2, reach
 ISA_T0, ISA_P0, ISA_LAPSE, ISA_R, ISA_GAMMA,     # ISA constants of atmosphere.py (passed in, not
 ISA_RHO0, ISA_A0, ISA_EXP,                       # imported, so no other file is frozen in the cache)
 N_PRM) = range(40)

# ---- layout of the outputs vector (outputs_vector) -------------------------------------------------
OUT_X, OUT_V_C, OUT_V_N, OUT_V_B_DOT, OUT_N_B = slice(0, 12), slice(12, 15), slice(15, 18), slice(18, 21), slice(21, 24)
OUT_SCALARS = slice(24, 34)   # v_cas, v_tas, v_gnd, gamma, chi, alpha, beta, altitude, h_hat, on_ground
OUT_U = slice(34, 49)
N_OUT = 49


# ---- atmosphere and kinematics (copies of atmosphere.py and rigid_body.py) -------------------------
@_jit
def density(prm, h_m):
    """ISA air density, kg/m^3, at altitude h_m (as atmosphere.density)."""
    h = min(max(h_m, -500.0), 11000.0)
    t = prm[ISA_T0] - prm[ISA_LAPSE] * h
    return prm[ISA_RHO0] * (t / prm[ISA_T0]) ** (prm[ISA_EXP] - 1.0)


@_jit
def calibrated_airspeed(prm, v_tas_mps, h_m):
    """V_CAS, m/s, by the subsonic compressible pitot relation, ISA, no wind (as atmosphere.py)."""
    h = min(max(h_m, -500.0), 11000.0)
    t0, p0 = prm[ISA_T0], prm[ISA_P0]
    t = t0 - prm[ISA_LAPSE] * h
    p = p0 * (t / t0) ** prm[ISA_EXP]
    mach = v_tas_mps / math.sqrt(prm[ISA_GAMMA] * prm[ISA_R] * t)
    qc = p * ((1.0 + 0.2 * mach * mach) ** 3.5 - 1.0)
    return prm[ISA_A0] * math.sqrt(5.0 * ((qc / p0 + 1.0) ** (2.0 / 7.0) - 1.0))


@_jit
def rotation_nb(phi, theta, psi):
    """R_NB (body to N) as a row-major 9-tuple for the 3-2-1 Euler angles, rad (as rigid_body.py)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
            ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
            -st, sf * ct, cf * ct)


@_jit
def wrap_pi(a):
    """Angle wrapped to [-pi, pi): the compiled copy of tiltwing_common.frames.wrap_pi (compiled
    here so that numba's cache follows this file, module docstring; test_fdm_kernels checks they
    agree)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# ---- loads (forces.py, ground.py) ------------------------------------------------------------------
@_jit
def station_setup(st, prm, i, thrust, cd, sd, de):
    """What station i needs that is fixed while the actuators are (one RK4 step), for thrust (N),
    tilt cosine/sine cd, sd and elevon de (rad): sp = (x, y, z, cd, sd, hub x, hub z, T/(2A), de),
    and the loads (f_x, f_z, m_x, m_y, m_z) in B of its thrust line and reaction torque. Thrust acts
    along x_W = (cd, 0, -sd); the hub sits l_hub ahead of the pivot along x_W."""
    x, y, z, spin = st[i, 0], st[i, 1], st[i, 2], st[i, 3]
    l_hub = prm[L_HUB]
    hx, hz = x + l_hub * cd, z - l_hub * sd
    fx, fz = thrust * cd, -thrust * sd
    tq = -spin * prm[K_Q] * thrust                           # reaction torque along x_W
    return ((x, y, z, cd, sd, hx, hz, max(thrust, 0.0) / (2.0 * prm[DISC]), de),
            (fx, fz, y * fz + tq * cd, hz * fx - hx * fz, -y * fx - tq * sd))


@_jit
def setup(st, prm, u):
    """Per-step constants for actual actuators u (15): station setups sps (8 x 9, rows as
    station_setup's sp), their summed thrust-line and reaction-torque loads (f_x, f_z, m_x, m_y,
    m_z) in B, and delta_ab (rad)."""
    n = st.shape[0]
    sps = np.empty((n, 9))
    fx = fz = mx = my = mz = 0.0
    c0, s0, c1, s1 = math.cos(u[8]), math.sin(u[8]), math.cos(u[9]), math.sin(u[9])
    for i in range(n):
        if int(st[i, 4]) == 0:
            cd, sd = c0, s0
        else:
            cd, sd = c1, s1
        sp, tl = station_setup(st, prm, i, u[i], cd, sd, u[10 + int(st[i, 5])])
        for j in range(9):
            sps[i, j] = sp[j]
        fx, fz, mx, my, mz = fx + tl[0], fz + tl[1], mx + tl[2], my + tl[3], mz + tl[4]
    return sps, (fx, fz, mx, my, mz), u[14]


@_jit
def strip_loads(sp, prm, u, v, w, p, q, r, rho):
    """Loads (f_x, f_z, m_x, m_y, m_z) in B of the strip of station setup sp: local velocity from
    body motion (u, v, w m/s; p, q, r rad/s) in the wing frame W plus the slipstream k w_i of its
    propeller, w_i by momentum theory (propulsion.induced_velocity) at the hub's axial inflow,
    then aero.strip_force_w with aero.coefficients, fused for speed (sec:config)."""
    x, y, z, cd, sd, hx, hz, tk, de = sp[0], sp[1], sp[2], sp[3], sp[4], sp[5], sp[6], sp[7], sp[8]
    k_ss, eta, area, chord = prm[K_SS], prm[ETA], prm[S_STRIP], prm[CHORD]
    cla, a0, als, blend, cd0, ki = prm[CL_A], prm[ALPHA0], prm[ALPHA_S], prm[BLEND], prm[CD0], prm[K_I]
    cd90, cm0, tau, cme, tau_s = prm[CD90], prm[CM0], prm[TAU_E], prm[CM_E], prm[TAU_ES]
    h = 0.5 * ((u + q * hz - r * y) * cd - (w + p * y - q * hx) * sd)   # half the axial inflow
    if h < 0.0:
        h = 0.0                                             # descent: hover value (propulsion.py)
    u_slip = k_ss * (math.sqrt(h * h + tk / rho) - h)       # k * induced_velocity(T, 2 h, rho, A)
    sx, sz = u + q * z - r * y, w + p * y - q * x
    u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd         # strip velocity in W
    # strip_force_w: area-weighted alpha and dynamic pressure over the immersed fraction eta
    u_e = u_f + eta * u_slip
    ve2 = u_e * u_e + w_f * w_f
    if ve2 < 1e-12:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    us = u_f + u_slip
    w2 = w_f * w_f
    qs = 0.5 * rho * area * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
    alpha = math.atan2(w_f, u_e)
    # coefficients: attached flow blended into flat plate
    xb = (alpha * alpha - als * als) / (2.0 * als * blend)
    s = 0.5 * (1.0 + math.tanh(xb)) if xb < 40.0 else 1.0
    t = 1.0 - s
    af = alpha + tau_s * de
    sa = math.sin(af)
    cl_a = cla * (alpha - a0 + tau * de)
    cl = t * cl_a + s * cd90 * sa * math.cos(af)
    cdr = cd0 + t * ki * cl_a * cl_a + s * cd90 * sa * sa
    cm = cm0 + t * cme * de - s * 0.25 * cd90 * sa
    k = qs / math.sqrt(ve2)
    X, Z = k * (cl * w_f - cdr * u_e), -k * (cl * u_e + cdr * w_f)
    bx, bz = X * cd + Z * sd, Z * cd - X * sd               # W -> B
    return bx, bz, y * bz, z * bx - x * bz + qs * chord * cm, -y * bx


@_jit
def station(st, prm, i, u, v, w, p, q, r, rho, thrust, tilt, de):
    """Loads (f_x, f_z, m_x, m_y, m_z) in B of station i: thrust line, reaction torque and strip."""
    sp, tl = station_setup(st, prm, i, thrust, math.cos(tilt), math.sin(tilt), de)
    sl = strip_loads(sp, prm, u, v, w, p, q, r, rho)
    return tl[0] + sl[0], tl[1] + sl[1], tl[2] + sl[2], tl[3] + sl[3], tl[4] + sl[4]


@_jit
def airframe(prm, u, v, w, p, q, r, rho, delta_ab):
    """Fuselage drag, fin side force and air-brake drag q S C_W sin(delta_ab) along the relative
    wind (sec:config): (f_x, f_y, f_z, m_x, m_y, m_z) in B."""
    vel = math.sqrt(u * u + v * v + w * w)
    k = -0.5 * rho * vel * (prm[CDA] + prm[AB_SCW] * math.sin(delta_ab))
    fx, fy, fz = k * u, k * v, k * w
    kab = -0.5 * rho * vel * prm[AB_SCW] * math.sin(delta_ab)
    ax, az = prm[AB_X], prm[AB_Z]
    mx = -az * kab * v
    my = az * kab * u - ax * kab * w
    mz = ax * kab * v
    # fin: side force from the sideslip at the fin, linear in small angles (q S a beta ~ rho/2 S a |u| v)
    sa, fxm, fzm = prm[FIN_SA], prm[FIN_X], prm[FIN_Z]
    vf, uf = v + r * fxm - p * fzm, u + q * fzm
    yf = -0.5 * rho * sa * abs(uf) * vf
    fy += yf
    mx += -fzm * yf
    mz += fxm * yf
    return fx, fy, fz, mx, my, mz


@_jit
def airbrake_column(prm, u, v, w, rho, delta_ab):
    """d (f_x, f_z, m_x, m_y, m_z) / d delta_ab in B (per rad) of the air-brake drag of airframe()."""
    vel = math.sqrt(u * u + v * v + w * w)
    kd = -0.5 * rho * vel * prm[AB_SCW] * math.cos(delta_ab)
    ax, az = prm[AB_X], prm[AB_Z]
    return kd * u, kd * w, -az * kd * v, kd * (az * u - ax * w), ax * kd * v


@_jit
def gear_loads(gp, prm, r_z, R, u, v, w, p, q, r):
    """Landing gear on flat ground z^N = 0 (ground.py): per contact point depth d = z^N (+ below
    ground), normal force N = max(0, k d + c d_dot) along -z^N, regularised Coulomb friction
    F = -mu N v_h / sqrt(|v_h|^2 + v_eps^2). Returns (f_x, f_y, f_z, m_x, m_y, m_z) in B about the
    CG (N, N m) and the on-ground flag; r_z is the CG's z^N (m), R = R_NB (9-tuple)."""
    if r_z < -prm[GEAR_REACH]:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False
    kk, cc, mu, eps2 = prm[GEAR_K], prm[GEAR_C], prm[GEAR_MU], prm[GEAR_EPS2]
    fx = fy = fz = mx = my = mz = 0.0
    contact = False
    for j in range(gp.shape[0]):
        x, y, z = gp[j, 0], gp[j, 1], gp[j, 2]
        d = r_z + R[6] * x + R[7] * y + R[8] * z
        if d <= 0.0:
            continue
        # point velocity in B, then in N
        bu, bv, bw = u + q * z - r * y, v + r * x - p * z, w + p * y - q * x
        nx = R[0] * bu + R[1] * bv + R[2] * bw
        ny = R[3] * bu + R[4] * bv + R[5] * bw
        nz = R[6] * bu + R[7] * bv + R[8] * bw
        n = kk * d + cc * nz
        if n <= 0.0:
            continue
        contact = True
        s = -mu * n / (nx * nx + ny * ny + eps2) ** 0.5
        gx, gy, gz = s * nx, s * ny, -n
        # to body: R_BN = R_NB^T
        bx = R[0] * gx + R[3] * gy + R[6] * gz
        by = R[1] * gx + R[4] * gy + R[7] * gz
        bz = R[2] * gx + R[5] * gy + R[8] * gz
        fx += bx
        fy += by
        fz += bz
        mx += y * bz - z * by
        my += z * bx - x * bz
        mz += x * by - y * bx
    return fx, fy, fz, mx, my, mz, contact


@_jit
def loads_set(x, R, sps, tl, dab, prm, gp):
    """Non-gravitational body loads (f_x, f_y, f_z, m_x, m_y, m_z, on_ground) in B (N, N m) at
    state x (12) with R = R_NB of x and the per-step constants of setup(): stations, airframe,
    air brake and gear."""
    ub, vb, wb, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    rho = density(prm, -x[2])
    ax, ay, az, amx, amy, amz = airframe(prm, ub, vb, wb, p, q, r, rho, dab)
    fx, fz, mx, my, mz = tl[0] + ax, tl[1] + az, tl[2] + amx, tl[3] + amy, tl[4] + amz
    for i in range(sps.shape[0]):
        sfx, sfz, smx, smy, smz = strip_loads(sps[i], prm, ub, vb, wb, p, q, r, rho)
        fx += sfx
        fz += sfz
        mx += smx
        my += smy
        mz += smz
    gfx, gfy, gfz, gmx, gmy, gmz, on_ground = gear_loads(gp, prm, x[2], R, ub, vb, wb, p, q, r)
    return fx + gfx, ay + gfy, fz + gfz, mx + gmx, my + gmy, mz + gmz, on_ground


@_jit
def loads(x, u, R, st, prm, gp):
    """loads_set for actual actuators u (15), building their setup() here."""
    sps, tl, dab = setup(st, prm, u)
    return loads_set(x, R, sps, tl, dab, prm, gp)


# ---- eq:sys6dof and RK4 (rigid_body.py, model.py) --------------------------------------------------
@_jit
def rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R):
    """dx/dt (12) of eq:sys6dof at state x = [r^N, (phi, theta, psi), v^B, omega^B] under the
    non-gravitational body force (fx, fy, fz) (N) and moment (mx, my, mz) (N m); R = R_NB of x.
    Gravity enters as R_BN g (eq:sys6dof_v)."""
    phi, th, u, v, w, p, q, r = x[3], x[4], x[6], x[7], x[8], x[9], x[10], x[11]
    xd = np.empty(12)
    # position: R_NB v^B
    xd[0] = R[0] * u + R[1] * v + R[2] * w
    xd[1] = R[3] * u + R[4] * v + R[5] * w
    xd[2] = R[6] * u + R[7] * v + R[8] * w
    # Euler kinematics R_PhiB omega^B
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(th), math.tan(th)
    xd[3] = p + (q * sf + r * cf) * tt
    xd[4] = q * cf - r * sf
    xd[5] = (q * sf + r * cf) / ct
    # translational: -omega x v + R_BN g + f/m ; R_BN g = g * (third row of R_NB)
    g, im = rbp[1], 1.0 / rbp[0]
    xd[6] = r * v - q * w + g * R[6] + fx * im
    xd[7] = p * w - r * u + g * R[7] + fy * im
    xd[8] = q * u - p * v + g * R[8] + fz * im
    # rotational: J^-1 (m - omega x J omega); J = rbp[2:11], J^-1 = rbp[11:20]
    hx = rbp[2] * p + rbp[3] * q + rbp[4] * r
    hy = rbp[5] * p + rbp[6] * q + rbp[7] * r
    hz = rbp[8] * p + rbp[9] * q + rbp[10] * r
    ex = mx - (q * hz - r * hy)
    ey = my - (r * hx - p * hz)
    ez = mz - (p * hy - q * hx)
    xd[9] = rbp[11] * ex + rbp[12] * ey + rbp[13] * ez
    xd[10] = rbp[14] * ex + rbp[15] * ey + rbp[16] * ez
    xd[11] = rbp[17] * ex + rbp[18] * ey + rbp[19] * ez
    return xd


@_jit
def state_derivative(x, sps, tl, dab, prm, gp, rbp):
    """dx/dt of eq:sys6dof at state x with the loads of the per-step constants of setup()."""
    R = rotation_nb(x[3], x[4], x[5])
    fx, fy, fz, mx, my, mz, _ = loads_set(x, R, sps, tl, dab, prm, gp)
    return rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R)


@_jit
def derivative(x, u, st, prm, gp, rbp):
    """dx/dt of eq:sys6dof at state x (12) with actual actuators u (15)."""
    sps, tl, dab = setup(st, prm, u)
    return state_derivative(x, sps, tl, dab, prm, gp, rbp)


@_jit
def rk4_step(x, u, dt, st, prm, gp, rbp):
    """One classical fixed-step RK4 step of eq:sys6dof over dt (s), actuators u held constant."""
    sps, tl, dab = setup(st, prm, u)
    k1 = state_derivative(x, sps, tl, dab, prm, gp, rbp)
    h = 0.5 * dt
    k2 = state_derivative(x + h * k1, sps, tl, dab, prm, gp, rbp)
    k3 = state_derivative(x + h * k2, sps, tl, dab, prm, gp, rbp)
    k4 = state_derivative(x + dt * k3, sps, tl, dab, prm, gp, rbp)
    s = dt / 6.0
    return x + s * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@_jit
def actuator_step(u, u_cmd, act, aligned):
    """New actual actuators (15) one step from u towards u_cmd (actuators.py): target =
    clip(u_cmd, lo, hi) (both tilts their mean if aligned); du = (target - u) gain limited to
    +-rate dt; u + du clipped to [lo, hi]."""
    n = u.shape[0]
    lo, hi, gain, dmax = act[0], act[1], act[2], act[3]
    target = np.empty(n)
    for j in range(n):
        target[j] = min(max(u_cmd[j], lo[j]), hi[j])
    if aligned:
        m = 0.5 * (target[8] + target[9])
        target[8] = m
        target[9] = m
    out = np.empty(n)
    for j in range(n):
        du = min(max((target[j] - u[j]) * gain[j], -dmax[j]), dmax[j])
        out[j] = min(max(u[j] + du, lo[j]), hi[j])
    return out


@_jit
def model_step(x, u, u_cmd, act, aligned, dt, st, prm, gp, rbp):
    """TiltwingModel.step (sec:fdm): actuators from u towards u_cmd, then RK4 of eq:sys6dof holding them.
    Returns (x_new (12, psi wrapped to [-pi, pi)), u_new (15), status): status 0 done, 1 u_cmd not
    finite (nothing done), 2 the new state is not finite (x_new, u_new are not to be used)."""
    for j in range(u_cmd.shape[0]):
        if not math.isfinite(u_cmd[j]):
            return x, u, 1
    u_new = actuator_step(u, u_cmd, act, aligned)
    x_new = rk4_step(x, u_new, dt, st, prm, gp, rbp)
    for j in range(12):
        if not math.isfinite(x_new[j]):
            return x_new, u_new, 2
    x_new[5] = wrap_pi(x_new[5])
    return x_new, u_new, 0


# ---- outputs (model.py) ----------------------------------------------------------------------------
@_jit
def outputs_vector(x, u, st, prm, gp, rbp):
    """All numbers of AircraftOutputs at state x and actual actuators u, in one array (layout OUT_*):
    x, v^C (eq:vc), v^N, d v^B/dt (eq:sys6dof_v), n^B (eq:loadfactor, specific force), V_CAS, V_TAS, V_gnd,
    gamma, chi, alpha, beta, altitude, h_hat (lowest gear point's height), on_ground (1/0), u."""
    out = np.empty(N_OUT)
    R = rotation_nb(x[3], x[4], x[5])
    fx, fy, fz, mx, my, mz, on_ground = loads(x, u, R, st, prm, gp)
    xd = rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R)
    g = rbp[1]
    ub, vb, wb = x[6], x[7], x[8]
    v_n0 = R[0] * ub + R[1] * vb + R[2] * wb
    v_n1 = R[3] * ub + R[4] * vb + R[5] * wb
    v_n2 = R[6] * ub + R[7] * vb + R[8] * wb
    vt = math.sqrt(ub * ub + vb * vb + wb * wb)
    v_gnd = math.hypot(v_n0, v_n1)
    for j in range(12):
        out[j] = x[j]
    # v^C of eq:vc: body velocity rotated by roll and pitch (heading-aligned, z down)
    cf, sf, ct, sth = math.cos(x[3]), math.sin(x[3]), math.cos(x[4]), math.sin(x[4])
    out[12] = ct * ub + sf * sth * vb + cf * sth * wb
    out[13] = cf * vb - sf * wb
    out[14] = -sth * ub + sf * ct * vb + cf * ct * wb
    out[15], out[16], out[17] = v_n0, v_n1, v_n2
    # n^B of eq:loadfactor as tiltwing_common.load_factor.load_factor_b: the inertial derivative
    # d v^B/dt + omega^B x v^B less g^B = R_BN (0, 0, g), in g (the specific force, f^B / (m g))
    pb, qb, rb = x[9], x[10], x[11]
    wxv0, wxv1, wxv2 = qb * wb - rb * vb, rb * ub - pb * wb, pb * vb - qb * ub
    out[18], out[19], out[20] = xd[6], xd[7], xd[8]
    out[21] = (xd[6] + wxv0 - g * R[6]) / g
    out[22] = (xd[7] + wxv1 - g * R[7]) / g
    out[23] = (xd[8] + wxv2 - g * R[8]) / g
    out[24] = calibrated_airspeed(prm, vt, -x[2])
    out[25] = vt
    out[26] = v_gnd
    out[27] = math.atan2(-v_n2, v_gnd) if vt > 1e-6 else 0.0
    out[28] = math.atan2(v_n1, v_n0) if v_gnd > 1e-6 else x[5]
    out[29] = math.atan2(wb, ub) if vt > 1e-6 else 0.0
    out[30] = math.asin(max(-1.0, min(1.0, vb / vt))) if vt > 1e-6 else 0.0
    out[31] = -x[2]
    deepest = -math.inf
    for j in range(gp.shape[0]):                                # ground.Gear.point_depths
        deepest = max(deepest, x[2] + R[6] * gp[j, 0] + R[7] * gp[j, 1] + R[8] * gp[j, 2])
    out[32] = max(0.0, -deepest)
    out[33] = 1.0 if on_ground else 0.0
    for j in range(u.shape[0]):
        out[34 + j] = u[j]
    return out


# ---- effectiveness (effectiveness.py) --------------------------------------------------------------
@_jit
def station_jacobian(st, prm, i, u, v, w, p, q, r, rho, thrust, tilt, de):
    """Loads L = (f_x, f_z, m_x, m_y, m_z) in B of station i (thrust line, reaction torque and
    strip, exactly as station()) and their derivatives dL/dT (per N), dL/dtilt and dL/dde (per
    rad), analytic (forward mode through strip_loads' algebra). Only station i depends on T_i.

    The strip loads depend on the actuators only through the dynamic pressure qs, the angle of
    attack alpha and de: X = qs (c_L sin a - c_D cos a), Z = -qs (c_L cos a + c_D sin a),
    M = qs c cm. d/dT acts through the slipstream u_slip; its slope is taken over the next 0.5 N
    (k / (rho (S + S')), S = sqrt(h^2 + T/(2 A rho))), which is finite at T = 0 in hover where
    momentum theory's slope is not, and within 1e-3 of it elsewhere."""
    sp, tl = station_setup(st, prm, i, thrust, math.cos(tilt), math.sin(tilt), de)
    x, y, z, cd, sd, hx, hz, tk, de = sp
    k_ss, eta, area, chord = prm[K_SS], prm[ETA], prm[S_STRIP], prm[CHORD]
    cla, a0, als, blend, cd0, ki = prm[CL_A], prm[ALPHA0], prm[ALPHA_S], prm[BLEND], prm[CD0], prm[K_I]
    cd90, cm0, tau, cme, tau_s = prm[CD90], prm[CM0], prm[TAU_E], prm[CM_E], prm[TAU_ES]
    spin, l_hub = st[i, 3], prm[L_HUB]
    # thrust line and reaction torque: linear in T; tilt turns x_W and moves the hub
    tq = -spin * prm[K_Q] * thrust
    t1 = -spin * prm[K_Q]
    fxd, fzd = -thrust * sd, -thrust * cd
    # strip, value exactly as strip_loads
    a_ax = u + q * hz - r * y
    b_ax = w + p * y - q * hx
    h = 0.5 * (a_ax * cd - b_ax * sd)
    h_d = 0.5 * (-q * l_hub - a_ax * sd - b_ax * cd)
    if h < 0.0:
        h, h_d = 0.0, 0.0
    root = math.sqrt(h * h + tk / rho)
    u_slip = k_ss * (root - h)
    g_t = k_ss / (rho * (root + math.sqrt(root * root + prm[DTK_STEP] / rho)) * 2.0 * prm[DISC])
    if thrust < 0.0:
        g_t = 0.0
    us_d = k_ss * (h / root - 1.0) * h_d if root > 0.0 else 0.0   # d u_slip / d tilt
    sx, sz = u + q * z - r * y, w + p * y - q * x
    u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd
    u_e = u_f + eta * u_slip
    ve2 = u_e * u_e + w_f * w_f
    if ve2 < 1e-12:                                         # no strip load: thrust line only
        return (tl, (cd, -sd, -y * sd + t1 * cd, hz * cd + hx * sd, -y * cd - t1 * sd),
                (fxd, fzd, y * fzd - tq * sd, thrust * (hx * cd - hz * sd - l_hub), -y * fxd - tq * cd),
                (0.0, 0.0, 0.0, 0.0, 0.0))
    us = u_f + u_slip
    w2 = w_f * w_f
    c0 = 0.5 * rho * area
    qs = c0 * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
    alpha = math.atan2(w_f, u_e)
    xb = (alpha * alpha - als * als) / (2.0 * als * blend)
    if xb < 40.0:
        th = math.tanh(xb)
        s = 0.5 * (1.0 + th)
        s_a = 0.5 * (1.0 - th * th) * alpha / (als * blend)
    else:
        s, s_a = 1.0, 0.0
    t = 1.0 - s
    af = alpha + tau_s * de
    sa, ca = math.sin(af), math.cos(af)
    cl_a = cla * (alpha - a0 + tau * de)
    cl = t * cl_a + s * cd90 * sa * ca
    cdr = cd0 + t * ki * cl_a * cl_a + s * cd90 * sa * sa
    cm = cm0 + t * cme * de - s * 0.25 * cd90 * sa
    ve = math.sqrt(ve2)
    k = qs / ve
    X, Z = k * (cl * w_f - cdr * u_e), -k * (cl * u_e + cdr * w_f)
    bx, bz = X * cd + Z * sd, Z * cd - X * sd
    mqs = qs * chord
    # partials of (X, Z, M) in (qs, alpha) and in de at fixed (qs, alpha)
    sn, cs = w_f / ve, u_e / ve
    c2 = ca * ca - sa * sa
    cl_al = s_a * (cd90 * sa * ca - cl_a) + t * cla + s * cd90 * c2
    cd_al = s_a * (cd90 * sa * sa - ki * cl_a * cl_a) + 2.0 * t * ki * cl_a * cla + s * cd90 * 2.0 * sa * ca
    cm_al = -s_a * (cme * de + 0.25 * cd90 * sa) - s * 0.25 * cd90 * ca
    cl_de = t * cla * tau + s * cd90 * c2 * tau_s
    cd_de = 2.0 * t * ki * cl_a * cla * tau + s * cd90 * 2.0 * sa * ca * tau_s
    cm_de = t * cme - s * 0.25 * cd90 * ca * tau_s
    x_q, z_q = cl * sn - cdr * cs, -(cl * cs + cdr * sn)
    x_a = qs * (cl_al * sn + cl * cs - cd_al * cs + cdr * sn)
    z_a = -qs * (cl_al * cs - cl * sn + cd_al * sn + cdr * cs)
    m_q, m_a = chord * cm, mqs * cm_al
    # tangents of (qs, alpha): thrust (through u_slip only), tilt (u_f' = -w_f, w_f' = u_f)
    ue_t = eta * g_t
    qs_t, al_t = 2.0 * c0 * eta * us * g_t, -w_f * ue_t / ve2
    us_dd = -w_f + us_d
    ue_dd = -w_f + eta * us_d
    qs_dd = 2.0 * c0 * (eta * us * us_dd - (1.0 - eta) * u_f * w_f + w_f * u_f)
    al_dd = (u_e * u_f - w_f * ue_dd) / ve2

    # thrust column: thrust line + strip through u_slip
    dx, dz = x_q * qs_t + x_a * al_t, z_q * qs_t + z_a * al_t
    dm = m_q * qs_t + m_a * al_t
    bxd, bzd = dx * cd + dz * sd, dz * cd - dx * sd
    col_t = (cd + bxd, bzd - sd, (bzd - sd) * y + t1 * cd, hz * cd + hx * sd + z * bxd - x * bzd + dm,
             -y * (cd + bxd) - t1 * sd)
    # tilt column: thrust line + strip, including the turn of the W -> B rotation itself
    dx, dz = x_q * qs_dd + x_a * al_dd, z_q * qs_dd + z_a * al_dd
    dm = m_q * qs_dd + m_a * al_dd
    bxd, bzd = dx * cd + dz * sd + bz, dz * cd - dx * sd - bx
    fxd, fzd = fxd + bxd, fzd + bzd
    col_d = (fxd, fzd, y * fzd - tq * sd, thrust * (hx * cd - hz * sd - l_hub) + z * bxd - x * bzd + dm,
             -y * fxd - tq * cd)
    # elevon column: strip coefficients only
    dx, dz = qs * (cl_de * sn - cd_de * cs), -qs * (cl_de * cs + cd_de * sn)
    bxd, bzd = dx * cd + dz * sd, dz * cd - dx * sd
    col_e = (bxd, bzd, y * bzd, z * bxd - x * bzd + mqs * cm_de, -y * bxd)
    return ((tl[0] + bx, tl[1] + bz, tl[2] + y * bz, tl[3] + z * bx - x * bz + mqs * cm, tl[4] - y * bx),
            col_t, col_d, col_e)


@_jit
def effectiveness(x, u, st, prm):
    """(nu (5), B (5 x 15)) for the control allocation (sec:fdm, fig:cascade; effectiveness.py) at
    state x (12) and actual actuators u (15):
    nu = [f_x, f_z, m_x, m_y, m_z] in B of stations, fuselage, fins and air brake (no gravity, no
    gear), B = d nu / d u. Thrust T_i acts through station i only, a tilt through its wing's 4
    stations, an elevon through its half wing's 2; the air brake through the airframe term."""
    ub, vb, wb, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    rho = density(prm, -x[2])
    af = airframe(prm, ub, vb, wb, p, q, r, rho, u[14])
    fx, fz, mx, my, mz = af[0], af[2], af[3], af[4], af[5]
    bt = np.zeros((15, 5))                  # B transposed: row j is the column of u_j
    for i in range(st.shape[0]):
        wing, el = int(st[i, 4]), int(st[i, 5])
        ld, dt, dd, de = station_jacobian(st, prm, i, ub, vb, wb, p, q, r, rho, u[i], u[8 + wing], u[10 + el])
        fx, fz, mx, my, mz = fx + ld[0], fz + ld[1], mx + ld[2], my + ld[3], mz + ld[4]
        for k in range(5):
            bt[i, k] = dt[k]
            bt[8 + wing, k] += dd[k]
            bt[10 + el, k] += de[k]
    ab = airbrake_column(prm, ub, vb, wb, rho, u[14])
    for k in range(5):
        bt[14, k] = ab[k]
    nu = np.empty(5)
    nu[0], nu[1], nu[2], nu[3], nu[4] = fx, fz, mx, my, mz
    return nu, bt.T


@_jit
def all_finite(a):
    """True if every entry of the 1-D array a is finite."""
    for j in range(a.shape[0]):
        if not math.isfinite(a[j]):
            return False
    return True


# ---- compile once per process, and plain Python on request -----------------------------------------
_warm = False


def warm_up() -> None:
    """Compile (first run: about 10 s) or load from numba's cache (under a second) every kernel
    the Python wrappers call, on a tiny input with the argument types they pass. Once per process."""
    global _warm
    if _warm:
        return
    st = np.zeros((8, 6))
    st[:, 3] = 1.0
    st[4:, 4] = 1.0
    st[:, 5] = [0, 0, 1, 1, 2, 2, 3, 3]
    prm = np.full(N_PRM, 0.5)
    prm[ISA_T0] = 2.0                       # a temperature above the lapse over 1 m
    gp, rbp, act = np.ones((4, 3)), np.ones(20), np.ones((4, 15))
    x, u = np.zeros(12), np.zeros(15)
    x[6] = 1.0
    R = rotation_nb(0.0, 0.0, 0.0)
    sp = (0.0,) * 9
    f = 1.0
    density(prm, f)
    calibrated_airspeed(prm, f, f)
    wrap_pi(f)
    all_finite(u)
    station_setup(st, prm, 0, f, f, f, f)
    setup(st, prm, u)
    strip_loads(sp, prm, f, f, f, f, f, f, f)
    station(st, prm, 0, f, f, f, f, f, f, f, f, f, f)
    airframe(prm, f, f, f, f, f, f, f, f)
    airbrake_column(prm, f, f, f, f, f)
    gear_loads(gp, prm, f, R, f, f, f, f, f, f)
    loads(x, u, R, st, prm, gp)
    rigid_body_derivative(rbp, x, f, f, f, f, f, f, R)
    derivative(x, u, st, prm, gp, rbp)
    actuator_step(u, u, act, False)
    model_step(x, u, u, act, False, 0.01, st, prm, gp, rbp)
    outputs_vector(x, u, st, prm, gp, rbp)
    station_jacobian(st, prm, 0, f, f, f, f, f, f, f, f, f, f)
    effectiveness(x, u, st, prm)
    _warm = True


# the compiled kernels by name (none under NUMBA_DISABLE_JIT=1, where they are plain functions)
_KERNELS = [name for name, obj in list(globals().items()) if hasattr(obj, "py_func")]


@contextlib.contextmanager
def pure_python():
    """Within the block every kernel of this module runs as its plain Python (.py_func), the kernels
    it calls included: the reference the compiled code is tested and benchmarked against. Compiles
    (warm_up) first; not for concurrent use from several threads."""
    warm_up()
    g = globals()
    saved = {name: g[name] for name in _KERNELS}
    try:
        for name, disp in saved.items():
            g[name] = disp.py_func
        yield
    finally:
        g.update(saved)
