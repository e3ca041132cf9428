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
from tiltwing_model.vehicle import Vehicle, vehicle_from_params, vehicle_schema

from tiltwing_common.params import Schema, find_params_dir, load_params_file

PREFIX = "model."
# the vehicle numbers of the onboard model, as parameters of the controller node
ONBOARD_MODEL_SCHEMA: Schema = vehicle_schema("controller", PREFIX)


def default_onboard_model_path() -> str:
    """params/onboard_model.yaml of the workspace (tiltwing_common.params.find_params_dir)."""
    return os.path.join(find_params_dir(), "onboard_model.yaml")


class OnboardModel:
    """Mass, inertia, effectiveness, limits and actuator step gains of one Vehicle (module doc).

    Builds its own ForceModel: a plant built from another Vehicle object shares nothing with it."""

    def __init__(self, vehicle: Vehicle) -> None:
        self.vehicle = vehicle
        self.mass_kg = float(vehicle.mass_kg)
        self.g_mps2 = float(vehicle.g_mps2)
        self.inertia_kgm2 = np.array(vehicle.inertia_kgm2, dtype=float)
        self._fm = ForceModel(vehicle)
        self._limits = actuator_limits(vehicle)

    @classmethod
    def from_params(cls, values: Mapping[str, Any]) -> OnboardModel:
        """From a flat mapping holding every ONBOARD_MODEL_SCHEMA key (``model.`` prefix), e.g. the
        controller node's validated parameters; other keys are ignored."""
        return cls(vehicle_from_params(values, PREFIX))

    @classmethod
    def from_file(cls, path: str | os.PathLike | None = None) -> OnboardModel:
        """From the ``controller`` section of a ROS parameter file (default params/onboard_model.yaml),
        validated against ONBOARD_MODEL_SCHEMA (ParamError names file, key and allowed range)."""
        values = load_params_file(default_onboard_model_path() if path is None else path, ONBOARD_MODEL_SCHEMA)
        return cls.from_params(values)

    def effectiveness(self, x, u_actual) -> tuple[np.ndarray, np.ndarray]:
        """(nu (5), B (5 x 15)) at state x (12) and actual actuators u (15)
        (tiltwing_model.effectiveness: no gravity, no gear)."""
        return self._fm.effectiveness(x, u_actual)

    def limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(lo, hi, rate_max), 15 each, N, rad, N/s, rad/s (copies)."""
        return tuple(a.copy() for a in self._limits)

    def step_gains(self, dt_s: float) -> np.ndarray:
        """Share 1 - exp(-dt/tau) of a commanded change each actuator delivers within dt_s (s)."""
        return actuator_step_gains(self.vehicle, dt_s)
