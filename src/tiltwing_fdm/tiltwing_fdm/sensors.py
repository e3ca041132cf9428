"""Sensors between the flight dynamics and the flight control system: the sensed AircraftOutputs.

The aircraft's sensors are hardware of the aircraft, so their model sits with the plant; the
flight control system (command filter, controller, the force-feedback cue laws) sees only what
they report, visualisation and the envelope judge see the true state.

Each measured quantity is one sensor channel (:data:`CHANNELS`): body rates omega^B (rate gyros,
deg/s at the edge), attitude (phi, theta, psi of an attitude reference, deg at the edge), load
factor n^B (accelerometers, eq:loadfactor, g), velocity v^N (satellite navigation, m/s),
altitude (m) and air data (airspeed m/s, alpha and beta deg: a pitot and vanes, its own sensor,
since with wind the airspeed cannot be derived from the ground-relative velocity). A channel
with true value x(t) reports, at its sample instants t_j = j / rate_hz (rate_hz 0: every plant
step),

    x_s(t_j) = x(t_j - delay_s) + bias + sigma * w_j,    w_j ~ N(0, 1) independent,

and holds that value until the next sample (sample-and-hold). The delay is a ring buffer in
plant steps (delay_s rounded to the nearest step dt); before the first delay_s of a run the
channel reports the value at the start. Noise is seeded: one numpy Generator per channel from
``SeedSequence(seed).spawn`` so a run repeats, and a channel's draws do not depend on the other
channels' rates.

What the flight control system needs beside the measured quantities is derived from them, as an
onboard navigation would:
* v^B = R_BN(sensed attitude) v^N (sensed velocity), and v^C of eq:vc from the sensed velocity
  and the sensed heading: v^C = R_z(psi)^T v^N (identical to R_CB v^B);
* dv^B/dt inverted from eq:loadfactor with the sensed n^B, omega^B, v^B and attitude:
  dv^B/dt = g n^B - omega^B x v^B + g^B, so the controller's measured specific force
  (tiltwing_fcs.ndi.specific_force_measured) is g times the sensed load factor;
* ground speed, flight-path angle gamma and course chi from the sensed v^N (the plant's formulas);
* r^N_z = -sensed altitude, height above terrain h_hat shifted by the altitude error (one
  altimeter); the horizontal position r^N_x, r^N_y passes through (no position sensor modelled);
* the calibrated airspeed gets the airspeed channel's error as the true airspeed does;
* phase from the sensed v^C_x and the actual tilt (tiltwing_common.phases, as the fdm computes it).
The weight-on-wheels switch (on_ground), the actual actuator positions, t_s and seq pass through.

Off (``sensors.enabled`` false, the default) :meth:`Sensors.sense` returns the true outputs
object itself: the flight control system sees exactly the true state.

Pure numpy, no rclpy. Parameters: :data:`SENSORS_SCHEMA` (node ``fdm``, keys ``sensors.*``),
shipped in params/sensors.yaml.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from tiltwing_common.actuator_layout import TILT
from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.frames import G_MPS2, wrap_pi
from tiltwing_common.params import Param, Schema
from tiltwing_common.phases import flight_phase

PREFIX = "sensors."
DEG = math.pi / 180.0


@dataclass(frozen=True)
class ChannelSpec:
    """One sensor channel: its key under ``sensors.``, the noise/bias keys with their edge units
    and factors to SI, and default values (at the edge units)."""

    name: str
    parts: tuple[tuple[str, str, float, float, float], ...]  # (part, unit label, to SI, sigma, bias)
    doc: str


# channel -> parts; vector channels have one part of 3 values, air data three scalar parts
CHANNELS = (
    ChannelSpec("rates", (("", "degps", DEG, 0.02, 0.0),), "body rates omega^B (p, q, r), deg/s"),
    ChannelSpec("attitude", (("", "deg", DEG, 0.02, 0.0),), "attitude (phi, theta, psi), deg"),
    ChannelSpec("specific_force", (("", "g", 1.0, 0.001, 0.0),), "load factor n^B (eq:loadfactor), g"),
    ChannelSpec("velocity", (("", "mps", 1.0, 0.01, 0.0),), "velocity v^N (north, east, down), m/s"),
    ChannelSpec("altitude", (("", "m", 1.0, 0.1, 0.0),), "altitude -r^N_z, m"),
    ChannelSpec(
        "air_data",
        (("airspeed_", "mps", 1.0, 0.2, 0.0), ("alpha_", "deg", DEG, 0.2, 0.0), ("beta_", "deg", DEG, 0.2, 0.0)),
        "air data: true (and calibrated) airspeed m/s, angle of attack and sideslip deg",
    ),
)
VECTOR_CHANNELS = ("rates", "attitude", "specific_force", "velocity")


def _channel_params(c: ChannelSpec) -> list[Param]:
    key = PREFIX + c.name + "."
    out = []
    for part, unit, _, sigma, bias in c.parts:
        if c.name in VECTOR_CHANNELS:
            out.append(
                Param(f"{key}sigma_{unit}", [sigma] * 3, 0.0, 100.0, unit, f"{c.doc}: noise std per axis", length=3)
            )
            out.append(
                Param(
                    f"{key}bias_{unit}", [bias] * 3, -100.0, 100.0, unit, f"{c.doc}: constant bias per axis", length=3
                )
            )
        else:
            what = part.rstrip("_") or c.name
            out.append(Param(f"{key}{part}sigma_{unit}", sigma, 0.0, 100.0, unit, f"{c.doc}: {what} noise std"))
            out.append(Param(f"{key}{part}bias_{unit}", bias, -100.0, 100.0, unit, f"{c.doc}: {what} constant bias"))
    out.append(Param(f"{key}delay_s", 0.0, 0.0, 1.0, "s", f"{c.doc}: transport delay (rounded to plant steps)"))
    out.append(
        Param(f"{key}rate_hz", 0.0, 0.0, 1000.0, "Hz", f"{c.doc}: sample rate, sample-and-hold; 0 = every plant step")
    )
    return out


SENSORS_SCHEMA = Schema(
    "fdm",
    [
        Param(PREFIX + "enabled", False, doc="false: the flight control system sees the true state"),
        Param(PREFIX + "seed", 0, 0, 2**31 - 1, "", "seed of the sensor noise (a run repeats per seed)"),
    ]
    + [p for c in CHANNELS for p in _channel_params(c)],
)


class _Channel:
    """Delay (ring buffer in plant steps), sample-and-hold at rate_hz, bias and seeded noise."""

    def __init__(self, n: int, sigma, bias, delay_steps: int, rate_hz: float, rng: np.random.Generator):
        self.n = n
        self.sigma = np.asarray(sigma, float).reshape(n)
        self.bias = np.asarray(bias, float).reshape(n)
        self.d = int(delay_steps)
        self.rate_hz = float(rate_hz)
        self.rng = rng
        self.buf = np.zeros((self.d + 1, n))
        self.k = 0
        self.j = None  # index of the last sample instant taken
        self.held = np.zeros(n)

    def step(self, x, t_s: float) -> np.ndarray:
        """The reported value at plant step k (time t_s) given the true value x at that step."""
        m = self.d + 1
        if self.k == 0:
            self.buf[:] = x  # before the first delay_s: the value at the start
        else:
            self.buf[self.k % m] = x
        delayed = self.buf[(self.k - self.d) % m] if self.k >= self.d else self.buf[0]
        self.k += 1
        # sample instants j / rate_hz; 1e-9 keeps an instant that falls on a step (t_s = j / rate
        # up to round-off of t_s = seq dt) on that step
        j = self.k if self.rate_hz <= 0.0 else math.floor(t_s * self.rate_hz + 1e-9)
        if j != self.j:
            self.j = j
            self.held = delayed + self.bias + self.sigma * self.rng.standard_normal(self.n)
        return self.held


class Sensors:
    """The sensor model of the module docstring at plant step dt_s; params: SENSORS_SCHEMA values."""

    def __init__(self, params: Mapping[str, Any], dt_s: float) -> None:
        full = SENSORS_SCHEMA.defaults()
        full.update(params)
        self.params = full
        self.dt_s = float(dt_s)
        self.enabled = bool(full[PREFIX + "enabled"])
        self.seed = int(full[PREFIX + "seed"])
        self.reset()

    @classmethod
    def from_file(cls, path, dt_s: float) -> Sensors:
        """From a ROS parameter file (section ``fdm``, keys ``sensors.*``); ParamError names file,
        key and range."""
        from tiltwing_common.params import load_params_file

        return cls(load_params_file(path, SENSORS_SCHEMA), dt_s)

    def delay_steps(self, channel: str) -> int:
        """The channel's delay in plant steps (delay_s / dt_s, rounded)."""
        return int(round(self.params[f"{PREFIX}{channel}.delay_s"] / self.dt_s))

    def reset(self) -> None:
        """Empty the delay buffers and hold registers; the noise streams restart from the seed."""
        rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(self.seed).spawn(len(CHANNELS))]
        self.channels: dict[str, _Channel] = {}
        for c, rng in zip(CHANNELS, rngs, strict=True):
            key = PREFIX + c.name + "."
            sig, bias = [], []
            for part, unit, si, _, _ in c.parts:
                sig.append(np.asarray(self.params[f"{key}{part}sigma_{unit}"], float) * si)
                bias.append(np.asarray(self.params[f"{key}{part}bias_{unit}"], float) * si)
            n = 3
            if c.name == "altitude":
                n = 1
            self.channels[c.name] = _Channel(
                n,
                np.concatenate([np.atleast_1d(s) for s in sig]),
                np.concatenate([np.atleast_1d(b) for b in bias]),
                self.delay_steps(c.name),
                self.params[key + "rate_hz"],
                rng,
            )

    def sense(self, y: AircraftOutputs) -> AircraftOutputs:
        """The sensed outputs for the true outputs y of one plant step (module docstring); y
        itself when the sensors are off. Call once per plant step, in step order."""
        if not self.enabled:
            return y
        t = float(y.t_s)
        ch = self.channels
        omega = ch["rates"].step(y.omega_b_radps, t).copy()
        att = ch["attitude"].step(y.euler_rad, t).copy()
        att[2] = wrap_pi(float(att[2]))
        n_b = ch["specific_force"].step(y.n_b, t).copy()
        v_n = ch["velocity"].step(y.v_n_mps, t).copy()
        alt = float(ch["altitude"].step([y.altitude_m], t)[0])
        air = ch["air_data"].step([y.v_tas_mps, y.alpha_rad, y.beta_rad], t)
        d_v = float(air[0]) - float(y.v_tas_mps)

        # the kinematics below in plain floats: numpy's matmul, cross and norm on 3-vectors cost
        # more than the arithmetic here
        phi, th, psi = float(att[0]), float(att[1]), float(att[2])
        cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
        vn0, vn1, vn2 = float(v_n[0]), float(v_n[1]), float(v_n[2])
        # v^B = R_NB^T v^N with R_NB = R_z(psi) R_y(theta) R_x(phi)
        vb0 = ct * cp * vn0 + ct * sp * vn1 - st * vn2
        vb1 = (sf * st * cp - cf * sp) * vn0 + (sf * st * sp + cf * cp) * vn1 + sf * ct * vn2
        vb2 = (cf * st * cp + sf * sp) * vn0 + (cf * st * sp - sf * cp) * vn1 + cf * ct * vn2
        v_b = np.array([vb0, vb1, vb2])
        v_c = np.array([cp * vn0 + sp * vn1, -sp * vn0 + cp * vn1, vn2])  # R_z(psi)^T v^N, eq:vc
        p_, q_, r_ = float(omega[0]), float(omega[1]), float(omega[2])
        # eq:loadfactor solved for dv^B/dt: g n^B - omega^B x v^B + g^B
        v_b_dot = np.array(
            [
                G_MPS2 * (float(n_b[0]) - st) - (q_ * vb2 - r_ * vb1),
                G_MPS2 * (float(n_b[1]) + sf * ct) - (r_ * vb0 - p_ * vb2),
                G_MPS2 * (float(n_b[2]) + cf * ct) - (p_ * vb1 - q_ * vb0),
            ]
        )
        v_gnd = math.hypot(vn0, vn1)
        v_t = math.sqrt(vn0 * vn0 + vn1 * vn1 + vn2 * vn2)
        u = y.actuators
        r_n = np.array([float(y.r_n_m[0]), float(y.r_n_m[1]), -alt])
        return AircraftOutputs(
            t_s=y.t_s,
            seq=y.seq,
            r_n_m=r_n,
            euler_rad=att,
            v_b_mps=v_b,
            omega_b_radps=omega,
            v_c_mps=v_c,
            v_n_mps=v_n,
            v_b_dot_mps2=v_b_dot,
            n_b=n_b,
            v_cas_mps=max(0.0, float(y.v_cas_mps) + d_v),
            v_tas_mps=max(0.0, float(air[0])),
            v_gnd_mps=v_gnd,
            gamma_rad=math.atan2(-vn2, v_gnd) if v_t > 1e-6 else 0.0,
            chi_rad=math.atan2(vn1, vn0) if v_gnd > 1e-6 else psi,
            alpha_rad=float(air[1]),
            beta_rad=float(air[2]),
            altitude_m=alt,
            h_hat_m=max(0.0, float(y.h_hat_m) + alt - float(y.altitude_m)),
            on_ground=y.on_ground,
            phase=flight_phase(cp * vn0 + sp * vn1, 0.5 * (float(u[TILT.start]) + float(u[TILT.start + 1]))),
            actuators=y.actuators,
            # not sensed, passed on as they are: the FCS reads none of them, and a recorded
            # sensed state should not show still air or no power where there is
            wind_n_mps=y.wind_n_mps,
            power_kw=y.power_kw,
            energy_kwh=y.energy_kwh,
        )


def sensors_or_none(params: Mapping[str, Any], dt_s: float) -> Sensors | None:
    """A Sensors for ``params`` when ``sensors.enabled``, else None (nothing between plant and FCS)."""
    s = Sensors(params, dt_s)
    return s if s.enabled else None
