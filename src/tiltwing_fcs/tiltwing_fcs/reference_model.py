"""Reference models of the inner loop (sec:refmodel, fig:referencemodel): limited second order.

Each channel imposes eq:pt2_filter, H_ref(s) = omega_0^2 / (s^2 + 2 zeta omega_0 s + omega_0^2),
in the limited form of fig:referencemodel (after Milz2022):

    sigma_dot_c   = clip(omega_0 / (2 zeta) (sigma_d - sigma_ref) + sigma_dot_d, rate_lo, rate_hi)
    sigma_ddot_c  = clip(2 zeta omega_0 (sigma_dot_c - sigma_dot_ref), acc_lo, acc_hi)
    sigma_ddot_ref = sigma_ddot_c - sigma_hdg                      (pseudo-control hedging, PCH)

(for channels whose pseudo-control is the rate, the velocities, the hedge acts on sigma_dot instead:
sigma moves at sigma_dot - sigma_hdg).

Unlimited and without feed-forward sigma_dot_d, the two loops multiply out to exactly eq:pt2_filter.
The desired value is clipped to [lo, hi] first (envelope bounds of tab:Vars). The hedge sigma_hdg is
the part of the commanded acceleration the aircraft could not deliver in the last step (Johnson2000):
subtracting it slows the reference down to what the plant can follow. The rate limit is then
enforced exactly on sigma_dot_ref by limiting the step acceleration.

Discretisation (step dt, acceleration held over the step): sigma_dot_{k+1} = sigma_dot_k + a_k dt,
sigma_{k+1} = sigma_k + (sigma_dot_k + sigma_dot_{k+1}) dt / 2, so the outputs are mutually
consistent: the central difference of sigma_ref is the mean of the neighbouring sigma_dot_ref.

Turn coordination (sec:refmodel): d/dt psi_coord = g tan(phi_ref) / v^C_x,ref, faded in between
coord_v_min and coord_v_full (no coordinated turn in hover, where roll means sideward motion) and
divided by max(v^C_x,ref, coord_v_min), so it stays bounded at low speed.

All channels are vectors (numpy arrays of equal length); SI units and radians.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G_MPS2 = 9.81   # g of the paper (tab:nomenclature), the same 1 g as the fdm and AircraftState.n_b


@dataclass
class RefOutput:
    """sigma_ref, its first and second derivative (per channel) at the current step."""

    sigma: np.ndarray
    sigma_dot: np.ndarray
    sigma_ddot: np.ndarray


class LimitedSecondOrder:
    """Vector of limited second-order reference models eq:pt2_filter (see module docstring).

    omega_rad_s, zeta: natural frequency (rad/s) and damping per channel; lo/hi: value bounds;
    rate_lo/rate_hi: bounds on sigma_dot; acc_lo/acc_hi: bounds on sigma_ddot (before hedging).
    """

    def __init__(self, omega_rad_s, zeta, dt_s: float, lo, hi, rate_lo, rate_hi, acc_lo, acc_hi):
        if not dt_s > 0.0:
            raise ValueError(f"reference model step dt_s must be > 0, got {dt_s}")
        self.omega = np.asarray(omega_rad_s, float)
        self.zeta = np.asarray(zeta, float)
        if np.any(self.omega <= 0.0) or np.any(self.zeta <= 0.0):
            raise ValueError("reference model omega_0 and zeta must be > 0")
        self.dt = float(dt_s)
        n = self.omega.size
        self.lo, self.hi, self.rate_lo, self.rate_hi, self.acc_lo, self.acc_hi = (
            np.broadcast_to(np.asarray(b, float), (n,)).copy()
            for b in (lo, hi, rate_lo, rate_hi, acc_lo, acc_hi))
        for a, b, what in ((self.lo, self.hi, "value"), (self.rate_lo, self.rate_hi, "rate"),
                           (self.acc_lo, self.acc_hi, "acceleration")):
            if np.any(a > b):
                raise ValueError(f"reference model {what} bounds: lower above upper")
        self._k_rate = self.omega / (2.0 * self.zeta)
        self._k_acc = 2.0 * self.zeta * self.omega
        self.sigma = np.zeros(n)
        self.sigma_dot = np.zeros(n)

    def reset(self, sigma, sigma_dot=None) -> None:
        """Start at sigma (clipped to the value bounds) with rate sigma_dot (default 0, clipped)."""
        self.sigma = np.clip(np.asarray(sigma, float), self.lo, self.hi).copy()
        sd = np.zeros_like(self.sigma) if sigma_dot is None else np.asarray(sigma_dot, float)
        self.sigma_dot = np.clip(sd, self.rate_lo, self.rate_hi).copy()

    def step(self, sigma_d, sigma_dot_d=0.0, hedge=0.0, hedge_rate=0.0) -> RefOutput:
        """Outputs at the current step for desired sigma_d (with feed-forward sigma_dot_d) and the
        hedge sigma_hdg; then advances the state by dt.

        ``hedge`` acts on sigma_ddot (a channel whose pseudo-control is the second derivative, the
        Euler angles); ``hedge_rate`` on sigma_dot (a channel whose pseudo-control is the first
        derivative, the velocities: sigma moves at sigma_dot - hedge_rate, clipped to the rate
        bounds, and that is the rate reported)."""
        s, sd = self.sigma, self.sigma_dot
        e = np.clip(sigma_d, self.lo, self.hi) - s
        rate_c = np.clip(self._k_rate * e + sigma_dot_d, self.rate_lo, self.rate_hi)
        acc = np.clip(self._k_acc * (rate_c - sd), self.acc_lo, self.acc_hi) - hedge
        # keep sigma_dot within its bounds after the step: exact rate limit
        acc = np.clip(acc, (self.rate_lo - sd) / self.dt, (self.rate_hi - sd) / self.dt)
        sd_next = sd + acc * self.dt
        # the hedged rate obeys the same rate bounds (the reference never outruns tab:Vars)
        out = RefOutput(s.copy(), np.clip(sd - hedge_rate, self.rate_lo, self.rate_hi), acc)
        self.sigma = s + np.clip(0.5 * (sd + sd_next) - hedge_rate, self.rate_lo, self.rate_hi) * self.dt
        self.sigma_dot = sd_next
        return out


def coordination_rate(phi_ref_rad: float, v_x_ref_mps: float, v_min_mps: float,
                      v_full_mps: float) -> float:
    """d/dt psi_coord = g tan(phi_ref) / v^C_x,ref (sec:refmodel), rad/s.

    Faded linearly from 0 at v_min to 1 at v_full (hover: roll commands sideward motion, not a
    turn) and divided by max(v^C_x,ref, v_min), so it is bounded at low and backward speed.
    """
    w = min(max((v_x_ref_mps - v_min_mps) / max(v_full_mps - v_min_mps, 1e-9), 0.0), 1.0)
    if w == 0.0:
        return 0.0
    return w * G_MPS2 * math.tan(phi_ref_rad) / max(v_x_ref_mps, v_min_mps)


def wrap_pi(a: float) -> float:
    """Angle wrapped to [-pi, pi), rad."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class InnerReference:
    """The six reference models of the controlled variables (sec:fcinterface): v^C (3, m/s) and
    Euler angles (3, rad), plus turn coordination psi_coord on the heading.

    The command filter's desired values (FilterOutput v_c_d, v_c_dot_d, euler_d, euler_dot_d) are
    sigma_d and sigma_dot_d in every channel mode: in the acceleration and rate modes the filter
    already integrates the command into sigma_d (FcsCommand), so one law serves all modes.
    Heading: psi_d (the filter's absolute heading, without the turn) is unwrapped onto the running
    reference psi_model; psi_ref = psi_model + psi_coord, so a coordinated turn keeps its heading
    change after the roll returns to zero. Compare psi_ref with the measured psi modulo 2 pi.
    """

    def __init__(self, dt_s: float, vel: dict, ang: dict, coord_v_min_mps: float,
                 coord_v_full_mps: float):
        self.dt = float(dt_s)
        self.vel = LimitedSecondOrder(dt_s=dt_s, **vel)
        self.ang = LimitedSecondOrder(dt_s=dt_s, **ang)
        self.coord_v_min = coord_v_min_mps
        self.coord_v_full = coord_v_full_mps
        self.psi_coord = 0.0

    def reset(self, v_c_mps, euler_rad) -> None:
        """Start at the aircraft's current v^C and Euler angles, at rest (no coordination offset)."""
        self.vel.reset(v_c_mps)
        self.ang.reset(euler_rad)
        self.psi_coord = 0.0

    def step(self, v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6) -> tuple[RefOutput, RefOutput]:
        """(velocity reference, Euler reference) at this step; hedge6 = [v_x, v_y, v_z (m/s^2),
        phi, theta, psi (rad/s^2)] from the last step's pseudo-control deficit."""
        vref = self.vel.step(v_c_d, v_c_dot_d, 0.0, hedge6[:3])
        psi_model = self.ang.sigma[2]
        e_d = np.array([euler_d[0], euler_d[1],
                        psi_model + wrap_pi(euler_d[2] - psi_model)])
        aref = self.ang.step(e_d, euler_dot_d, hedge6[3:])
        rate = coordination_rate(aref.sigma[0], vref.sigma[0], self.coord_v_min, self.coord_v_full)
        aref.sigma[2] += self.psi_coord
        aref.sigma_dot[2] += rate
        self.psi_coord += rate * self.dt
        return vref, aref
