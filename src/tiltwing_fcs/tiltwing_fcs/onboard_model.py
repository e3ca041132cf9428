"""The flight controller's onboard model: what the NDI and the allocation know of the aircraft.

The hybrid NDI (sec:fdm, fig:cascade) needs the aircraft's mass, inertia and g, the pseudo-control
effectiveness nu(x, u), B = d nu / d u of the aero-propulsive model, the actuator limits and the
share of a commanded change each first-order actuator delivers within one step. OnboardModel
computes them with the aircraft model library (tiltwing_model) from its own Vehicle, built from
the ``model.`` parameters of the controller node (ONBOARD_MODEL_SCHEMA, params/onboard_model.yaml),
never from the plant's: by default the file holds the plant's values (a test checks they are
equal), so onboard model and plant differ only where the file makes them differ on purpose.

Frames and units: state x = [r^N, (phi, theta, psi), v^B, omega^B] (SI, rad); nu = [f_x, f_z, m_x,
m_y, m_z] in body axes (N, N m); u in the layout of tiltwing_common.actuator_layout.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from tiltwing_model.forces import ForceModel
from tiltwing_model.limits import actuator_limits, actuator_step_gains
from tiltwing_model.vehicle import VEHICLE_PARAMS, Vehicle, vehicle_schema

from tiltwing_common.actuator_layout import THRUST
from tiltwing_common.params import Param, Schema, find_params_dir, load_params_file

PREFIX = "model."
MISMATCH = "mismatch."
# mismatch factor -> the vehicle numbers (without the prefix) it scales
_FACTOR_KEYS = {
    "aero.cl_alpha": ("aero.cl_alpha_2d_per_rad",),
    "aero.cd0": ("aero.cd0",),
    "aero.cd90": ("aero.cd90",),
    "aero.cm0": ("aero.cm0",),
    "aero.elevon": ("aero.elevon_tau", "aero.elevon_cm_per_rad"),
    "fuselage_cda": ("fuselage.cda_m2",),
    "fin_cl_alpha": ("fin.cl_alpha_per_rad",),
}
# the factors and the CG offset that set the onboard model apart from its own vehicle numbers: a
# study of model mismatch changes these, not the numbers (apply_mismatch)
MISMATCH_PARAMS = [
    Param(MISMATCH + "mass", 1.0, 0.2, 5.0, "", "factor on the model's mass_kg"),
    Param(MISMATCH + "inertia", [1.0, 1.0, 1.0], 0.2, 5.0, "", "factors on jxx, jyy, jzz (jxz kept)", length=3),
    Param(
        MISMATCH + "cg_offset_m",
        [0.0, 0.0],
        -1.0,
        1.0,
        "m",
        "where the model places the CG relative to the aircraft's, body x (forward) and z (down): every "
        "x and z position of the model (wings, fin, air brake, gear) is measured from it",
        length=2,
    ),
    *(Param(MISMATCH + name, 1.0, 0.2, 5.0, "", "factor on " + ", ".join(keys)) for name, keys in _FACTOR_KEYS.items()),
    Param(
        MISMATCH + "thrust_effectiveness",
        1.0,
        0.2,
        5.0,
        "",
        "thrust the model believes a propeller gives per newton of its actuator state (the loads are "
        "evaluated at k T, B's thrust columns scaled by k)",
    ),
    Param(
        MISMATCH + "actuator_tau",
        [1.0, 1.0, 1.0, 1.0],
        0.2,
        5.0,
        "",
        "factors on the time constants act.thrust_tau_s, act.tilt_tau_s, act.elevon_tau_s, act.airbrake_tau_s",
        length=4,
    ),
]
# the vehicle numbers of the onboard model and the mismatch factors, as parameters of the controller node
ONBOARD_MODEL_SCHEMA: Schema = Schema("controller", vehicle_schema("controller", PREFIX).params + MISMATCH_PARAMS)
_X_KEYS = ("wing.front_x_m", "wing.rear_x_m", "fin.x_m", "airbrake.x_m", "gear.x_m")
_Z_KEYS = ("wing.front_z_m", "wing.rear_z_m", "fin.z_m", "airbrake.z_m", "gear.z_m")
_TAU_KEYS = ("act.thrust_tau_s", "act.tilt_tau_s", "act.elevon_tau_s", "act.airbrake_tau_s")


def apply_mismatch(vehicle_values: Mapping[str, Any], values: Mapping[str, Any]) -> dict[str, Any]:
    """The vehicle numbers (flat names, no prefix) with the ``mismatch.`` factors and CG offset of
    ``values`` applied (absent keys: no change). Returns a new dict; thrust_effectiveness is not a
    vehicle number (OnboardModel applies it)."""
    out = dict(vehicle_values)

    def get(name, default):
        return values.get(MISMATCH + name, default)

    out["mass_kg"] = out["mass_kg"] * float(get("mass", 1.0))
    for key, f in zip(("inertia.jxx_kgm2", "inertia.jyy_kgm2", "inertia.jzz_kgm2"), get("inertia", [1.0] * 3)):
        out[key] = out[key] * float(f)
    for name, keys in _FACTOR_KEYS.items():
        f = float(get(name, 1.0))
        for key in keys:
            out[key] = out[key] * f
    for key, f in zip(_TAU_KEYS, get("actuator_tau", [1.0] * 4)):
        out[key] = out[key] * float(f)
    dx, dz = (float(v) for v in get("cg_offset_m", [0.0, 0.0]))
    for keys, d in ((_X_KEYS, dx), (_Z_KEYS, dz)):
        for key in keys:
            v = out[key]
            out[key] = [float(a) - d for a in v] if isinstance(v, (list, tuple)) else float(v) - d
    return out


def default_onboard_model_path() -> str:
    """params/onboard_model.yaml of the workspace (tiltwing_common.params.find_params_dir)."""
    return os.path.join(find_params_dir(), "onboard_model.yaml")


class OnboardModel:
    """Mass, inertia, effectiveness, limits and actuator step gains of one Vehicle (module doc).

    Builds its own ForceModel: a plant built from another Vehicle object shares nothing with it."""

    def __init__(self, vehicle: Vehicle, thrust_effectiveness: float = 1.0) -> None:
        self.vehicle = vehicle
        self.thrust_effectiveness = float(thrust_effectiveness)
        self.mass_kg = float(vehicle.mass_kg)
        self.g_mps2 = float(vehicle.g_mps2)
        self.inertia_kgm2 = np.array(vehicle.inertia_kgm2, dtype=float)
        self._fm = ForceModel(vehicle)
        self._limits = actuator_limits(vehicle)

    @classmethod
    def from_params(cls, values: Mapping[str, Any]) -> OnboardModel:
        """From a flat mapping holding every vehicle key of ONBOARD_MODEL_SCHEMA (``model.`` prefix)
        and any of its ``mismatch.`` factors (absent: 1, no offset), e.g. the controller node's
        validated parameters; other keys are ignored."""
        numbers = apply_mismatch({p.name: values[PREFIX + p.name] for p in VEHICLE_PARAMS}, values)
        return cls(Vehicle(numbers), float(values.get(MISMATCH + "thrust_effectiveness", 1.0)))

    @classmethod
    def from_file(cls, path: str | os.PathLike | None = None) -> OnboardModel:
        """From the ``controller`` section of a ROS parameter file (default params/onboard_model.yaml),
        validated against ONBOARD_MODEL_SCHEMA (ParamError names file, key and allowed range)."""
        values = load_params_file(default_onboard_model_path() if path is None else path, ONBOARD_MODEL_SCHEMA)
        return cls.from_params(values)

    def effectiveness(self, x, u_actual) -> tuple[np.ndarray, np.ndarray]:
        """(nu (5), B (5 x 15)) at state x (12) and actual actuators u (15)
        (tiltwing_model.effectiveness: no gravity, no gear). With a thrust effectiveness k != 1
        the loads are those of the thrusts k T and B's thrust columns are scaled by k (chain rule)."""
        k = self.thrust_effectiveness
        if k == 1.0:
            return self._fm.effectiveness(x, u_actual)
        u = np.array(u_actual, float)
        u[THRUST] *= k
        nu, B = self._fm.effectiveness(x, u)
        B[:, THRUST] *= k
        return nu, B

    def limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(lo, hi, rate_max), 15 each, N, rad, N/s, rad/s (copies)."""
        return tuple(a.copy() for a in self._limits)

    def step_gains(self, dt_s: float) -> np.ndarray:
        """Share 1 - exp(-dt/tau) of a commanded change each actuator delivers within dt_s (s)."""
        return actuator_step_gains(self.vehicle, dt_s)
