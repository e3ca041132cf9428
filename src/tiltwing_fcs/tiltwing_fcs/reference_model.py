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
enforced exactly on sigma_dot_ref by limiting the step acceleration, after the hedge.

Envelope protection: clipping sigma_d is not enough to keep sigma_ref inside [lo, hi], since a
reference moving at its rate limit needs rate^2 / (2 acc) to stop (5 m/s^2 at 5 m/s^3: 2.5 m/s
past V_max). Near a bound the exact rate limit is therefore tightened to the braking rate
b(d) = min(k d, sqrt(acc d)), d the distance to the bound, k = omega_0 / (2 zeta): the rate
from which the reference still stops at the bound decelerating at acc / 2 (sqrt part) or
exponentially (linear part, no acceleration spike at the bound). It holds for sigma_dot after the
hedge and for the hedged rate of the velocity channels, so neither the feed-forward nor the hedge
can push sigma_ref through a bound. The roll reference's bound is narrowed to the bank whose
coordinated turn rate is the psi rate bound (where coordination is faded in), and the
turn-coordination rate is limited so that the heading reference's total rate stays within it.

Discretisation (step dt, acceleration held over the step): sigma_dot_{k+1} = sigma_dot_k + a_k dt,
sigma_{k+1} = sigma_k + (sigma_dot_k + sigma_dot_{k+1}) dt / 2, so the outputs are mutually
consistent: the central difference of sigma_ref is the mean of the neighbouring sigma_dot_ref.

Turn coordination (sec:refmodel): d/dt psi_coord = g tan(phi_ref) / v^C_x,ref, faded in between
coord_v_min and coord_v_full (no coordinated turn in hover, where roll means sideward motion) and
divided by max(v^C_x,ref, coord_v_min), so it stays bounded at low speed.

All channels are vectors of equal length (outputs numpy arrays, state lists of floats); SI units
and radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tiltwing_common.frames import G_MPS2  # g of tab:nomenclature, the same as the fdm's

from .reference_kernels import C_G, C_PHI_HI, C_PHI_LO, C_VFULL, C_VMIN, HI, LO, inner_step, pt2_step, warm_up


@dataclass
class RefOutput:
    """sigma_ref, its first and second derivative (per channel) at the current step."""

    sigma: np.ndarray
    sigma_dot: np.ndarray
    sigma_ddot: np.ndarray


def _floats(x, n: int) -> list:
    """x as a list of n Python floats (a scalar is repeated; numpy arrays and sequences taken as they are)."""
    if isinstance(x, np.ndarray):
        v = x.tolist()
        return [float(v)] * n if x.ndim == 0 else ([float(v[0])] * n if len(v) == 1 and n > 1 else v)
    if isinstance(x, (int, float)):
        return [float(x)] * n
    v = [float(a) for a in x]
    return v * n if len(v) == 1 and n > 1 else v


def _braking_rate(d: float, k: float, a: float) -> float:
    """Largest rate (towards a bound at distance d >= 0) from which the reference still stops at
    the bound: min(k d, sqrt(a d)), k the channel's rate gain omega_0 / (2 zeta), a its
    deceleration bound; linear near the bound (no acceleration spike), k d for d < 0 (back inside)."""
    if d <= 0.0:
        return k * d
    return min(k * d, math.sqrt(a * d))


class LimitedSecondOrder:
    """Vector of limited second-order reference models eq:pt2_filter (see module docstring).

    omega_rad_s, zeta: natural frequency (rad/s) and damping per channel; lo/hi: value bounds;
    rate_lo/rate_hi: bounds on sigma_dot; acc_lo/acc_hi: bounds on sigma_ddot (before hedging).
    The step is compiled (reference_kernels.pt2_step) on the state and the parameters held as
    arrays; sigma and sigma_dot read as lists of floats, the bounds are lists (set_value_bounds
    changes a value bound while running), step() returns numpy, step_lists() lists.
    """

    def __init__(self, omega_rad_s, zeta, dt_s: float, lo, hi, rate_lo, rate_hi, acc_lo, acc_hi):
        if not dt_s > 0.0:
            raise ValueError(f"reference model step dt_s must be > 0, got {dt_s}")
        omega = np.atleast_1d(np.asarray(omega_rad_s, float))
        zeta_ = np.atleast_1d(np.asarray(zeta, float))
        if np.any(omega <= 0.0) or np.any(zeta_ <= 0.0):
            raise ValueError("reference model omega_0 and zeta must be > 0")
        n = omega.size
        self.n = n
        self.omega, self.zeta = omega.tolist(), np.broadcast_to(zeta_, (n,)).tolist()
        self.dt = float(dt_s)
        lo, hi, self.rate_lo, self.rate_hi, self.acc_lo, self.acc_hi = (
            np.broadcast_to(np.asarray(b, float), (n,)).tolist() for b in (lo, hi, rate_lo, rate_hi, acc_lo, acc_hi)
        )
        for a, b, what in (
            (lo, hi, "value"),
            (self.rate_lo, self.rate_hi, "rate"),
            (self.acc_lo, self.acc_hi, "acceleration"),
        ):
            if any(x > y for x, y in zip(a, b)):
                raise ValueError(f"reference model {what} bounds: lower above upper")
        self._k_rate = [w / (2.0 * z) for w, z in zip(self.omega, self.zeta)]
        self._k_acc = [2.0 * z * w for w, z in zip(self.omega, self.zeta)]
        # the compiled step's arrays (reference_kernels.pt2_step): parameters, state, in, out
        self._par = np.array([lo, hi, self.rate_lo, self.rate_hi, self.acc_lo, self.acc_hi, self._k_rate, self._k_acc])
        self._x = np.zeros((2, n))
        self._out = np.zeros((3, n))
        warm_up()

    @property
    def lo(self) -> list:
        """The lower value bounds (list of floats; held in the compiled step's parameter array)."""
        return self._par[LO].tolist()

    @property
    def hi(self) -> list:
        """The upper value bounds (list of floats)."""
        return self._par[HI].tolist()

    @property
    def sigma(self) -> list:
        """The reference values of the current step (list of floats)."""
        return self._x[0].tolist()

    @sigma.setter
    def sigma(self, value) -> None:
        self._x[0] = value

    @property
    def sigma_dot(self) -> list:
        """The reference rates of the model's state (list of floats; step() reports the hedged rate)."""
        return self._x[1].tolist()

    @sigma_dot.setter
    def sigma_dot(self, value) -> None:
        self._x[1] = value

    def set_value_bounds(self, i: int, lo: float, hi: float) -> None:
        """Value bounds of channel i from the next step on (lo <= hi)."""
        self._par[LO, i], self._par[HI, i] = lo, hi

    def reset(self, sigma, sigma_dot=None) -> None:
        """Start at sigma (clipped to the value bounds) with rate sigma_dot (default 0, clipped to
        the rate bounds and to the braking rate towards the value bounds)."""
        n, lo, hi = self.n, self.lo, self.hi
        s = _floats(sigma, n)
        sd = [0.0] * n if sigma_dot is None else _floats(sigma_dot, n)
        sigma = [min(max(s[i], lo[i]), hi[i]) for i in range(n)]
        sigma_dot = []
        for i in range(n):
            up = _braking_rate(hi[i] - sigma[i], self._k_rate[i], -self.acc_lo[i])
            dn = -_braking_rate(sigma[i] - lo[i], self._k_rate[i], self.acc_hi[i])
            sigma_dot.append(min(max(sd[i], self.rate_lo[i], dn), self.rate_hi[i], up))
        self.sigma, self.sigma_dot = sigma, sigma_dot

    def step(self, sigma_d, sigma_dot_d=0.0, hedge=0.0, hedge_rate=0.0) -> RefOutput:
        """Outputs at the current step for desired sigma_d (with feed-forward sigma_dot_d) and the
        hedge sigma_hdg; then advances the state by dt.

        ``hedge`` acts on sigma_ddot (a channel whose pseudo-control is the second derivative, the
        Euler angles); ``hedge_rate`` on sigma_dot (a channel whose pseudo-control is the first
        derivative, the velocities: sigma moves at sigma_dot - hedge_rate, clipped to the rate
        bounds, and that is the rate reported)."""
        return RefOutput(*(np.array(v) for v in self.step_lists(sigma_d, sigma_dot_d, hedge, hedge_rate)))

    def step_lists(self, sigma_d, sigma_dot_d=0.0, hedge=0.0, hedge_rate=0.0) -> tuple:
        """step() with the outputs (sigma, sigma_dot, sigma_ddot) as lists of floats; the law per
        channel is reference_kernels.pt2_step (compiled)."""
        n = self.n
        inp = np.array([_floats(sigma_d, n), _floats(sigma_dot_d, n), _floats(hedge, n), _floats(hedge_rate, n)])
        pt2_step(self._x, self._par, inp, self.dt, self._out)
        return tuple(self._out.tolist())


def coordination_rate(phi_ref_rad: float, v_x_ref_mps: float, v_min_mps: float, v_full_mps: float) -> float:
    """d/dt psi_coord = g tan(phi_ref) / v^C_x,ref (sec:refmodel), rad/s.

    Faded linearly from 0 at v_min to 1 at v_full (hover: roll commands sideward motion, not a
    turn) and divided by max(v^C_x,ref, v_min), so it is bounded at low and backward speed.
    """
    w = min(max((v_x_ref_mps - v_min_mps) / max(v_full_mps - v_min_mps, 1e-9), 0.0), 1.0)
    if w == 0.0:
        return 0.0
    return w * G_MPS2 * math.tan(phi_ref_rad) / max(v_x_ref_mps, v_min_mps)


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

    def __init__(self, dt_s: float, vel: dict, ang: dict, coord_v_min_mps: float, coord_v_full_mps: float):
        self.dt = float(dt_s)
        self.vel = LimitedSecondOrder(dt_s=dt_s, **vel)
        self.ang = LimitedSecondOrder(dt_s=dt_s, **ang)
        self.coord_v_min = coord_v_min_mps
        self.coord_v_full = coord_v_full_mps
        self.phi_lo, self.phi_hi = self.ang.lo[0], self.ang.hi[0]  # configured roll bounds
        # the compiled step's (reference_kernels.inner_step) constants, heading offset and work arrays
        cst = np.zeros(5)
        cst[C_VMIN], cst[C_VFULL], cst[C_PHI_LO], cst[C_PHI_HI], cst[C_G] = (
            coord_v_min_mps,
            coord_v_full_mps,
            self.phi_lo,
            self.phi_hi,
            G_MPS2,
        )
        self._cst, self._psi = cst, np.zeros(1)
        self._vin, self._ain = np.zeros((4, 3)), np.zeros((4, 3))

    @property
    def psi_coord(self) -> float:
        """The turn coordination's heading offset psi_coord (rad)."""
        return float(self._psi[0])

    @psi_coord.setter
    def psi_coord(self, value: float) -> None:
        self._psi[0] = value

    def coordinated_roll_bound(self, v_x_ref_mps: float) -> float:
        """Largest |phi_ref| (rad) whose coordinated turn rate (coordination_rate) stays within the
        psi rate bound at v^C_x,ref (m/s): atan(psi_dot_max max(v, v_min) / (g w)), w the fade
        weight; the configured roll bound where there is no turn coordination (hover)."""
        w = min(max((v_x_ref_mps - self.coord_v_min) / max(self.coord_v_full - self.coord_v_min, 1e-9), 0.0), 1.0)
        full = max(-self.phi_lo, self.phi_hi)
        if w == 0.0:
            return full
        return min(full, math.atan(self.ang.rate_hi[2] * max(v_x_ref_mps, self.coord_v_min) / (G_MPS2 * w)))

    def reset(self, v_c_mps, euler_rad) -> None:
        """Start at the aircraft's current v^C and Euler angles, at rest (no coordination offset)."""
        self.vel.reset(v_c_mps)
        self.ang.reset(euler_rad)
        self.psi_coord = 0.0

    def step(self, v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6) -> tuple[RefOutput, RefOutput]:
        """(velocity reference, Euler reference) at this step; hedge6 = [v_x, v_y, v_z (m/s^2),
        phi, theta, psi (rad/s^2)] from the last step's pseudo-control deficit."""
        (v_s, v_sd, v_sdd), (a_s, a_sd, a_sdd) = self.step_lists(v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6)
        return (
            RefOutput(np.array(v_s), np.array(v_sd), np.array(v_sdd)),
            RefOutput(np.array(a_s), np.array(a_sd), np.array(a_sdd)),
        )

    def step_lists(self, v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6) -> tuple[tuple, tuple]:
        """step() with each output (sigma, sigma_dot, sigma_ddot) as lists of floats; the law is
        reference_kernels.inner_step (compiled): the heading's desired value unwrapped onto the
        running reference psi_model; the roll within the bank whose coordinated turn the psi rate
        bound allows (a value bound of the roll reference, so it brakes onto it; measured: 33 deg
        at 21 m/s coordinated to 17 deg/s); the coordination rate kept with the model's rate
        within the psi rate bound and added to the heading reference."""
        v = np.array([_floats(v_c_d, 3), _floats(v_c_dot_d, 3), _floats(euler_d, 3), _floats(euler_dot_d, 3)])
        self.step_arrays(v[0], v[1], v[2], v[3], np.array(_floats(hedge6, 6)))
        return tuple(self.vel._out.tolist()), tuple(self.ang._out.tolist())

    def step_arrays(self, v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6) -> None:
        """step() on float64 arrays (3, 3, 3, 3, 6), outputs left in self.vel._out and
        self.ang._out (rows sigma, sigma_dot, sigma_ddot)."""
        vel, ang = self.vel, self.ang
        inner_step(
            vel._x, vel._par, self._vin, vel._out, ang._x, ang._par, self._ain, ang._out,
            self._cst, self._psi, self.dt, v_c_d, v_c_dot_d, euler_d, euler_dot_d, hedge6,
        )  # fmt: skip
