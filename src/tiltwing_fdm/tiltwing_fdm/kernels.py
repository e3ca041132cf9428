"""Compiled kernels of the plant (numba): eq:sys6dof, RK4, actuators, thrust capped by the rotors,
energy drawn, and the outputs (sec:fdm); the air in motion (environment.py: steady wind, gust,
Dryden filters) and the sensor stage (sensors.py: delay, sample-and-hold, seeded noise, the
derived quantities).

The loads come from the aircraft model's kernels (tiltwing_model.kernels: stations, airframe,
air brake, gear, ISA); this file adds what makes the model a simulation: the rigid-body equations
eq:sys6dof, the fixed-step RK4 holding the actuators, the first-order rate- and position-limited
actuators, and the AircraftOutputs numbers in one vector. The Python classes in rigid_body.py,
actuators.py, model.py, environment.py and sensors.py call these kernels (bench/bench_fdm.py
gives the model's cost compiled and as plain Python).

Inputs are float64 numpy arrays and floats; besides the model's st, prm, gp (tiltwing_model.kernels):
  rbp   (20)     rigid body: mass (kg), g (m/s^2), J (9, row-major, kg m^2), J^-1 (9)
  act   (4, 15)  actuators: lo, hi, gain 1 - exp(-dt/tau), rate limit * dt (tiltwing_common.actuator_layout)
  u_act (15)     actual actuators; u_cmd (15) commanded ones
  wind_n (3)     velocity of the air at the CG in N, m/s (tiltwing_fdm.environment), held over a step
  pp    (N_PP)   propeller map and motor limits (tiltwing_model.kernels PP_*, tiltwing_model.propulsion)
Body velocity (vx, vy, vz) in m/s and body rate (p, q, r) in rad/s are the components of v^B and
omega^B. Frames: N = North-East-Down, B = body. SI units, radians.

numba's on-disk cache (cache=True, in __pycache__ next to this file) is invalidated when this file
changes, not when a kernel it calls in tiltwing_model/kernels.py does: _drop_stale_cache() below
removes this file's cache when that file's content differs from the one it was compiled against.
NUMBA_DISABLE_JIT=1 runs every kernel as plain Python (slow; for debugging); pure_python() does
the same within one process, the model's kernels included. warm_up() compiles (or loads from the
cache) every kernel the Python wrappers call, once per process.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
from pathlib import Path

import numba
import numpy as np
from tiltwing_model.kernels import (
    N_PP,
    N_PRM,
    N_U,
    U_TILT_FRONT,
    U_TILT_REAR,
    air_velocity_b,
    calibrated_airspeed,
    loads,
    loads_set,
    motors_power,
    rotation_nb,
    setup,
)

from tiltwing_model import kernels as MK


def _drop_stale_cache() -> None:
    """Remove this file's numba cache when tiltwing_model/kernels.py is not the file it was built
    against (a stamp of that file's SHA-256 beside the cache). Cheap: one hash per process."""
    if os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("NUMBA_DISABLE_JIT") == "1":
        return  # a cache elsewhere (tests use their own, empty one) or none at all
    cache = Path(__file__).resolve().parent / "__pycache__"
    digest = hashlib.sha256(Path(MK.__file__).read_bytes()).hexdigest()
    stamp = cache / (Path(__file__).stem + ".model-kernels.sha256")
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        for f in cache.glob(Path(__file__).stem + ".*.nb[ic]"):
            f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only install: numba then caches elsewhere or not at all
        pass


_drop_stale_cache()
_jit = numba.njit(cache=True)

# ---- layout of the outputs vector (outputs_vector) -------------------------------------------------
OUT_X, OUT_V_C, OUT_V_N, OUT_V_B_DOT, OUT_N_B = slice(0, 12), slice(12, 15), slice(15, 18), slice(18, 21), slice(21, 24)
OUT_SCALARS = slice(24, 34)  # v_cas, v_tas, v_gnd, gamma, chi, alpha, beta, altitude, h_hat, on_ground
OUT_U = slice(34, 49)
OUT_WIND_N = slice(49, 52)  # the velocity of the air in N the outputs were computed with, m/s
N_OUT = 52


# ---- angles -------------------------------------------------------------------------------------
@_jit
def wrap_pi(a):
    """Angle wrapped to [-pi, pi): the compiled copy of tiltwing_common.frames.wrap_pi (compiled
    here so that numba's cache follows this file, module docstring; test_fdm_kernels checks they
    agree)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# ---- eq:sys6dof and RK4 (rigid_body.py, model.py) --------------------------------------------------
@_jit
def rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R):
    """dx/dt (12) of eq:sys6dof at state x = [r^N, (phi, theta, psi), v^B, omega^B] under the
    non-gravitational body force (fx, fy, fz) (N) and moment (mx, my, mz) (N m); R = R_NB of x.
    Gravity enters as R_BN g (eq:sys6dof_v)."""
    phi, th, vx, vy, vz, p, q, r = x[3], x[4], x[6], x[7], x[8], x[9], x[10], x[11]
    xd = np.empty(12)
    # position: R_NB v^B
    xd[0] = R[0] * vx + R[1] * vy + R[2] * vz
    xd[1] = R[3] * vx + R[4] * vy + R[5] * vz
    xd[2] = R[6] * vx + R[7] * vy + R[8] * vz
    # Euler kinematics R_PhiB omega^B
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(th), math.tan(th)
    xd[3] = p + (q * sf + r * cf) * tt
    xd[4] = q * cf - r * sf
    xd[5] = (q * sf + r * cf) / ct
    # translational: -omega x v + R_BN g + f/m ; R_BN g = g * (third row of R_NB)
    g, im = rbp[1], 1.0 / rbp[0]
    xd[6] = r * vy - q * vz + g * R[6] + fx * im
    xd[7] = p * vz - r * vx + g * R[7] + fy * im
    xd[8] = q * vx - p * vy + g * R[8] + fz * im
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
def state_derivative(x, sps, tl, dab, prm, gp, rbp, wind_n):
    """dx/dt of eq:sys6dof at state x with the loads of the per-step constants of setup() in the
    air moving at wind_n (3, m/s, N)."""
    R = rotation_nb(x[3], x[4], x[5])
    fx, fy, fz, mx, my, mz, _ = loads_set(x, R, sps, tl, dab, prm, gp, wind_n)
    return rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R)


@_jit
def derivative(x, u_act, st, prm, gp, rbp):
    """dx/dt of eq:sys6dof at state x (12) with actual actuators u_act (15), in still air."""
    sps, tl, dab = setup(st, prm, u_act)
    return state_derivative(x, sps, tl, dab, prm, gp, rbp, np.zeros(3))


@_jit
def rk4_step(x, u_act, dt, st, prm, gp, rbp, wind_n):
    """One classical fixed-step RK4 step of eq:sys6dof over dt (s), actuators u_act and the wind
    wind_n (3, m/s, N) held constant over the four stages."""
    sps, tl, dab = setup(st, prm, u_act)
    k1 = state_derivative(x, sps, tl, dab, prm, gp, rbp, wind_n)
    h = 0.5 * dt
    k2 = state_derivative(x + h * k1, sps, tl, dab, prm, gp, rbp, wind_n)
    k3 = state_derivative(x + h * k2, sps, tl, dab, prm, gp, rbp, wind_n)
    k4 = state_derivative(x + dt * k3, sps, tl, dab, prm, gp, rbp, wind_n)
    s = dt / 6.0
    return x + s * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@_jit
def actuator_step(u_act, u_cmd, act, aligned):
    """New actual actuators (15) one step from u_act towards u_cmd (actuators.py): target =
    clip(u_cmd, lo, hi) (both tilts their mean if aligned); du = (target - u_act) gain limited to
    +-rate dt; u_act + du clipped to [lo, hi]."""
    n = u_act.shape[0]
    lo, hi, gain, dmax = act[0], act[1], act[2], act[3]
    target = np.empty(n)
    for j in range(n):
        target[j] = min(max(u_cmd[j], lo[j]), hi[j])
    if aligned:
        m = 0.5 * (target[U_TILT_FRONT] + target[U_TILT_REAR])
        target[U_TILT_FRONT] = m
        target[U_TILT_REAR] = m
    out = np.empty(n)
    for j in range(n):
        du = min(max((target[j] - u_act[j]) * gain[j], -dmax[j]), dmax[j])
        out[j] = min(max(u_act[j] + du, lo[j]), hi[j])
    return out


@_jit
def model_step(x, u_act, u_cmd, act, aligned, dt, st, prm, gp, rbp, pp, wind_n):
    """TiltwingModel.step (sec:fdm): actuators from u_act towards u_cmd, each thrust lowered to what
    its rotor can give at x (tiltwing_model.kernels.motors_power: speed and shaft power limits at
    the hub's axial inflow, air-relative), then RK4 of eq:sys6dof holding them and the wind wind_n
    (3, m/s, N).
    Returns (x_new (12, psi wrapped to [-pi, pi)), u_new (15), status, power_w, energy_j, capped):
    status 0 done, 1 u_cmd not finite (nothing done), 2 the new state is not finite (x_new, u_new
    are not to be used); power_w the electrical power at (x_new, u_new), W; energy_j the energy
    drawn over the step, J, by the trapezoidal rule dt (P(x, u_new) + P(x_new, u_new)) / 2 (the
    thrust is held over the step, the inflow changes with the state); capped the number of
    propellers whose thrust the rotor limits lowered."""
    for j in range(u_cmd.shape[0]):
        if not math.isfinite(u_cmd[j]):
            return x, u_act, 1, 0.0, 0.0, 0
    u_new = actuator_step(u_act, u_cmd, act, aligned)
    p0, capped = motors_power(x, u_new, st, prm, pp, True, wind_n)
    x_new = rk4_step(x, u_new, dt, st, prm, gp, rbp, wind_n)
    for j in range(12):
        if not math.isfinite(x_new[j]):
            return x_new, u_new, 2, 0.0, 0.0, capped
    x_new[5] = wrap_pi(x_new[5])
    p1, _ = motors_power(x_new, u_new, st, prm, pp, False, wind_n)
    return x_new, u_new, 0, p1, 0.5 * dt * (p0 + p1), capped


# ---- outputs (model.py) ----------------------------------------------------------------------------
@_jit
def outputs_vector(x, u_act, st, prm, gp, rbp, wind_n):
    """All numbers of AircraftOutputs at state x and actual actuators u_act in the air moving at
    wind_n (3, m/s, N), in one array (layout OUT_*): x, v^C (eq:vc, ground-relative), v^N, d v^B/dt
    (eq:sys6dof_v), n^B (eq:loadfactor, specific force), V_CAS, V_TAS, V_gnd, gamma, chi, alpha, beta,
    altitude, h_hat (lowest gear point's height), on_ground (1/0), u_act, wind_n. Air data (V_CAS,
    V_TAS, alpha, beta) are of the air-relative velocity (air_velocity_b); gamma and chi of the
    ground-relative v^N."""
    out = np.empty(N_OUT)
    R = rotation_nb(x[3], x[4], x[5])
    fx, fy, fz, mx, my, mz, on_ground = loads(x, u_act, R, st, prm, gp, wind_n)
    xd = rigid_body_derivative(rbp, x, fx, fy, fz, mx, my, mz, R)
    g = rbp[1]
    vx, vy, vz = x[6], x[7], x[8]
    v_n0 = R[0] * vx + R[1] * vy + R[2] * vz
    v_n1 = R[3] * vx + R[4] * vy + R[5] * vz
    v_n2 = R[6] * vx + R[7] * vy + R[8] * vz
    ux, uy, uz = air_velocity_b(x, R, wind_n)
    vt = math.sqrt(ux * ux + uy * uy + uz * uz)
    v_gnd = math.hypot(v_n0, v_n1)
    for j in range(12):
        out[j] = x[j]
    # v^C of eq:vc: body velocity rotated by roll and pitch (heading-aligned, z down)
    cf, sf, ct, sth = math.cos(x[3]), math.sin(x[3]), math.cos(x[4]), math.sin(x[4])
    out[12] = ct * vx + sf * sth * vy + cf * sth * vz
    out[13] = cf * vy - sf * vz
    out[14] = -sth * vx + sf * ct * vy + cf * ct * vz
    out[15], out[16], out[17] = v_n0, v_n1, v_n2
    # n^B of eq:loadfactor as tiltwing_common.load_factor.load_factor_b: the inertial derivative
    # d v^B/dt + omega^B x v^B less g^B = R_BN (0, 0, g), in g (the specific force, f^B / (m g))
    pb, qb, rb = x[9], x[10], x[11]
    wxv0, wxv1, wxv2 = qb * vz - rb * vy, rb * vx - pb * vz, pb * vy - qb * vx
    out[18], out[19], out[20] = xd[6], xd[7], xd[8]
    out[21] = (xd[6] + wxv0 - g * R[6]) / g
    out[22] = (xd[7] + wxv1 - g * R[7]) / g
    out[23] = (xd[8] + wxv2 - g * R[8]) / g
    out[24] = calibrated_airspeed(prm, vt, -x[2])
    out[25] = vt
    out[26] = v_gnd
    vg = math.sqrt(vx * vx + vy * vy + vz * vz)
    out[27] = math.atan2(-v_n2, v_gnd) if vg > 1e-6 else 0.0
    out[28] = math.atan2(v_n1, v_n0) if v_gnd > 1e-6 else x[5]
    out[29] = math.atan2(uz, ux) if vt > 1e-6 else 0.0
    out[30] = math.asin(max(-1.0, min(1.0, uy / vt))) if vt > 1e-6 else 0.0
    out[31] = -x[2]
    deepest = -math.inf
    for j in range(gp.shape[0]):  # ground.Gear.point_depths
        deepest = max(deepest, x[2] + R[6] * gp[j, 0] + R[7] * gp[j, 1] + R[8] * gp[j, 2])
    out[32] = max(0.0, -deepest)
    out[33] = 1.0 if on_ground else 0.0
    for j in range(u_act.shape[0]):
        out[34 + j] = u_act[j]
    out[49], out[50], out[51] = wind_n[0], wind_n[1], wind_n[2]
    return out


@_jit
def true_airspeed(x, wind_n):
    """|v^B - R_BN w^N|, m/s: the true airspeed at state x (12) in the air moving at wind_n (3, m/s, N)."""
    ux, uy, uz = air_velocity_b(x, rotation_nb(x[3], x[4], x[5]), wind_n)
    return math.sqrt(ux * ux + uy * uy + uz * uz)


# ---- sensors (sensors.py) ------------------------------------------------------------------------
# sensed outputs vector (sensors_step): r^N, attitude, v^B, omega^B, v^C, v^N, dv^B/dt, n^B, then
# the scalars below
SEN_R_N, SEN_EULER, SEN_V_B, SEN_OMEGA = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
SEN_V_C, SEN_V_N, SEN_V_B_DOT, SEN_N_B = slice(12, 15), slice(15, 18), slice(18, 21), slice(21, 24)
SEN_SCALARS = slice(24, 33)  # v_cas, v_tas, v_gnd, gamma, chi, alpha, beta, altitude, h_hat
N_SEN = 33
# the AircraftOutputs fields in the outputs vector (outputs_vector) and the sensed one
# (sensors_step): a slice for a vector field, an index for a scalar
OUT_FIELDS = {
    "r_n_m": slice(0, 3),
    "euler_rad": slice(3, 6),
    "v_b_mps": slice(6, 9),
    "omega_b_radps": slice(9, 12),
    "v_c_mps": OUT_V_C,
    "v_n_mps": OUT_V_N,
    "v_b_dot_mps2": OUT_V_B_DOT,
    "n_b": OUT_N_B,
    **{k: 24 + i for i, k in enumerate(("v_cas_mps", "v_tas_mps", "v_gnd_mps", "gamma_rad", "chi_rad"))},
    **{k: 29 + i for i, k in enumerate(("alpha_rad", "beta_rad", "altitude_m", "h_hat_m"))},
    "actuators": OUT_U,
    "wind_n_mps": OUT_WIND_N,
}
SEN_FIELDS = {k: v for k, v in OUT_FIELDS.items() if k not in ("actuators", "wind_n_mps")}
# sensor state integers (sensors_step's ist): [0] plant step k, then per channel c (N_CH of them)
# its delay in steps at 1 + c, its last sample instant at 1 + N_CH + c, its next noise index at
# 1 + 2 N_CH + c, its width (3 or 1) at 1 + 3 N_CH + c
N_CH = 6
J_NONE = -(2**62)  # the last sample instant before the first sample
# each channel's inputs in the outputs vector (OUT_*): omega^B, attitude, n^B, v^N, altitude
# (its one value), air data (V_TAS, alpha, beta)
SEN_IN = np.array([[9, 10, 11], [3, 4, 5], [21, 22, 23], [15, 16, 17], [31, 31, 31], [25, 29, 30]], dtype=np.int64)


@_jit
def sensors_step(buf, held, noise, sb, rate, ist, g, t, o):
    """One plant step of the sensor stage (sensors.py module docstring), in place on its state,
    and the sensed outputs (N_SEN, layout SEN_*) at time t (s) for the true outputs o (layout
    OUT_* of outputs_vector; the fields read: r^N, attitude, v^N, n^B, omega^B, V_CAS, V_TAS,
    alpha, beta, altitude, h_hat). Channels c = 0..5 in the order of sensors.CHANNELS: rates
    omega (3), attitude (3), load factor n^B (3), velocity v^N (3), altitude (1), air data (3:
    airspeed, alpha, beta), their inputs at SEN_IN[c]. Per channel: buf[c] its ring buffer of
    delay + 1 rows, held[c] its hold register, noise[c] its block of standard normal draws (in
    the order of its Generator), sb[c] = (sigma (3), bias (3)) in SI, rate[c] its sample rate
    (Hz, 0: every step); r^N x, y pass through; g in m/s^2. Returns (sensed, refill): refill has
    bit c set when channel c used the last draw of its block (sensors.py draws the next block)."""
    k = ist[0]
    refill = 0
    for c in range(N_CH):
        n = ist[1 + 3 * N_CH + c]
        d = ist[1 + c]
        m = d + 1
        if k == 0:  # before the first delay: the value at the start
            for r in range(m):
                for i in range(n):
                    buf[c, r, i] = o[SEN_IN[c, i]]
        else:
            for i in range(n):
                buf[c, k % m, i] = o[SEN_IN[c, i]]
        row = (k - d) % m if k >= d else 0
        # sample instants j / rate; 1e-9 keeps an instant that falls on a step on that step
        j = k + 1 if rate[c] <= 0.0 else math.floor(t * rate[c] + 1e-9)
        if j != ist[1 + N_CH + c]:
            ist[1 + N_CH + c] = j
            q = ist[1 + 2 * N_CH + c]
            for i in range(n):
                held[c, i] = buf[c, row, i] + sb[c, 3 + i] + sb[c, i] * noise[c, q + i]
            q += n
            ist[1 + 2 * N_CH + c] = q
            if q + n > noise.shape[1]:
                refill |= 1 << c
    ist[0] = k + 1
    out = np.empty(N_SEN)
    phi, th, psi = held[1, 0], held[1, 1], wrap_pi(held[1, 2])
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
    vn0, vn1, vn2 = held[3, 0], held[3, 1], held[3, 2]
    # v^B = R_NB^T v^N with R_NB = R_z(psi) R_y(theta) R_x(phi)
    vb0 = ct * cp * vn0 + ct * sp * vn1 - st * vn2
    vb1 = (sf * st * cp - cf * sp) * vn0 + (sf * st * sp + cf * cp) * vn1 + sf * ct * vn2
    vb2 = (cf * st * cp + sf * sp) * vn0 + (cf * st * sp - sf * cp) * vn1 + cf * ct * vn2
    alt = held[4, 0]
    out[0], out[1], out[2] = o[0], o[1], -alt
    out[3], out[4], out[5] = phi, th, psi
    out[6], out[7], out[8] = vb0, vb1, vb2
    p_, q_, r_ = held[0, 0], held[0, 1], held[0, 2]
    out[9], out[10], out[11] = p_, q_, r_
    out[12], out[13], out[14] = cp * vn0 + sp * vn1, -sp * vn0 + cp * vn1, vn2  # R_z(psi)^T v^N, eq:vc
    out[15], out[16], out[17] = vn0, vn1, vn2
    # eq:loadfactor solved for dv^B/dt: g n^B - omega^B x v^B + g^B
    nb0, nb1, nb2 = held[2, 0], held[2, 1], held[2, 2]
    out[18] = g * (nb0 - st) - (q_ * vb2 - r_ * vb1)
    out[19] = g * (nb1 + sf * ct) - (r_ * vb0 - p_ * vb2)
    out[20] = g * (nb2 + cf * ct) - (p_ * vb1 - q_ * vb0)
    out[21], out[22], out[23] = nb0, nb1, nb2
    air0 = held[5, 0]
    out[24] = max(0.0, o[24] + (air0 - o[25]))
    out[25] = max(0.0, air0)
    # ground speed, gamma and chi: the caller's (sensors.py, math.hypot of the interpreter, whose
    # last bit can differ from the compiled one); here |v^N| for its gamma condition
    out[26] = math.sqrt(vn0 * vn0 + vn1 * vn1 + vn2 * vn2)
    out[27] = 0.0
    out[28] = 0.0
    out[29], out[30] = held[5, 1], held[5, 2]
    out[31] = alt
    out[32] = max(0.0, o[32] + alt - o[31])
    return out, refill


# ---- air in motion (environment.py) ---------------------------------------------------------------
# environment parameters (wind_sample's ep): steady wind in N (3), gust amplitude in N (3), gust
# start and duration (s), gust on (1/0), turbulence on (1/0), lowest airspeed of the time scale,
# sigma_w at low altitude (0.1 W_20, m/s), then the high-altitude table (EP_HIGH_N altitudes, ft,
# and as many sigma, ft/s)
EP_HIGH_N = 12
EP_HIGH = 12
N_EP = EP_HIGH + 2 * EP_HIGH_N
_FT_M = 0.3048
_SQ3 = math.sqrt(3.0)


@_jit
def _dryden_low(h_ft, sw):
    """environment._low: (sigma_u, sigma_v, sigma_w, L_u, L_v, L_w) at h_ft <= 1000 ft."""
    k = 0.177 + 0.000823 * h_ft
    su = sw / k**0.4
    lu = h_ft / k**1.2 * _FT_M
    return su, su, sw, lu, lu, h_ft * _FT_M


@_jit
def _dryden_high(h_ft, ep):
    """environment._high at h_ft >= 2000 ft."""
    s = np.interp(h_ft, ep[EP_HIGH : EP_HIGH + EP_HIGH_N], ep[EP_HIGH + EP_HIGH_N : EP_HIGH + 2 * EP_HIGH_N]) * _FT_M
    L = 1750.0 * _FT_M
    return s, s, s, L, L, L


@_jit
def dryden_scales(altitude_m, ep):
    """environment.dryden_scales for the intensity whose sigma_w (low) and table are in ep."""
    h = max(altitude_m / _FT_M, 10.0)
    if h <= 1000.0:
        return _dryden_low(h, ep[11])
    if h >= 2000.0:
        return _dryden_high(h, ep)
    lo, hi = _dryden_low(1000.0, ep[11]), _dryden_high(2000.0, ep)
    f = (h - 1000.0) / (2000.0 - 1000.0)
    return (
        lo[0] + f * (hi[0] - lo[0]),
        lo[1] + f * (hi[1] - lo[1]),
        lo[2] + f * (hi[2] - lo[2]),
        lo[3] + f * (hi[3] - lo[3]),
        lo[4] + f * (hi[4] - lo[4]),
        lo[5] + f * (hi[5] - lo[5]),
    )


@_jit
def second_order_step(x):
    """environment.second_order_step: (Phi_11, Phi_21, Phi_22, l_11, l_21, l_22) for x = lam dt."""
    a = math.exp(-x)
    e = a * a
    one_e = -math.expm1(-2.0 * x)
    q11 = 0.5 * one_e
    q12 = 0.25 * one_e - 0.5 * e * x
    q22 = 0.25 * one_e - e * (0.5 * x * x + 0.5 * x)
    l11 = math.sqrt(q11)
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    return a, a * x, a, l11, l21, l22


@_jit
def _second(z, s, x, n1, n2):
    """Dryden._second in place on z[s], z[s + 1]."""
    f11, f21, f22, l11, l21, l22 = second_order_step(x)
    z0, z1 = z[s], z[s + 1]
    z[s] = f11 * z0 + l11 * n1
    z[s + 1] = f21 * z0 + f22 * z1 + l21 * n1 + l22 * n2


@_jit
def dryden_sample(z, noise, k, dt, altitude_m, airspeed_mps, ep):
    """environment.Dryden.sample: advance the filter states z = (z_u, z_v (2), z_w (2)) in place
    over dt (none for dt <= 0) with the next 5 draws noise[k:k + 5], and return (u_g, v_g, w_g),
    m/s. The caller makes sure the block holds them."""
    su, sv, sw, lu, lv, lw = dryden_scales(altitude_m, ep)
    if dt > 0.0:
        v = max(airspeed_mps, ep[10])
        xu = v * dt / lu
        z[0] = math.exp(-xu) * z[0] + math.sqrt(-math.expm1(-2.0 * xu)) * noise[k]
        _second(z, 1, v * dt / lv, noise[k + 1], noise[k + 2])
        _second(z, 3, v * dt / lw, noise[k + 3], noise[k + 4])
    c0, c1 = _SQ3, 1.0 - _SQ3
    return su * z[0], sv * (c0 * z[1] + c1 * z[2]), sw * (c0 * z[3] + c1 * z[4])


@_jit
def wind_sample(t, dt, altitude_m, airspeed_mps, psi, ep, z, noise, k):
    """environment.Environment.sample: the velocity of the air in N (3, new array), m/s, from
    the steady wind, the 1-cosine gust and the turbulence (advanced in place, draws from
    noise[k:k + 5] when dt > 0)."""
    w = np.empty(3)
    w[0], w[1], w[2] = ep[0], ep[1], ep[2]
    if ep[8] != 0.0:
        tau = t - ep[6]
        g = 0.0 if tau <= 0.0 or tau >= ep[7] else 0.5 * (1.0 - math.cos(2.0 * math.pi * tau / ep[7]))
        for i in range(3):
            w[i] = w[i] + g * ep[3 + i]
    if ep[9] != 0.0:
        ug, vg, wg = dryden_sample(z, noise, k, dt, altitude_m, airspeed_mps, ep)
        c, s = math.cos(psi), math.sin(psi)
        w[0] += c * ug - s * vg
        w[1] += s * ug + c * vg
        w[2] += wg
    return w


@_jit
def wind_at_state(t, dt, x, wind_prev, ep, z, noise, k):
    """wind_sample at the altitude, true airspeed (in the air wind_prev) and heading of state x."""
    return wind_sample(t, dt, -x[2], true_airspeed(x, wind_prev), x[5], ep, z, noise, k)


@_jit
def model_step_outputs(
    x, u_act, u_cmd, act, aligned, dt, st, prm, gp, rbp, pp, wind_n, t_new, wind_on, ep, z, noise, k
):
    """model_step, then (wind_on) the air for the step after it (wind_at_state at t_new, dt
    after the last sample: the turbulence advanced in place, draws noise[k:k + 5]) and the
    outputs_vector of the new state in that air: TiltwingModel.step and outputs in one call.
    Returns model_step's six values, the new wind (wind_n itself without wind_on) and the
    outputs vector (empty where the status is not 0)."""
    x_new, u_new, status, p1, e, capped = model_step(x, u_act, u_cmd, act, aligned, dt, st, prm, gp, rbp, pp, wind_n)
    if status != 0:
        return x_new, u_new, status, p1, e, capped, wind_n, np.empty(0)
    w = wind_at_state(t_new, dt, x_new, wind_n, ep, z, noise, k) if wind_on else wind_n
    return x_new, u_new, status, p1, e, capped, w, outputs_vector(x_new, u_new, st, prm, gp, rbp, w)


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
    the Python wrappers call (the model's first), on a tiny input with the argument types they
    pass. Once per process."""
    global _warm
    if _warm:
        return
    MK.warm_up()
    st = np.zeros((8, MK.N_ST))
    st[:, MK.ST_SPIN] = 1.0
    st[4:, MK.ST_WING] = 1.0
    st[:, MK.ST_ELEVON] = [0, 0, 1, 1, 2, 2, 3, 3]
    prm = np.full(N_PRM, 0.5)
    prm[MK.ISA_T0] = 2.0  # a temperature above the lapse over 1 m
    gp, rbp, act = np.ones((4, 3)), np.ones(20), np.ones((4, N_U))
    x, u_act = np.zeros(12), np.zeros(N_U)
    x[6] = 1.0
    R = rotation_nb(0.0, 0.0, 0.0)
    f = 1.0
    wrap_pi(f)
    all_finite(u_act)
    rigid_body_derivative(rbp, x, f, f, f, f, f, f, R)
    derivative(x, u_act, st, prm, gp, rbp)
    actuator_step(u_act, u_act, act, False)
    w = np.zeros(3)
    pp = np.full(N_PP, 0.5)
    model_step(x, u_act, u_act, act, False, 0.01, st, prm, gp, rbp, pp, w)
    outputs_vector(x, u_act, st, prm, gp, rbp, w)
    true_airspeed(x, w)
    ep, z, noise = np.zeros(N_EP), np.zeros(5), np.zeros(10)
    ep[EP_HIGH : EP_HIGH + EP_HIGH_N] = np.arange(EP_HIGH_N)
    wind_at_state(0.0, 0.01, x, w, ep, z, noise, 0)
    wind_sample(0.0, 0.01, 1.0, 1.0, 0.0, ep, z, noise, 0)
    for on in (False, True):
        model_step_outputs(x, u_act, u_act, act, False, 0.01, st, prm, gp, rbp, pp, w, 0.01, on, ep, z, noise, 0)
    dryden_sample(z, noise, 0, 0.01, 1.0, 1.0, ep)
    buf, held, sb = np.zeros((N_CH, 1, 3)), np.zeros((N_CH, 3)), np.zeros((N_CH, 6))
    ist = np.zeros(1 + 4 * N_CH, dtype=np.int64)
    ist[1 + 3 * N_CH :] = 3
    sensors_step(buf, held, np.zeros((N_CH, 3)), sb, np.zeros(N_CH), ist, 9.8, 0.0, np.zeros(N_OUT))
    _warm = True


# the compiled kernels by name, the model's ones this file calls included (none under
# NUMBA_DISABLE_JIT=1, where they are plain functions)
_KERNELS = [name for name, obj in list(globals().items()) if hasattr(obj, "py_func")]


@contextlib.contextmanager
def pure_python():
    """Within the block every kernel of this module and of tiltwing_model.kernels runs as its plain
    Python (.py_func), the kernels they call included: the reference the compiled code is tested
    and benchmarked against. Compiles (warm_up) first; not for concurrent use from several threads."""
    warm_up()
    g = globals()
    saved = {name: g[name] for name in _KERNELS}
    with MK.pure_python():
        try:
            for name, disp in saved.items():
                g[name] = disp.py_func
            yield
        finally:
            g.update(saved)
