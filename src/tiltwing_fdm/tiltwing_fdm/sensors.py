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
channels' rates. (The six channels step in one compiled kernel, tiltwing_fdm.kernels.sensors_step;
the noise is drawn from each Generator in blocks, the same sequence as one draw per sample.)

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

numpy and numba, no rclpy. Parameters: :data:`SENSORS_SCHEMA` (node ``fdm``, keys ``sensors.*``),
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
from tiltwing_common.frames import G_MPS2
from tiltwing_common.params import Param, Schema
from tiltwing_common.phases import flight_phase

from . import kernels as K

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


class Sensors:
    """The sensor model of the module docstring at plant step dt_s; params: SENSORS_SCHEMA values.

    The six channels step together in one compiled kernel (tiltwing_fdm.kernels.sensors_step)
    over preallocated arrays: ring buffers, hold registers, and per channel a block of
    BLOCK_SAMPLES samples' standard normal draws from its Generator, drawn again when used up. A
    Generator's standard_normal gives the same sequence whether drawn one sample (1 or 3 values)
    at a time or a block at once, so the noise is that of one draw per sample instant."""

    # last_vector: the numbers of the last sensed outputs in one array (tiltwing_fdm.kernels SEN_*,
    # fields SEN_FIELDS), the array their vectors are views of
    BLOCK_SAMPLES = 256  # samples of noise per block (3 values each; the altitude uses 1 per sample)

    def __init__(self, params: Mapping[str, Any], dt_s: float) -> None:
        full = SENSORS_SCHEMA.defaults()
        full.update(params)
        self.params = full
        self.dt_s = float(dt_s)
        self.enabled = bool(full[PREFIX + "enabled"])
        self.seed = int(full[PREFIX + "seed"])
        self.reset()
        if self.enabled:
            K.warm_up()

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
        nc = K.N_CH
        self._rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(self.seed).spawn(len(CHANNELS))]
        delays = [self.delay_steps(c.name) for c in CHANNELS]
        self._buf = np.zeros((nc, max(delays) + 1, 3))
        self._held = np.zeros((nc, 3))
        self._sb = np.zeros((nc, 6))  # sigma (3), bias (3) in SI
        self._rate = np.zeros(nc)
        self._ist = np.zeros(1 + 4 * nc, dtype=np.int64)
        self._ist[1 : 1 + nc] = delays
        self._ist[1 + nc : 1 + 2 * nc] = K.J_NONE
        self._noise = np.empty((nc, 3 * self.BLOCK_SAMPLES))
        self.last_vector = None
        self._yin = np.zeros(K.N_OUT)  # y's numbers in the layout of the outputs vector (sense)
        for c, spec in enumerate(CHANNELS):
            key = PREFIX + spec.name + "."
            sig, bias = [], []
            for part, unit, si, _, _ in spec.parts:
                sig.append(np.asarray(self.params[f"{key}{part}sigma_{unit}"], float) * si)
                bias.append(np.asarray(self.params[f"{key}{part}bias_{unit}"], float) * si)
            n = 1 if spec.name == "altitude" else 3
            self._sb[c, :n] = np.concatenate([np.atleast_1d(v) for v in sig])
            self._sb[c, 3 : 3 + n] = np.concatenate([np.atleast_1d(v) for v in bias])
            self._rate[c] = float(self.params[key + "rate_hz"])
            self._ist[1 + 3 * nc + c] = n
            self._draw(c)

    def _draw(self, c: int) -> None:
        """Channel c's next block of noise from its Generator, read from its start."""
        self._noise[c] = self._rngs[c].standard_normal(self._noise.shape[1])
        self._ist[1 + 2 * K.N_CH + c] = 0

    def sense(self, y: AircraftOutputs, outputs_vector: np.ndarray | None = None) -> AircraftOutputs:
        """The sensed outputs for the true outputs y of one plant step (module docstring); y
        itself when the sensors are off. Call once per plant step, in step order.
        ``outputs_vector``: y's numbers in one array where the caller has it
        (TiltwingModel.last_outputs_vector of the model whose outputs y are), read in place of
        y's fields."""
        if not self.enabled:
            return y
        o = outputs_vector
        if o is None:
            o = self._yin
            o[K.OUT_FIELDS["r_n_m"]] = y.r_n_m
            o[K.OUT_FIELDS["euler_rad"]] = y.euler_rad
            o[K.OUT_FIELDS["omega_b_radps"]] = y.omega_b_radps
            o[K.OUT_V_N] = y.v_n_mps
            o[K.OUT_N_B] = y.n_b
            o[24], o[25], o[29], o[30], o[31], o[32] = (
                y.v_cas_mps,
                y.v_tas_mps,
                y.alpha_rad,
                y.beta_rad,
                y.altitude_m,
                y.h_hat_m,
            )
        s, refill = K.sensors_step(
            self._buf, self._held, self._noise, self._sb, self._rate, self._ist, G_MPS2, float(y.t_s), o
        )
        if refill:
            for c in range(K.N_CH):
                if refill >> c & 1:
                    self._draw(c)
        v_cas, v_tas, v_t, _, _, alpha, beta, alt, h_hat = s[K.SEN_SCALARS].tolist()
        vn0, vn1, vn2 = s[K.SEN_V_N].tolist()
        v_gnd = math.hypot(vn0, vn1)
        gamma = math.atan2(-vn2, v_gnd) if v_t > 1e-6 else 0.0
        chi = math.atan2(vn1, vn0) if v_gnd > 1e-6 else float(s[K.SEN_EULER.start + 2])
        s[24 + 2], s[24 + 3], s[24 + 4] = v_gnd, gamma, chi
        self.last_vector = s
        u = y.actuators
        return AircraftOutputs(
            t_s=y.t_s,
            seq=y.seq,
            r_n_m=s[K.SEN_R_N],
            euler_rad=s[K.SEN_EULER],
            v_b_mps=s[K.SEN_V_B],
            omega_b_radps=s[K.SEN_OMEGA],
            v_c_mps=s[K.SEN_V_C],
            v_n_mps=s[K.SEN_V_N],
            v_b_dot_mps2=s[K.SEN_V_B_DOT],
            n_b=s[K.SEN_N_B],
            v_cas_mps=v_cas,
            v_tas_mps=v_tas,
            v_gnd_mps=v_gnd,
            gamma_rad=gamma,
            chi_rad=chi,
            alpha_rad=alpha,
            beta_rad=beta,
            altitude_m=alt,
            h_hat_m=h_hat,
            on_ground=y.on_ground,
            phase=flight_phase(float(s[K.SEN_V_C.start]), 0.5 * (float(u[TILT.start]) + float(u[TILT.start + 1]))),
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
