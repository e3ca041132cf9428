"""Compiled kernels of the aircraft model (numba): ISA, loads of stations, airframe, air brake and
gear, the propellers' speed, power and available thrust, and the pseudo-control effectiveness B
(sec:config, sec:fdm).

These kernels are the model: the plant (tiltwing_fdm.kernels integrates eq:sys6dof with them) and
the flight controller's onboard model (tiltwing_fcs.onboard_model, through ForceModel.effectiveness) run
this code. forces.ForceModel packs a vehicle's constants into the arrays below and wraps the
kernels for Python callers. Pure-Python statements of the same physics (momentum theory, the
blended section coefficients, ISA, the rigid body) live with the tests (test/support/
reference_models.py), which check the kernels against them.

Inputs are float64 numpy arrays and floats; the constants are packed once per vehicle:
  st    (8, 6)   stations, columns ST_*: pivot x, y, z (m, B), spin (+-1), wing (0 front, 1 rear),
                 elevon (0..3)
  prm   (N_PRM)  load-model and ISA constants, named by the indices K_SS ... ISA_EXP below
  gp    (4, 3)   gear contact points in B, m
  pp    (N_PP)   propeller map and motor limits, named by PP_CT0 ... PP_D (tiltwing_model.propulsion)
  u_act (15)     actual actuators, indices U_* (the layout of tiltwing_common.actuator_layout, checked equal by
                 test/fdm/test_fdm_kernels.py)
Body velocity (vx, vy, vz) in m/s and body rate (p, q, r) in rad/s are the components of v^B and
omega^B. Frames: N = North-East-Down, B = body, W = tilted wing frame (x_W along the chord towards
the leading edge, z_W normal to it). SI units, radians.

numba's on-disk cache (cache=True, in __pycache__ next to this file) is invalidated when this file
changes; tiltwing_fdm.kernels, which calls these kernels, drops its own cache when this file's
content changes (numba would not notice). NUMBA_DISABLE_JIT=1 runs every kernel as plain Python
(slow; for debugging); pure_python() does the same within one process for tests and benchmarks.
warm_up() compiles (or loads from the cache) every kernel the Python wrappers call, once per process.
"""

from __future__ import annotations

import contextlib
import math

import numba
import numpy as np

_jit = numba.njit(cache=True)

# ---- indices of prm (load-model constants, packed by forces.ForceModel) -------------------------
(
    K_SS,
    ETA,
    S_STRIP,
    CHORD,  # slipstream factor, immersed fraction, strip S, c
    CL_A,
    ALPHA0,
    ALPHA_S,
    BLEND,
    CD0,
    K_I,
    CD90,
    CM0,
    TAU_E,
    CM_E,
    TAU_ES,  # section data, aero.AeroCoeffs
    L_HUB,
    DISC,
    K_Q,
    DTK_STEP,  # hub offset, disc area, Q/T, 0.5 N as T/(2A)
    CDA,
    FIN_SA,
    FIN_X,
    FIN_Z,
    AB_SCW,
    AB_X,
    AB_Z,  # fuselage C_D S, fin S a and centre, brake S C_W
    GEAR_K,
    GEAR_C,
    GEAR_MU,
    GEAR_EPS2,
    GEAR_REACH,  # gear spring, damper, mu, v_eps^2, reach
    ISA_T0,
    ISA_P0,
    ISA_LAPSE,
    ISA_R,
    ISA_GAMMA,  # ISA constants of atmosphere.py (passed in, not
    ISA_RHO0,
    ISA_A0,
    ISA_EXP,  # imported, so no other file is frozen in the cache)
    N_PRM,
) = range(40)

# ---- columns of st (one row per station, packed by forces.ForceModel) ---------------------------
ST_X, ST_Y, ST_Z, ST_SPIN, ST_WING, ST_ELEVON, N_ST = range(7)

# ---- the actuator vector u_act (tiltwing_common.actuator_layout)--------------------------------------
U_THRUST = 0  # T_1..8 at U_THRUST + station index, N
U_TILT_FRONT = 8  # delta_w of the front wing, rad; the rear wing's follows (U_TILT_FRONT + wing)
U_TILT_REAR = 9
U_ELEVON = 10  # delta_e,1..4 at U_ELEVON + elevon index, rad
U_AIRBRAKE = 14  # delta_ab, rad
N_U = 15


# ---- atmosphere and kinematics ------------------------------------------------------------------
@_jit
def density(prm, h_m):
    """ISA air density, kg/m^3, at geopotential altitude h_m (troposphere, clamped to -500..11000 m):
    rho = rho_0 (T / T_0)^(g_0 / (L R) - 1), T = T_0 - L h."""
    h = min(max(h_m, -500.0), 11000.0)
    t = prm[ISA_T0] - prm[ISA_LAPSE] * h
    return prm[ISA_RHO0] * (t / prm[ISA_T0]) ** (prm[ISA_EXP] - 1.0)


@_jit
def calibrated_airspeed(prm, v_tas_mps, h_m):
    """V_CAS, m/s, from true airspeed v_tas_mps at altitude h_m by the subsonic compressible pitot
    relation (ISA, no wind): q_c = p ((1 + 0.2 M^2)^3.5 - 1), V_CAS = a_0 sqrt(5 ((q_c/p_0 + 1)^(2/7) - 1))."""
    h = min(max(h_m, -500.0), 11000.0)
    t0, p0 = prm[ISA_T0], prm[ISA_P0]
    t = t0 - prm[ISA_LAPSE] * h
    p = p0 * (t / t0) ** prm[ISA_EXP]
    mach = v_tas_mps / math.sqrt(prm[ISA_GAMMA] * prm[ISA_R] * t)
    qc = p * ((1.0 + 0.2 * mach * mach) ** 3.5 - 1.0)
    return prm[ISA_A0] * math.sqrt(5.0 * ((qc / p0 + 1.0) ** (2.0 / 7.0) - 1.0))


@_jit
def rotation_nb(phi, theta, psi):
    """R_NB (body to N) as a row-major 9-tuple for the 3-2-1 Euler angles, rad: the compiled copy
    of tiltwing_common.frames.rotation_nb (numba's cache follows this file; test_fdm_kernels checks
    that the two agree)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (
        ct * cp,
        sf * st * cp - cf * sp,
        cf * st * cp + sf * sp,
        ct * sp,
        sf * st * sp + cf * cp,
        cf * st * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    )


# ---- loads (forces.ForceModel, ground.Gear) ---------------------------------------------------------
@_jit
def station_setup(st, prm, i, thrust, cd, sd, de):
    """What station i needs that is fixed while the actuators are (one RK4 step), for thrust (N),
    tilt cosine/sine cd, sd and elevon de (rad): sp = (x, y, z, cd, sd, hub x, hub z, T/(2A), de),
    and the loads (f_x, f_z, m_x, m_y, m_z) in B of its thrust line and reaction torque. Thrust acts
    along x_W = (cd, 0, -sd); the hub sits l_hub ahead of the pivot along x_W."""
    x, y, z, spin = st[i, ST_X], st[i, ST_Y], st[i, ST_Z], st[i, ST_SPIN]
    l_hub = prm[L_HUB]
    hx, hz = x + l_hub * cd, z - l_hub * sd
    fx, fz = thrust * cd, -thrust * sd
    tq = -spin * prm[K_Q] * thrust  # reaction torque along x_W
    return (
        (x, y, z, cd, sd, hx, hz, max(thrust, 0.0) / (2.0 * prm[DISC]), de),
        (fx, fz, y * fz + tq * cd, hz * fx - hx * fz, -y * fx - tq * sd),
    )


@_jit
def setup(st, prm, u_act):
    """Per-step constants for actual actuators u_act (15): station setups sps (8 x 9, rows as
    station_setup's sp), their summed thrust-line and reaction-torque loads (f_x, f_z, m_x, m_y,
    m_z) in B, and delta_ab (rad)."""
    n = st.shape[0]
    sps = np.empty((n, 9))
    fx = fz = mx = my = mz = 0.0
    c0, s0 = math.cos(u_act[U_TILT_FRONT]), math.sin(u_act[U_TILT_FRONT])
    c1, s1 = math.cos(u_act[U_TILT_REAR]), math.sin(u_act[U_TILT_REAR])
    for i in range(n):
        if int(st[i, ST_WING]) == 0:
            cd, sd = c0, s0
        else:
            cd, sd = c1, s1
        sp, tl = station_setup(st, prm, i, u_act[U_THRUST + i], cd, sd, u_act[U_ELEVON + int(st[i, ST_ELEVON])])
        for j in range(9):
            sps[i, j] = sp[j]
        fx, fz, mx, my, mz = fx + tl[0], fz + tl[1], mx + tl[2], my + tl[3], mz + tl[4]
    return sps, (fx, fz, mx, my, mz), u_act[U_AIRBRAKE]


@_jit
def hub_axial_inflow(sp, vx, vz, p, q, r):
    """Axial inflow V_ax (m/s) of the propeller of station setup sp: the velocity of its hub (body
    motion vx, vz m/s and p, q, r rad/s, at the hub (hx, y, hz) in B) along its thrust axis x_W,
    + when the air comes into the disc from ahead. The one velocity both the slipstream
    (strip_loads) and the propeller map (rotor_table) see."""
    y, cd, sd, hx, hz = sp[1], sp[3], sp[4], sp[5], sp[6]
    return (vx + q * hz - r * y) * cd - (vz + p * y - q * hx) * sd


@_jit
def strip_loads(sp, prm, vx, vy, vz, p, q, r, rho):
    """Loads (f_x, f_z, m_x, m_y, m_z) in B of the strip of station setup sp (sec:config).

    Local velocity from body motion (vx, vy, vz m/s; p, q, r rad/s) in the wing frame W, plus the
    slipstream k w_i of its propeller over the immersed fraction eta of the strip. w_i is momentum
    theory's induced velocity at the hub's axial inflow V0: w_i = -V0/2 + sqrt(V0^2/4 + T/(2 rho A)),
    with V0 taken as 0 in axial descent (no valid solution there; zero thrust gives zero w_i).
    Alpha from the area-weighted chordwise speed u_e = u_f + eta u_slip; dynamic pressure
    area-weighted, q S = rho/2 S [eta ((u_f + u_slip)^2 + w^2) + (1 - eta)(u_f^2 + w^2)].
    Section coefficients: attached flow C_L = a (alpha - alpha0 + tau de), C_D = cd0 + k C_L^2,
    C_m = cm0 + cm_e de, blended with weight s = (1 + tanh((alpha^2 - alpha_s^2)/(2 alpha_s blend)))/2
    into a flat plate at a_f = alpha + tau_s de (C_L = cd90 sin a_f cos a_f, C_D = cd0 + cd90 sin^2 a_f,
    C_m = cm0 - cd90/4 sin a_f): continuous over alpha in -180..180 deg.
    X_W = q S (C_L sin a - C_D cos a), Z_W = -q S (C_L cos a + C_D sin a), M = q S c C_m, then W -> B."""
    x, y, z, cd, sd, tk, de = sp[0], sp[1], sp[2], sp[3], sp[4], sp[7], sp[8]
    k_ss, eta, area, chord = prm[K_SS], prm[ETA], prm[S_STRIP], prm[CHORD]
    cla, a0, als, blend, cd0, ki = prm[CL_A], prm[ALPHA0], prm[ALPHA_S], prm[BLEND], prm[CD0], prm[K_I]
    cd90, cm0, tau, cme, tau_s = prm[CD90], prm[CM0], prm[TAU_E], prm[CM_E], prm[TAU_ES]
    h = 0.5 * hub_axial_inflow(sp, vx, vz, p, q, r)  # half the axial inflow
    if h < 0.0:
        h = 0.0  # descent: hover value (docstring)
    u_slip = k_ss * (math.sqrt(h * h + tk / rho) - h)  # k * induced_velocity(T, 2 h, rho, A)
    sx, sz = vx + q * z - r * y, vz + p * y - q * x
    u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd  # strip velocity in W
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
    bx, bz = X * cd + Z * sd, Z * cd - X * sd  # W -> B
    return bx, bz, y * bz, z * bx - x * bz + qs * chord * cm, -y * bx


@_jit
def station(st, prm, i, vx, vy, vz, p, q, r, rho, thrust, tilt, de):
    """Loads (f_x, f_z, m_x, m_y, m_z) in B of station i: thrust line, reaction torque and strip."""
    sp, tl = station_setup(st, prm, i, thrust, math.cos(tilt), math.sin(tilt), de)
    sl = strip_loads(sp, prm, vx, vy, vz, p, q, r, rho)
    return tl[0] + sl[0], tl[1] + sl[1], tl[2] + sl[2], tl[3] + sl[3], tl[4] + sl[4]


@_jit
def airframe(prm, vx, vy, vz, p, q, r, rho, delta_ab):
    """Fuselage drag, fin side force and air-brake drag q S C_W sin(delta_ab) along the relative
    wind (sec:config): (f_x, f_y, f_z, m_x, m_y, m_z) in B."""
    vel = math.sqrt(vx * vx + vy * vy + vz * vz)
    k = -0.5 * rho * vel * (prm[CDA] + prm[AB_SCW] * math.sin(delta_ab))
    fx, fy, fz = k * vx, k * vy, k * vz
    kab = -0.5 * rho * vel * prm[AB_SCW] * math.sin(delta_ab)
    ax, az = prm[AB_X], prm[AB_Z]
    mx = -az * kab * vy
    my = az * kab * vx - ax * kab * vz
    mz = ax * kab * vy
    # fin: side force from the sideslip at the fin, linear in small angles (q S a beta ~ rho/2 S a |vx| vy)
    sa, fxm, fzm = prm[FIN_SA], prm[FIN_X], prm[FIN_Z]
    vf, uf = vy + r * fxm - p * fzm, vx + q * fzm
    yf = -0.5 * rho * sa * abs(uf) * vf
    fy += yf
    mx += -fzm * yf
    mz += fxm * yf
    return fx, fy, fz, mx, my, mz


@_jit
def airbrake_column(prm, vx, vy, vz, rho, delta_ab):
    """d (f_x, f_z, m_x, m_y, m_z) / d delta_ab in B (per rad) of the air-brake drag of airframe()."""
    vel = math.sqrt(vx * vx + vy * vy + vz * vz)
    kd = -0.5 * rho * vel * prm[AB_SCW] * math.cos(delta_ab)
    ax, az = prm[AB_X], prm[AB_Z]
    return kd * vx, kd * vz, -az * kd * vy, kd * (az * vx - ax * vz), ax * kd * vy


@_jit
def gear_loads(gp, prm, r_z, R, vx, vy, vz, p, q, r):
    """Landing gear on flat ground z^N = 0: per contact point depth d = z^N (+ below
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
        bu, bv, bw = vx + q * z - r * y, vy + r * x - p * z, vz + p * y - q * x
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
def air_velocity_b(x, R, wind_n):
    """Air-relative velocity in B, m/s: v^B - R_BN w^N, for the ground-relative body velocity of
    state x (12), R = R_NB of x and the velocity of the air w^N (3, m/s, N). With no wind
    (w^N = 0) it is v^B itself, unchanged to the bit."""
    wx, wy, wz = wind_n[0], wind_n[1], wind_n[2]
    if wx == 0.0 and wy == 0.0 and wz == 0.0:
        return x[6], x[7], x[8]
    return (
        x[6] - (R[0] * wx + R[3] * wy + R[6] * wz),
        x[7] - (R[1] * wx + R[4] * wy + R[7] * wz),
        x[8] - (R[2] * wx + R[5] * wy + R[8] * wz),
    )


@_jit
def loads_set(x, R, sps, tl, dab, prm, gp, wind_n):
    """Non-gravitational body loads (f_x, f_y, f_z, m_x, m_y, m_z, on_ground) in B (N, N m) at
    state x (12) with R = R_NB of x, the velocity of the air wind_n (3, m/s, N) and the per-step
    constants of setup(): stations, airframe, air brake and gear. The strips (their propellers'
    inflow included), the fuselage, fins and air brake see the air-relative velocity
    (air_velocity_b); the gear sees the ground-relative v^B."""
    vx, vy, vz, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    wx, wy, wz = air_velocity_b(x, R, wind_n)
    rho = density(prm, -x[2])
    ax, ay, az, amx, amy, amz = airframe(prm, wx, wy, wz, p, q, r, rho, dab)
    fx, fz, mx, my, mz = tl[0] + ax, tl[1] + az, tl[2] + amx, tl[3] + amy, tl[4] + amz
    for i in range(sps.shape[0]):
        sfx, sfz, smx, smy, smz = strip_loads(sps[i], prm, wx, wy, wz, p, q, r, rho)
        fx += sfx
        fz += sfz
        mx += smx
        my += smy
        mz += smz
    gfx, gfy, gfz, gmx, gmy, gmz, on_ground = gear_loads(gp, prm, x[2], R, vx, vy, vz, p, q, r)
    return fx + gfx, ay + gfy, fz + gfz, mx + gmx, my + gmy, mz + gmz, on_ground


@_jit
def loads(x, u_act, R, st, prm, gp, wind_n):
    """loads_set for actual actuators u_act (15) and the velocity of the air wind_n (3, m/s, N),
    building their setup() here."""
    sps, tl, dab = setup(st, prm, u_act)
    return loads_set(x, R, sps, tl, dab, prm, gp, wind_n)


# ---- propellers and motors (tiltwing_model.propulsion) ------------------------------------------
# pp (N_PP): C_T0, J_0, C_P0, k_P, n_max (rev/s), shaft power limit (W), electrical efficiency, D (m)
PP_CT0, PP_J0, PP_CP0, PP_KP, PP_NMAX, PP_PMAX, PP_ETA, PP_D, N_PP = range(9)
# columns of rotor_table's rows
RT_V_AX, RT_N, RT_P_SHAFT, RT_T_AVAIL, N_RT = range(5)


@_jit
def rotor_speed(pp, thrust, v_ax, rho):
    """Rotor speed n (rev/s) that gives thrust (N) at axial inflow v_ax (m/s) and density rho:
    C_T(J) = C_T0 (1 - J / J_0), J = V / (n D), so T = rho D^4 C_T0 (n^2 - b n) with b = V / (D J_0)
    and n = b/2 + sqrt(b^2/4 + T / (rho D^4 C_T0)). V = max(v_ax, 0) (axial descent: the hover
    value, as the slipstream); thrust <= 0: 0 (the motor stopped)."""
    if thrust <= 0.0:
        return 0.0
    d = pp[PP_D]
    b = max(v_ax, 0.0) / (d * pp[PP_J0])
    return 0.5 * b + math.sqrt(0.25 * b * b + thrust / (rho * d**4 * pp[PP_CT0]))


@_jit
def rotor_shaft_power(pp, n, v_ax, rho):
    """Shaft power (W) at rotor speed n (rev/s) and axial inflow v_ax (m/s): P = rho n^3 D^5 C_P(J),
    C_P(J) = C_P0 (1 - k_P (J / J_0)^2), i.e. P = rho D^5 C_P0 n (n^2 - k_P b^2), b = V / (D J_0)."""
    if n <= 0.0:
        return 0.0
    d = pp[PP_D]
    b = max(v_ax, 0.0) / (d * pp[PP_J0])
    return rho * d**5 * pp[PP_CP0] * n * (n * n - pp[PP_KP] * b * b)


@_jit
def rotor_thrust_available(pp, v_ax, rho):
    """Largest thrust (N) the rotor gives at axial inflow v_ax (m/s): at the lower of the speed
    limit n_max and the speed n_P at which the shaft power reaches its limit (P(n_P) = P_max, the
    one root of n^3 - k_P b^2 n - P_max / (rho D^5 C_P0) above b, by Newton from above, where the
    cubic is convex and increasing). 0 where that speed does not exceed b (J >= J_0)."""
    d = pp[PP_D]
    b = max(v_ax, 0.0) / (d * pp[PP_J0])
    kb2 = pp[PP_KP] * b * b
    pk = pp[PP_PMAX] / (rho * d**5 * pp[PP_CP0])
    n = b + pk ** (1.0 / 3.0)  # f(n) > 0 here: above the root
    for _ in range(50):
        dn = (n * (n * n - kb2) - pk) / (3.0 * n * n - kb2)
        n -= dn
        if dn < 1e-12 * n:
            break
    n = min(n, pp[PP_NMAX])
    if n <= b:
        return 0.0
    return rho * d**4 * pp[PP_CT0] * (n * n - b * n)


@_jit
def rotor_table(x, u_act, st, prm, pp, wind_n):
    """Per propeller (rows in station order) at state x (12), actual actuators u_act (15) and the
    velocity of the air wind_n (3, m/s, N): axial inflow V_ax (m/s, of the air-relative velocity),
    rotor speed n (rev/s), shaft power (W) for its thrust u_act[i], and the thrust available at that
    inflow (N); columns RT_*."""
    sps, _, _ = setup(st, prm, u_act)
    rho = density(prm, -x[2])
    wx, _, wz = air_velocity_b(x, rotation_nb(x[3], x[4], x[5]), wind_n)
    n_st = st.shape[0]
    out = np.empty((n_st, N_RT))
    for i in range(n_st):
        v = hub_axial_inflow(sps[i], wx, wz, x[9], x[10], x[11])
        n = rotor_speed(pp, u_act[U_THRUST + i], v, rho)
        out[i, RT_V_AX] = v
        out[i, RT_N] = n
        out[i, RT_P_SHAFT] = rotor_shaft_power(pp, n, v, rho)
        out[i, RT_T_AVAIL] = rotor_thrust_available(pp, v, rho)
    return out


@_jit
def electric_power(x, u_act, st, prm, pp, wind_n):
    """Electrical power (W) the motors draw at state x, actual actuators u_act and the velocity of
    the air wind_n (3, m/s, N): the sum of the shaft powers of rotor_table over the motor and
    controller efficiency."""
    rt = rotor_table(x, u_act, st, prm, pp, wind_n)
    total = 0.0
    for i in range(rt.shape[0]):
        total += rt[i, RT_P_SHAFT]
    return total / pp[PP_ETA]


@_jit
def motors_power(x, u_act, st, prm, pp, cap, wind_n):
    """(electrical power (W), number of thrusts capped) of the motors at state x (12), actuators
    u_act (15) and the velocity of the air wind_n (3, m/s, N; the inflow is air-relative): the sum over the propellers of rotor_shaft_power at rotor_speed for its thrust and
    hub_axial_inflow, over the efficiency (what electric_power gives, without its tables). With
    cap, each thrust in u_act whose rotor would exceed the speed or the shaft power limit is first
    lowered in place to rotor_thrust_available (T and P grow with n above b, so the thrust is
    within the limits exactly when its speed and power are)."""
    rho = density(prm, -x[2])
    wx, _, wz = air_velocity_b(x, rotation_nb(x[3], x[4], x[5]), wind_n)
    c0, s0 = math.cos(u_act[U_TILT_FRONT]), math.sin(u_act[U_TILT_FRONT])
    c1, s1 = math.cos(u_act[U_TILT_REAR]), math.sin(u_act[U_TILT_REAR])
    total = 0.0
    n_cap = 0
    for i in range(st.shape[0]):
        if int(st[i, ST_WING]) == 0:
            cd, sd = c0, s0
        else:
            cd, sd = c1, s1
        sp, _ = station_setup(st, prm, i, u_act[U_THRUST + i], cd, sd, 0.0)
        v = hub_axial_inflow(sp, wx, wz, x[9], x[10], x[11])
        n = rotor_speed(pp, u_act[U_THRUST + i], v, rho)
        p = rotor_shaft_power(pp, n, v, rho)
        if cap and (n > pp[PP_NMAX] or p > pp[PP_PMAX]):
            u_act[U_THRUST + i] = rotor_thrust_available(pp, v, rho)
            n = rotor_speed(pp, u_act[U_THRUST + i], v, rho)
            p = rotor_shaft_power(pp, n, v, rho)
            n_cap += 1
        total += p
    return total / pp[PP_ETA], n_cap


# ---- effectiveness (effectiveness.py) ---------------------------------------------------------------
@_jit
def station_jacobian(st, prm, i, vx, vy, vz, p, q, r, rho, thrust, tilt, de):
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
    spin, l_hub = st[i, ST_SPIN], prm[L_HUB]
    # thrust line and reaction torque: linear in T; tilt turns x_W and moves the hub
    tq = -spin * prm[K_Q] * thrust
    t1 = -spin * prm[K_Q]
    fxd, fzd = -thrust * sd, -thrust * cd
    # strip, value exactly as strip_loads
    a_ax = vx + q * hz - r * y
    b_ax = vz + p * y - q * hx
    h = 0.5 * (a_ax * cd - b_ax * sd)
    h_d = 0.5 * (-q * l_hub - a_ax * sd - b_ax * cd)
    if h < 0.0:
        h, h_d = 0.0, 0.0
    root = math.sqrt(h * h + tk / rho)
    u_slip = k_ss * (root - h)
    g_t = k_ss / (rho * (root + math.sqrt(root * root + prm[DTK_STEP] / rho)) * 2.0 * prm[DISC])
    if thrust < 0.0:
        g_t = 0.0
    us_d = k_ss * (h / root - 1.0) * h_d if root > 0.0 else 0.0  # d u_slip / d tilt
    sx, sz = vx + q * z - r * y, vz + p * y - q * x
    u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd
    u_e = u_f + eta * u_slip
    ve2 = u_e * u_e + w_f * w_f
    if ve2 < 1e-12:  # no strip load: thrust line only
        return (
            tl,
            (cd, -sd, -y * sd + t1 * cd, hz * cd + hx * sd, -y * cd - t1 * sd),
            (fxd, fzd, y * fzd - tq * sd, thrust * (hx * cd - hz * sd - l_hub), -y * fxd - tq * cd),
            (0.0, 0.0, 0.0, 0.0, 0.0),
        )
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
    col_t = (
        cd + bxd,
        bzd - sd,
        (bzd - sd) * y + t1 * cd,
        hz * cd + hx * sd + z * bxd - x * bzd + dm,
        -y * (cd + bxd) - t1 * sd,
    )
    # tilt column: thrust line + strip, including the turn of the W -> B rotation itself
    dx, dz = x_q * qs_dd + x_a * al_dd, z_q * qs_dd + z_a * al_dd
    dm = m_q * qs_dd + m_a * al_dd
    bxd, bzd = dx * cd + dz * sd + bz, dz * cd - dx * sd - bx
    fxd, fzd = fxd + bxd, fzd + bzd
    col_d = (
        fxd,
        fzd,
        y * fzd - tq * sd,
        thrust * (hx * cd - hz * sd - l_hub) + z * bxd - x * bzd + dm,
        -y * fxd - tq * cd,
    )
    # elevon column: strip coefficients only
    dx, dz = qs * (cl_de * sn - cd_de * cs), -qs * (cl_de * cs + cd_de * sn)
    bxd, bzd = dx * cd + dz * sd, dz * cd - dx * sd
    col_e = (bxd, bzd, y * bzd, z * bxd - x * bzd + mqs * cm_de, -y * bxd)
    return (
        (tl[0] + bx, tl[1] + bz, tl[2] + y * bz, tl[3] + z * bx - x * bz + mqs * cm, tl[4] - y * bx),
        col_t,
        col_d,
        col_e,
    )


@_jit
def effectiveness(x, u_act, st, prm):
    """(nu (5), B (5 x 15)) for the control allocation (sec:fdm, fig:cascade; effectiveness.py) at
    state x (12) and actual actuators u_act (15):
    nu = [f_x, f_z, m_x, m_y, m_z] in B of stations, fuselage, fins and air brake (no gravity, no
    gear), B = d nu / d u_act. Thrust T_i acts through station i only, a tilt through its wing's 4
    stations, an elevon through its half wing's 2; the air brake through the airframe term."""
    vx, vy, vz, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    rho = density(prm, -x[2])
    af = airframe(prm, vx, vy, vz, p, q, r, rho, u_act[U_AIRBRAKE])
    fx, fz, mx, my, mz = af[0], af[2], af[3], af[4], af[5]
    bt = np.zeros((N_U, 5))  # B transposed: row j is the column of u_j
    for i in range(st.shape[0]):
        j_t, j_d, j_e = U_THRUST + i, U_TILT_FRONT + int(st[i, ST_WING]), U_ELEVON + int(st[i, ST_ELEVON])
        ld, dt, dd, de = station_jacobian(st, prm, i, vx, vy, vz, p, q, r, rho, u_act[j_t], u_act[j_d], u_act[j_e])
        fx, fz, mx, my, mz = fx + ld[0], fz + ld[1], mx + ld[2], my + ld[3], mz + ld[4]
        for k in range(5):
            bt[j_t, k] = dt[k]
            bt[j_d, k] += dd[k]
            bt[j_e, k] += de[k]
    ab = airbrake_column(prm, vx, vy, vz, rho, u_act[U_AIRBRAKE])
    for k in range(5):
        bt[U_AIRBRAKE, k] = ab[k]
    nu = np.empty(5)
    nu[0], nu[1], nu[2], nu[3], nu[4] = fx, fz, mx, my, mz
    return nu, bt.T


# ---- compile once per process, and plain Python on request -----------------------------------------
_warm = False


def warm_up() -> None:
    """Compile (first run: about 10 s) or load from numba's cache (under a second) every kernel
    the Python wrappers call, on a tiny input with the argument types they pass. Once per process."""
    global _warm
    if _warm:
        return
    st = np.zeros((8, N_ST))
    st[:, ST_SPIN] = 1.0
    st[4:, ST_WING] = 1.0
    st[:, ST_ELEVON] = [0, 0, 1, 1, 2, 2, 3, 3]
    prm = np.full(N_PRM, 0.5)
    prm[ISA_T0] = 2.0  # a temperature above the lapse over 1 m
    gp = np.ones((4, 3))
    x, u_act = np.zeros(12), np.zeros(N_U)
    x[6] = 1.0
    R = rotation_nb(0.0, 0.0, 0.0)
    sp = (0.0,) * 9
    f = 1.0
    density(prm, f)
    calibrated_airspeed(prm, f, f)
    station_setup(st, prm, 0, f, f, f, f)
    setup(st, prm, u_act)
    strip_loads(sp, prm, f, f, f, f, f, f, f)
    station(st, prm, 0, f, f, f, f, f, f, f, f, f, f)
    airframe(prm, f, f, f, f, f, f, f, f)
    airbrake_column(prm, f, f, f, f, f)
    gear_loads(gp, prm, f, R, f, f, f, f, f, f)
    air_velocity_b(x, R, np.zeros(3))
    loads(x, u_act, R, st, prm, gp, np.zeros(3))
    pp = np.full(N_PP, 0.5)
    hub_axial_inflow(sp, f, f, f, f, f)
    rotor_speed(pp, f, f, f)
    rotor_shaft_power(pp, f, f, f)
    rotor_thrust_available(pp, f, f)
    rotor_table(x, u_act, st, prm, pp, np.zeros(3))
    electric_power(x, u_act, st, prm, pp, np.zeros(3))
    motors_power(x, u_act, st, prm, pp, True, np.zeros(3))
    station_jacobian(st, prm, 0, f, f, f, f, f, f, f, f, f, f)
    effectiveness(x, u_act, st, prm)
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
