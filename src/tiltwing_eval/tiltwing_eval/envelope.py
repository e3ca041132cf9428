"""Envelope of tab:Vars and sec:config checked on a flown trajectory (in-process runner format).

The trajectory is the dict of tiltwing_tools.sim_chain ('t', 'y.<AircraftOutputs field>', 'u_cmd',
'cmd.<FilterOutput field>', ...). Every bound below names its source:

* tab:Vars, state variables, bounds: |phi| <= 45 deg, |theta| <= 15 deg, |omega^B_x| <= 30 deg/s,
  |omega^B_y| <= 15 deg/s, |omega^B_z| <= 15 deg/s, tilt 0..90 deg;
* tab:Vars, state variables, rate constraints (RC): |phi_dot| <= 30 deg/s, |theta_dot| <= 5 deg/s,
  |psi_dot| <= 15 deg/s, |d r^E_z/dt| <= 10 m/s, |d delta_w/dt| <= 30 deg/s;
* sec:config phase boundaries: V_min = -5 m/s <= v^C_x <= V_max = 70 m/s;
* landing gear: ground contact no faster than 2 m/s vertical.

Euler rates come from omega^B through the kinematics of eq:sys6dof (tiltwing_common.frames). ``specific_force_g`` is the
load factor n^B of eq:loadfactor (tiltwing_common.load_factor.load_factor_b, the one definition
the fdm's n_b follows too): (d v^B/dt + omega^B x v^B - g^B) / g, what an accelerometer at the
centre of gravity measures, with n^B_y = 0 in a coordinated turn. A bound is violated when a
value exceeds it by more than REL_TOL = 1e-9 of the bound (round-off at the bound is not a
violation). Pure numpy, SI units, radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tiltwing_common.frames import euler_rates_stack
from tiltwing_common.load_factor import load_factor_b

D2R = math.pi / 180.0


@dataclass(frozen=True)
class Envelope:
    """Bounds (SI units, radians) of the module docstring; the defaults are the paper's numbers."""

    phi_max_rad: float = 45 * D2R  # tab:Vars phi
    theta_max_rad: float = 15 * D2R  # tab:Vars theta
    omega_max_radps: tuple = (30 * D2R, 15 * D2R, 15 * D2R)  # tab:Vars omega^B_x,y,z
    euler_rate_max_radps: tuple = (30 * D2R, 5 * D2R, 15 * D2R)  # tab:Vars RC of phi, theta, psi
    v_down_max_mps: float = 10.0  # tab:Vars RC of r^E_z
    tilt_lo_rad: float = 0.0  # tab:Vars delta_w
    tilt_hi_rad: float = 90 * D2R
    tilt_rate_max_radps: float = 30 * D2R  # tab:Vars RC of delta_w
    v_min_mps: float = -5.0  # sec:config V_min
    v_max_mps: float = 70.0  # sec:config V_max
    touchdown_v_down_max_mps: float = 2.0  # landing gear: no ground contact faster than 2 m/s


PAPER_ENVELOPE = Envelope()
# a value counts as violating its bound when it exceeds it by more than this fraction of the bound:
# values computed at the bound (a tilt moving at exactly its 30 deg/s rate limit, from the
# difference of two logged angles) differ from it by round-off only
REL_TOL = 1e-9

# names of the checks of check_envelope (each violation text starts with one of them)
CHECK_NAMES = (
    "non-finite",
    "|phi|",
    "|theta|",
    "|omega_x|",
    "|omega_y|",
    "|omega_z|",
    "|phi_dot|",
    "|theta_dot|",
    "|psi_dot|",
    "|v_down|",
    "|tilt_rate|",
    "v_c_x above V_max",
    "v_c_x below V_min",
    "tilt above 90 deg",
    "tilt below 0 deg",
    "ground contact",
)


def specific_force_g(traj: dict) -> np.ndarray:
    """n^B of eq:loadfactor (specific force at the centre of gravity) in B, in g (N x 3), from the
    logged d v^B/dt, omega^B, v^B and Euler angles: (dv^B/dt + omega x v^B - g^B)/g."""
    return load_factor_b(traj["y.v_b_dot_mps2"], traj["y.omega_b_radps"], traj["y.v_b_mps"], traj["y.euler_rad"])


@dataclass
class EnvelopeReport:
    """Extremes over a trajectory (SI, radians) and the list of violated bounds (texts)."""

    max_abs: dict = field(default_factory=dict)
    used: dict = field(default_factory=dict)  # max_abs / bound of each positive bound (1 = at it)
    violations: list = field(default_factory=list)
    touchdowns: list = field(default_factory=list)  # (t_s, v_down_mps) at each ground contact

    @property
    def ok(self) -> bool:
        return not self.violations


def _touchdowns(traj: dict) -> list:
    on = np.asarray(traj["y.on_ground"], bool)
    t, vz = traj["t"], traj["y.v_n_mps"][:, 2]
    k = np.nonzero(on[1:] & ~on[:-1])[0] + 1  # first sample on the ground after air
    return [(float(t[i]), float(vz[i - 1])) for i in k]


def check_envelope(traj: dict, env: Envelope = PAPER_ENVELOPE, t_from_s: float | None = None) -> EnvelopeReport:
    """Extremes of attitude, rates, speed, tilt and touchdown speed against ``env``.

    Non-finite values anywhere in the logged states and commands are a violation of their own.
    ``t_from_s`` restricts the check to samples at or after that time."""
    rep = EnvelopeReport()
    t = np.asarray(traj["t"], float)
    sel = np.ones(t.size, bool) if t_from_s is None else t >= t_from_s - 1e-9
    for key in (
        "y.euler_rad",
        "y.omega_b_radps",
        "y.v_c_mps",
        "y.v_n_mps",
        "y.v_b_dot_mps2",
        "u_cmd",
        "y.actuators",
        "cmd.v_c_d_mps",
        "cmd.euler_d_rad",
    ):
        if key in traj and not np.all(np.isfinite(np.asarray(traj[key], float)[sel])):
            rep.violations.append(f"non-finite value in {key}")
    if rep.violations:
        return rep
    e, w = traj["y.euler_rad"][sel], traj["y.omega_b_radps"][sel]
    ed = euler_rates_stack(e, w)
    tilt = traj["y.actuators"][sel][:, 8:10]
    # rates between samples apart in time: a bag holds repeats of state 0 (lockstep rule 6), and
    # 0/0 gave NaN rates, which no bound catches
    dt = np.diff(t[sel])
    apart = dt > 0.0
    tilt_rate = np.abs(np.diff(tilt, axis=0))[apart] / dt[apart, None]
    v_x, v_down = traj["y.v_c_mps"][sel][:, 0], traj["y.v_n_mps"][sel][:, 2]
    checks = [
        ("|phi|", np.abs(e[:, 0]), env.phi_max_rad, "rad"),
        ("|theta|", np.abs(e[:, 1]), env.theta_max_rad, "rad"),
        ("|omega_x|", np.abs(w[:, 0]), env.omega_max_radps[0], "rad/s"),
        ("|omega_y|", np.abs(w[:, 1]), env.omega_max_radps[1], "rad/s"),
        ("|omega_z|", np.abs(w[:, 2]), env.omega_max_radps[2], "rad/s"),
        ("|phi_dot|", np.abs(ed[:, 0]), env.euler_rate_max_radps[0], "rad/s"),
        ("|theta_dot|", np.abs(ed[:, 1]), env.euler_rate_max_radps[1], "rad/s"),
        ("|psi_dot|", np.abs(ed[:, 2]), env.euler_rate_max_radps[2], "rad/s"),
        ("|v_down|", np.abs(v_down), env.v_down_max_mps, "m/s"),
        ("|tilt_rate|", tilt_rate.ravel(), env.tilt_rate_max_radps, "rad/s"),
        ("v_c_x above V_max", v_x, env.v_max_mps, "m/s"),
        ("v_c_x below V_min", -v_x, -env.v_min_mps, "m/s"),
        ("tilt above 90 deg", tilt.ravel(), env.tilt_hi_rad + 1e-9, "rad"),
        ("tilt below 0 deg", -tilt.ravel(), -env.tilt_lo_rad + 1e-9, "rad"),
    ]
    ts = t[sel]
    for name, values, bound, unit in checks:
        if values.size == 0:
            continue
        i = int(np.argmax(values))
        rep.max_abs[name] = float(values[i])
        if bound > 1e-6:
            rep.used[name] = float(values[i]) / bound
        if values[i] > bound + REL_TOL * abs(bound):
            rep.violations.append(
                f"{name} = {values[i]:.4g} {unit} > {bound:.4g} {unit} at t = {ts[min(i, ts.size - 1)]:.2f} s"
            )
    sub = {k: (v[sel] if isinstance(v, np.ndarray) and v.shape[:1] == t.shape else v) for k, v in traj.items()}
    rep.touchdowns = _touchdowns(sub)
    for t_td, vz in rep.touchdowns:
        if vz > env.touchdown_v_down_max_mps:
            rep.violations.append(
                f"ground contact at t = {t_td:.2f} s with {vz:.3g} m/s down > {env.touchdown_v_down_max_mps} m/s"
            )
    return rep


def actuator_command_violations(
    traj: dict, lo: np.ndarray, hi: np.ndarray, rate: np.ndarray, rel_tol: float = 1e-6
) -> list:
    """Texts for every actuator whose commanded u (traj 'u_cmd', 15 per row) leaves [lo, hi] or
    moves faster than ``rate`` (per s) between two steps; tolerance rel_tol of each range."""
    u = np.asarray(traj["u_cmd"], float)
    t = np.asarray(traj["t"], float)
    if not np.all(np.isfinite(u)):
        return ["non-finite actuator command"]
    tol = rel_tol * (hi - lo)
    out = []
    below, above = (lo - tol) - u, u - (hi + tol)
    for name, excess in (("below lower limit", below), ("above upper limit", above)):
        if np.any(excess > 0.0):
            k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
            out.append(f"u[{j}] {name} by {excess[k, j]:.3g} at t = {t[k]:.2f} s")
    if u.shape[0] > 1:
        dt = np.diff(t)[:, None]
        excess = np.abs(np.diff(u, axis=0)) - (rate[None, :] * dt + tol[None, :])
        if np.any(excess > 0.0):
            k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
            out.append(f"u[{j}] step faster than its rate limit by {excess[k, j]:.3g} at t = {t[k + 1]:.2f} s")
    return out
