"""AircraftOutputs: what the flight dynamics reports after each step (mirrors tiltwing_msgs/AircraftState).

Frames: N = North-East-Down, B = body (x forward, y right, z down), C = control frame (eq:vc).
All SI units and radians; vectors are numpy arrays of 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _zeros3() -> np.ndarray:
    return np.zeros(3)


@dataclass
class AircraftOutputs:
    """State and derived outputs of eq:sys6dof, eq:loadfactor and eq:vc at time t_s."""

    t_s: float = 0.0  # simulation time, s
    seq: int = 0  # step counter
    r_n_m: np.ndarray = field(default_factory=_zeros3)  # position in N, m
    euler_rad: np.ndarray = field(default_factory=_zeros3)  # phi, theta, psi (N to B), rad
    v_b_mps: np.ndarray = field(default_factory=_zeros3)  # velocity w.r.t. N in B, m/s
    omega_b_radps: np.ndarray = field(default_factory=_zeros3)  # angular rate in B, rad/s
    v_c_mps: np.ndarray = field(default_factory=_zeros3)  # velocity in C (eq:vc), m/s
    v_n_mps: np.ndarray = field(default_factory=_zeros3)  # velocity in N, m/s
    v_b_dot_mps2: np.ndarray = field(default_factory=_zeros3)  # d v^B / dt (eq:sys6dof_v), m/s^2
    n_b: np.ndarray = field(
        default_factory=_zeros3
    )  # load factor in B (eq:loadfactor, specific force; tiltwing_common.load_factor), g
    v_cas_mps: float = 0.0  # calibrated airspeed, m/s
    v_tas_mps: float = 0.0  # true airspeed, m/s
    v_gnd_mps: float = 0.0  # horizontal ground speed, m/s
    gamma_rad: float = 0.0  # flight-path angle, rad, + up
    chi_rad: float = 0.0  # flight-path course, rad
    alpha_rad: float = 0.0  # angle of attack, rad
    beta_rad: float = 0.0  # sideslip, rad
    altitude_m: float = 0.0  # -r^N_z, m
    h_hat_m: float = 0.0  # height above terrain of the gear, m
    on_ground: bool = True  # gear carries load
    phase: int = 0  # tiltwing_common.phases HOVER/TRANSITION/CRUISE
    actuators: np.ndarray = field(default_factory=lambda: np.zeros(15))  # actual u (tiltwing_common.actuator_layout)
    wind_n_mps: np.ndarray = field(
        default_factory=_zeros3
    )  # velocity of the air at the CG in N (steady + gust + turbulence), m/s; zeros in still air
    power_kw: float = 0.0  # electrical power drawn by the eight motors, kW
    energy_kwh: float = 0.0  # electrical energy drawn since the start, kWh
