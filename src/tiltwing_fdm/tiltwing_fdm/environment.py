"""Atmosphere in motion for the plant: steady wind, a 1-cosine gust and Dryden turbulence.

Environment.sample(t_s, dt_s, altitude_m, airspeed_mps, psi_rad) gives the velocity of the air at
the CG in N (North-East-Down), m/s: the sum of
* steady wind: ``wind.speed_mps`` blowing from ``wind.from_deg`` (deg, clockwise from north, the
  meteorological convention: from 270 deg is a west wind, air moving east), horizontal;
* 1-cosine gust: w(t) = A/2 (1 - cos(2 pi (t - t_0) / d)) for t_0 <= t <= t_0 + d, else 0, with
  A = ``gust.amplitude_n_mps`` (N, E, D components; a negative D is an up-gust), t_0 =
  ``gust.start_s``, d = ``gust.duration_s`` (MIL-F-8785C 3.7.4 discrete gust, given here in time);
* Dryden turbulence (MIL-F-8785C 3.7.2, MIL-HDBK-1797 appendix) of ``turbulence.intensity``
  light / moderate / severe, seeded by ``turbulence.seed`` (a run repeats exactly).

Dryden forms (the MIL-F-8785C way of writing them; MIL-HDBK-1797 writes Phi_v, Phi_w with 2 L_v,
2 L_w and halves the lateral and vertical scales, which is the same spectrum). One-sided PSD over
the temporal frequency omega (rad/s) at airspeed V, with sigma^2 = integral_0^inf Phi d omega:
  Phi_u = sigma_u^2 2 L_u / (pi V) / (1 + (L_u omega / V)^2)
  Phi_v = sigma_v^2 L_v / (pi V) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2, Phi_w likewise.
Scale lengths and intensities, h the altitude in ft (clamped at 10 ft):
  h <= 1000 ft: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2; sigma_w = 0.1 W_20,
                sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, W_20 (wind at 20 ft) =
                15 / 30 / 45 kt for light / moderate / severe;
  h >= 2000 ft: L_u = L_v = L_w = 1750 ft (isotropic), sigma_u = sigma_v = sigma_w from the
                probability-of-exceedance curves of MIL-F-8785C fig. 7 (light 1e-2, moderate
                1e-3, severe 1e-5), interpolated linearly over altitude;
  in between:   sigma and L linear in h between their values at 1000 and 2000 ft.
Axes: u_g along the aircraft's heading psi (horizontal), v_g horizontal to its right, w_g down; the
sample is rotated from these into N by psi. The forms are written in axes along the flight path;
the heading stands in for it (the same in still air and level flight, and well defined in hover).
Only the translational components are modelled: no rotational turbulence (p_g, q_g, r_g).

Time-discrete filters, exact at any step: each spectrum is the output of a linear filter driven by
white noise (u: first order, pole V/L; v, w: a double pole V/L with the zero L/(sqrt(3) V)). Over a
step dt the filter state is advanced by its transition matrix Phi = exp(A dt) and a Gaussian
increment with the covariance Q = P - Phi P Phi^T, where P is the stationary covariance (the exact
discretisation of the continuous process: Q = int_0^dt e^(A s) B B^T e^(A^T s) ds equals that
difference when P solves A P + P A^T + B B^T = 0): the samples
have the Dryden autocorrelation at any dt, and the same statistics at 100 Hz as at 1 kHz (not the
same sample path). The states are normalised to unit output variance, so P does not depend on V or
L, and sigma scales the output: a change of airspeed or altitude changes the time scale and the
intensity without a transient. The filter starts from a draw of its stationary distribution.
Taylor's frozen-field hypothesis behind omega = Omega V fails at low airspeed (hover): the time
scale L / V uses V no lower than ``turbulence.min_airspeed_mps``.

numpy, and numba for the per-step arithmetic (tiltwing_fdm.kernels: wind_sample, dryden_sample;
the Python functions dryden_scales and second_order_step here are their reference), no rclpy: the
fdm node and tiltwing_tools.sim_chain build it from params/environment.yaml (ENVIRONMENT_SCHEMA,
section ``fdm``); the plant (tiltwing_fdm.model.TiltwingModel) samples it once
per step. The controller never sees it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from tiltwing_common.params import Param, Schema

from . import kernels as K

FT_M = 0.3048  # m per ft
KT_MPS = 1852.0 / 3600.0  # m/s per knot
INTENSITIES = ("off", "light", "moderate", "severe")
W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}  # wind speed at 20 ft, MIL-F-8785C 3.7.2.1
# high-altitude turbulence intensity sigma (ft/s) against altitude (ft): MIL-F-8785C fig. 7 at the
# probability of exceedance 1e-2 (light), 1e-3 (moderate), 1e-5 (severe)
HIGH_ALT_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0)
HIGH_SIGMA_FTPS = {
    "light": (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    "moderate": (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    "severe": (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
}
LOW_ALT_FT, HIGH_ALT_START_FT, MIN_ALT_FT = 1000.0, 2000.0, 10.0
HIGH_ALT_SCALE_FT = 1750.0

P = Param
ENVIRONMENT_SCHEMA = Schema(
    "fdm",
    [
        P("wind.speed_mps", 0.0, 0.0, 60.0, "m/s", "steady horizontal wind speed (0: no steady wind)"),
        P(
            "wind.from_deg",
            0.0,
            0.0,
            360.0,
            "deg",
            "direction the steady wind blows from, clockwise from north (270: from the west)",
        ),
        P(
            "gust.amplitude_n_mps",
            [0.0, 0.0, 0.0],
            -30.0,
            30.0,
            "m/s",
            "1-cosine gust peak velocity of the air in N (north, east, down; negative down: an up-gust); zeros: no gust",
            length=3,
        ),
        P("gust.start_s", 0.0, 0.0, 1e6, "s", "simulation time at which the 1-cosine gust starts"),
        P("gust.duration_s", 1.0, 0.01, 120.0, "s", "duration of the 1-cosine gust (rise and fall)"),
        P(
            "turbulence.intensity",
            "off",
            doc="Dryden turbulence (MIL-F-8785C): off, light, moderate or severe",
            choices=INTENSITIES,
        ),
        P("turbulence.seed", 0, 0, 2**31 - 1, "", "seed of the turbulence's white noise (same seed: same run)"),
        P(
            "turbulence.min_airspeed_mps",
            5.0,
            0.5,
            100.0,
            "m/s",
            "lowest airspeed the turbulence's time scale L/V uses (frozen-field hypothesis fails in hover)",
        ),
    ],
)


def dryden_scales(altitude_m: float, intensity: str) -> tuple[float, float, float, float, float, float]:
    """(sigma_u, sigma_v, sigma_w, L_u, L_v, L_w) in m/s and m of the Dryden forms of MIL-F-8785C at
    altitude_m (module docstring: low, medium, high altitude); zeros of sigma for 'off'."""
    if intensity == "off":
        return 0.0, 0.0, 0.0, 1.0, 1.0, 1.0
    h = max(altitude_m / FT_M, MIN_ALT_FT)
    if h <= LOW_ALT_FT:
        return _low(h, intensity)
    if h >= HIGH_ALT_START_FT:
        return _high(h, intensity)
    lo, hi = _low(LOW_ALT_FT, intensity), _high(HIGH_ALT_START_FT, intensity)
    f = (h - LOW_ALT_FT) / (HIGH_ALT_START_FT - LOW_ALT_FT)
    return tuple(a + f * (b - a) for a, b in zip(lo, hi, strict=True))


def _low(h_ft: float, intensity: str):
    k = 0.177 + 0.000823 * h_ft
    sw = 0.1 * W20_KT[intensity] * KT_MPS
    su = sw / k**0.4
    lu = h_ft / k**1.2 * FT_M
    return su, su, sw, lu, lu, h_ft * FT_M


def _high(h_ft: float, intensity: str):
    s = float(np.interp(h_ft, HIGH_ALT_FT, HIGH_SIGMA_FTPS[intensity])) * FT_M
    L = HIGH_ALT_SCALE_FT * FT_M
    return s, s, s, L, L, L


# second-order Dryden filter, normalised: states z (2), output y = C z of unit variance
# z' = A z + B eta, A = lam [[-1, 0], [1, -1]], B = (sqrt(lam), 0), eta unit white noise;
# y = (1 + sqrt(3) s / lam) lam^2 / (s + lam)^2 sqrt(1 / lam) eta; stationary covariance P below
_SQ3 = math.sqrt(3.0)
_C2 = (_SQ3, 1.0 - _SQ3)
_P2_CHOL = (math.sqrt(0.5), 0.25 / math.sqrt(0.5), math.sqrt(0.25 - 0.125))  # chol of [[1/2, 1/4], [1/4, 1/4]]


def second_order_step(x: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """For the normalised second-order filter over a step of x = lam dt: the transition matrix as
    (Phi_11, Phi_21, Phi_22) (Phi_12 = 0) and the Cholesky factor (l_11, l_21, l_22) of its
    increment covariance Q = P - Phi P Phi^T (module docstring), in closed form."""
    a = math.exp(-x)
    e = a * a
    one_e = -math.expm1(-2.0 * x)  # 1 - e, exact for small x
    q11 = 0.5 * one_e
    q12 = 0.25 * one_e - 0.5 * e * x
    q22 = 0.25 * one_e - e * (0.5 * x * x + 0.5 * x)
    l11 = math.sqrt(q11)
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    return (a, a * x, a), (l11, l21, l22)


class Dryden:
    """Seeded Dryden turbulence (u_g, v_g, w_g) in the turbulence axes (module docstring), m/s.

    The filters advance in a compiled kernel (tiltwing_fdm.kernels.dryden_sample, the arithmetic
    of dryden_scales and second_order_step above) on the state z = (z_u, z_v (2), z_w (2))."""

    BLOCK = 512  # white-noise draws fetched at once (5 a step); the sequence does not depend on it

    def __init__(self, intensity: str, seed: int, min_airspeed_mps: float = 5.0) -> None:
        if intensity not in INTENSITIES:
            raise ValueError(f"turbulence intensity {intensity!r} is not one of {', '.join(INTENSITIES)}")
        self.intensity = intensity
        self.seed = int(seed)
        self.min_airspeed_mps = float(min_airspeed_mps)
        self.ep = _kernel_params(intensity, self.min_airspeed_mps)
        K.warm_up()
        self.reset()

    def reset(self) -> None:
        """Back to the seed's first draw: the filter states from their stationary distribution."""
        self.rng = np.random.Generator(np.random.PCG64(self.seed))
        self._noise, self._k = np.empty(0), 0
        n = self._normals()
        c11, c21, c22 = _P2_CHOL
        self.z = np.array([n[0], c11 * n[1], c21 * n[1] + c22 * n[2], c11 * n[3], c21 * n[3] + c22 * n[4]])

    def _normals(self) -> np.ndarray:
        """The next 5 standard normal draws of the seeded sequence."""
        k = self._next()
        self._k = k + 5
        return self._noise[k : k + 5]

    def _next(self) -> int:
        """The index of the next 5 draws in the block (a new block when this one is used up)."""
        if self._k >= self._noise.shape[0]:
            self._noise, self._k = self.rng.standard_normal(5 * self.BLOCK), 0
        return self._k

    def sample(self, dt_s: float, altitude_m: float, airspeed_mps: float) -> tuple[float, float, float]:
        """Advance the filters over dt_s (none for dt_s <= 0) with the time scales L / V at
        altitude_m and airspeed_mps, and return (u_g, v_g, w_g), m/s: the outputs scaled by the
        intensities there."""
        dt_s = float(dt_s)
        k = self._next()
        out = K.dryden_sample(self.z, self._noise, k, dt_s, float(altitude_m), float(airspeed_mps), self.ep)
        if dt_s > 0.0:
            self._k = k + 5
        return out


def _kernel_params(intensity: str, min_airspeed_mps: float = 5.0) -> np.ndarray:
    """The kernels' environment parameter vector (tiltwing_fdm.kernels EP_*) for the turbulence
    part: lowest airspeed of the time scale, sigma_w at low altitude and the high-altitude table."""
    ep = np.zeros(K.N_EP)
    ep[10] = min_airspeed_mps
    if intensity != "off":
        ep[11] = 0.1 * W20_KT[intensity] * KT_MPS
        ep[K.EP_HIGH : K.EP_HIGH + K.EP_HIGH_N] = HIGH_ALT_FT
        ep[K.EP_HIGH + K.EP_HIGH_N :] = HIGH_SIGMA_FTPS[intensity]
    return ep


def one_cosine(t_s: float, start_s: float, duration_s: float) -> float:
    """The 1-cosine gust shape (0..1): (1 - cos(2 pi (t - t_0) / d)) / 2 over [t_0, t_0 + d], else 0."""
    tau = t_s - start_s
    if tau <= 0.0 or tau >= duration_s:
        return 0.0
    return 0.5 * (1.0 - math.cos(2.0 * math.pi * tau / duration_s))


class Environment:
    """Steady wind + 1-cosine gust + Dryden turbulence (module docstring) from ENVIRONMENT_SCHEMA
    values (the ``fdm`` section of params/environment.yaml); defaults: still air."""

    def __init__(self, params: Mapping[str, Any] | None = None) -> None:
        p = ENVIRONMENT_SCHEMA.resolve(
            {k: v for k, v in (params or {}).items() if k in ENVIRONMENT_SCHEMA.names()}, where="environment"
        )
        self.params = p
        frm = math.radians(p["wind.from_deg"])
        spd = p["wind.speed_mps"]
        # the air moves towards from + 180 deg
        self.steady_n_mps = np.array([-spd * math.cos(frm), -spd * math.sin(frm), 0.0])
        self.gust_n_mps = np.array(p["gust.amplitude_n_mps"], dtype=float)
        self.gust_start_s, self.gust_duration_s = p["gust.start_s"], p["gust.duration_s"]
        self.has_gust = bool(np.any(self.gust_n_mps != 0.0))
        intensity = p["turbulence.intensity"]
        self.turbulence = (
            None if intensity == "off" else Dryden(intensity, p["turbulence.seed"], p["turbulence.min_airspeed_mps"])
        )
        self.enabled = bool(spd > 0.0 or self.has_gust or self.turbulence is not None)
        # the kernels' parameters (tiltwing_fdm.kernels.wind_sample): steady, gust, switches, turbulence
        tb = self.turbulence
        ep = tb.ep.copy() if tb is not None else _kernel_params("off")
        ep[0:3], ep[3:6] = self.steady_n_mps, self.gust_n_mps
        ep[6], ep[7], ep[8], ep[9] = (
            self.gust_start_s,
            self.gust_duration_s,
            float(self.has_gust),
            float(tb is not None),
        )
        self.ep = ep
        self._z0, self._noise0 = np.zeros(5), np.zeros(5)  # stand-ins without turbulence
        if self.enabled:
            K.warm_up()  # compiled (or loaded) here, not in the first flight step

    def reset(self) -> None:
        """Back to the start of a run (the turbulence to its seed's first draw)."""
        if self.turbulence is not None:
            self.turbulence.reset()

    def sample(self, t_s: float, dt_s: float, altitude_m: float, airspeed_mps: float, psi_rad: float) -> np.ndarray:
        """Velocity of the air at the CG in N, m/s (3, a new array), at time t_s, dt_s after the
        previous sample (0 for the first of a run), at altitude_m and airspeed_mps (the Dryden
        scales and time scale) with the aircraft's heading psi_rad (the turbulence axes)."""
        tb = self.turbulence
        if tb is None:
            return K.wind_sample(
                float(t_s),
                float(dt_s),
                float(altitude_m),
                float(airspeed_mps),
                float(psi_rad),
                self.ep,
                self._z0,
                self._noise0,
                0,
            )
        k = tb._next()
        w = K.wind_sample(
            float(t_s), float(dt_s), float(altitude_m), float(airspeed_mps), float(psi_rad), self.ep, tb.z, tb._noise, k
        )
        if dt_s > 0.0:
            tb._k = k + 5
        return w

    def sample_at_state(self, t_s: float, dt_s: float, x: np.ndarray, wind_prev_n_mps: np.ndarray) -> np.ndarray:
        """sample() at the altitude, true airspeed (in the air wind_prev_n_mps, N, m/s) and heading
        of the plant's state x (12, float64; tiltwing_fdm.model), in one kernel call."""
        tb = self.turbulence
        if tb is None:
            return K.wind_at_state(t_s, dt_s, x, wind_prev_n_mps, self.ep, self._z0, self._noise0, 0)
        k = tb._next()
        w = K.wind_at_state(t_s, dt_s, x, wind_prev_n_mps, self.ep, tb.z, tb._noise, k)
        if dt_s > 0.0:
            tb._k = k + 5
        return w


def environment_from_params(params: Mapping[str, Any] | None) -> Environment | None:
    """The Environment of these parameters, or None when it is still air (every part off)."""
    env = Environment(params)
    return env if env.enabled else None
