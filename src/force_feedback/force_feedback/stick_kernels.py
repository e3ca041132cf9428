"""Compiled (numba) step of the virtual stick's three axes (virtual_stick.py, Force-Feedback
subsection of sec:pilotcontrol).

Per axis: the spring stiffness k(R) = k_max (r_0 + (1 - r_0) R) and damping c = 2 zeta sqrt(k m),
the hand's grip (MODE_POSITION) or force (MODE_FORCE), the exact zero-order-hold propagation of
m delta'' + c delta' + k delta = u over dt (propagate), the inelastic hard stops at +-1 and the
felt force (N). Per step these are some ninety scalar operations, which the interpreter spends
most of its time dispatching; VirtualStick.step calls ``stick_axes`` once for all three axes.
``cue_xy`` is cue_laws.cue (lateral and longitudinal laws, NaN handling, clipping) on the
CueParams values, for ActiveStick.step; cue_laws stays the documented law.

All in one file for numba's cache (cache=True, __pycache__ next to this file). NUMBA_DISABLE_JIT=1
runs it as plain Python; ``stick_axes.py_func`` and ``propagate.py_func`` are the interpreted code
the tests compare against.
"""

from __future__ import annotations

import math

import numba

_jit = numba.njit(cache=True)


@_jit
def _cs(w2: float, t: float) -> tuple[float, float]:
    """(C, S) with C = cos(sqrt(w2) t), S = sin(sqrt(w2) t)/sqrt(w2), continued to w2 <= 0."""
    if w2 * t * t > 1e-8:
        w = math.sqrt(w2)
        return math.cos(w * t), math.sin(w * t) / w
    if w2 * t * t < -1e-8:
        w = math.sqrt(-w2)
        return math.cosh(w * t), math.sinh(w * t) / w
    # t**3.0, a float exponent: the platform's pow as in the interpreter (an integer power compiles
    # to multiplications, which differ from pow in the last bit)
    return 1.0 - 0.5 * w2 * t * t, t - w2 * t**3.0 / 6.0


@_jit
def propagate(x: float, v: float, m: float, c: float, k: float, u: float, dt: float) -> tuple[float, float]:
    """Exact solution after dt of m x'' + c x' + k x = u (u constant) from (x, v); k > 0, m > 0."""
    x_eq = u / k
    e = x - x_eq
    sigma = 0.5 * c / m
    wn2 = k / m
    cc, ss = _cs(wn2 - sigma * sigma, dt)
    decay = math.exp(-sigma * dt)
    e1 = decay * (e * cc + (v + sigma * e) * ss)
    v1 = decay * (v * cc - (sigma * v + wn2 * e) * ss)
    return x_eq + e1, v1


@_jit
def stiffness_law(resistance: float, k_max: float, base: float) -> float:
    """k(R) = k_max (r_0 + (1 - r_0) R), N per full deflection; R clipped to [0, 1], NaN counts as 1."""
    r = min(1.0, max(0.0, resistance)) if math.isfinite(resistance) else 1.0
    return k_max * (base + (1.0 - base) * r)


@_jit
def _axis(x, v, d0, resistance, hand_on, held, h, dt, m, k_max, base, zeta, k_g, c_g):
    """One axis: (deflection, rate, felt force) after dt; ``h`` is the held position (held) or
    the hand force in N (hand on, MODE_FORCE)."""
    d0 = d0 if math.isfinite(d0) else 0.0
    d0 = max(-1.0, min(1.0, d0))
    k = stiffness_law(resistance, k_max, base)
    c = 2.0 * zeta * math.sqrt(k * m)
    kk, cc, u = k, c, k * d0
    p = 0.0
    if held:
        p = max(-1.0, min(1.0, h))
        kk, cc, u = k + k_g, c + c_g, u + k_g * p
    elif hand_on:
        u += h
    x, v = propagate(x, v, m, cc, kk, u, dt)
    if abs(x) >= 1.0:
        x = math.copysign(1.0, x)
        if v * x > 0.0:
            v = 0.0
    if held:
        f = k_g * (p - x) - c_g * v
    elif hand_on:
        f = h
    else:
        f = 0.0
    return x, v, f


@numba.njit(
    "UniTuple(f8, 9)(f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, b1, b1, b1, b1, f8, f8, f8,"
    " f8, f8, f8, f8, f8, f8, f8)",
    cache=True,
)
def stick_axes(
    x0,
    x1,
    x2,
    v0,
    v1,
    v2,
    d00,
    d01,
    d02,
    r0,
    r1,
    r2,
    hand_on,
    held0,
    held1,
    held2,
    h0,
    h1,
    h2,
    dt,
    m,
    k_max,
    base,
    zeta,
    k_g,
    c_g,
):  # noqa: E501
    """All three axes: (x0, x1, x2, v0, v1, v2, f0, f1, f2), deflections, rates (1/s) and felt
    forces (N) after dt (s), from the deflections x, rates v, the cue's zero points d0 and
    resistances r, the hand (on, held per axis, h = held position or force) and the stick's
    mass m, stiffness k_max, base resistance, damping ratio zeta and grip k_g, c_g."""
    a0, b0, f0 = _axis(x0, v0, d00, r0, hand_on, held0, h0, dt, m, k_max, base, zeta, k_g, c_g)
    a1, b1, f1 = _axis(x1, v1, d01, r1, hand_on, held1, h1, dt, m, k_max, base, zeta, k_g, c_g)
    a2, b2, f2 = _axis(x2, v2, d02, r2, hand_on, held2, h2, dt, m, k_max, base, zeta, k_g, c_g)
    return a0, a1, a2, b0, b1, b2, f0, f1, f2


@_jit
def _clip(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


@numba.njit("UniTuple(f8, 4)(f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8, f8)", cache=True)
def cue_xy(v, phi, vdot, v_ht, v_tc, dv, cap, phi_lim, phi_max, base, deadband, lat_sign):
    """(delta_0,x, delta_0,y, R_x, R_y) of cue_laws.cue from v^C_x (m/s), phi (rad) and the
    commanded forward acceleration (m/s^2), with the CueParams fields in their order (``base``,
    the base resistance, is not used here); the yaw axis has neither zero point nor resistance."""
    if math.isnan(v):
        v = -math.inf  # outside every band: no longitudinal or lateral zero-point shift
    if math.isnan(phi):
        d0y, ry = 0.0, 1.0
    else:  # cue_laws.lateral_cue
        a = abs(phi)
        if v > v_ht and a > phi_lim:
            d0 = lat_sign * math.copysign(1.0, phi) * (a - phi_lim) / (phi_max - phi_lim)
        else:
            d0 = 0.0
        r = a / phi_lim if a <= phi_lim else 1.0
        d0y, ry = _clip(d0, -1.0, 1.0), _clip(r, 0.0, 1.0)
    # cue_laws.longitudinal_cue
    lo, hi = v_ht, v_tc
    lo0, hi0 = lo - cap, hi + cap
    if lo0 <= v < lo0 + dv:
        shape = (v - lo0) / dv
    elif lo0 + dv <= v <= hi0 - dv:
        shape = 1.0
    elif hi0 - dv < v <= hi0:
        shape = (hi0 - v) / dv
    else:
        shape = 0.0
    s = 0.0 if not abs(vdot) > deadband else 1.0 if vdot > 0 else -1.0  # sign_with_deadband
    d0 = s * shape
    if lo - dv <= v < lo:
        r = 1.0 + (v - lo) / dv
    elif hi - dv <= v < hi:
        r = (hi - v) / dv
    elif lo <= v < hi - dv:
        r = 1.0
    else:
        r = 0.0
    return _clip(d0, -1.0, 1.0), d0y, _clip(r, 0.0, 1.0), ry


def warm_up() -> None:
    """Load the compiled kernels from the cache (or compile them: first run, a few s) with the
    argument types VirtualStick passes; stick_axes and cue_xy are compiled for their one signature
    at import."""
    propagate(0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.01)
    stiffness_law(0.0, 1.0, 0.25)
    stick_axes(*([0.0] * 12), True, True, False, False, 0.0, 0.0, 0.0, 0.01, 0.2, 40.0, 0.25, 0.7, 2000.0, 1.0)
