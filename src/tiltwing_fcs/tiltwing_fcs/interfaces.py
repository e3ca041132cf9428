"""FilterOutput: the command filter's output and the controller's input (mirrors tiltwing_msgs/FcsCommand).

Control frame C (eq:vc): heading-aligned, x forward-horizontal, y right, z down. SI units, radians.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

# channel order of channel_mode: [v_x, v_y, v_z, phi, theta, psi]
CMD_VELOCITY, CMD_ACCELERATION, CMD_ANGLE, CMD_RATE = 0, 1, 2, 3


def _zeros(n: int):
    return lambda: np.zeros(n)


@dataclass
class FilterOutput:
    """Desired control-frame velocity and Euler angles (with rates) for the reference models."""

    t_s: float = 0.0  # simulation time, s
    v_c_d_mps: np.ndarray = field(default_factory=_zeros(3))  # desired v^C, m/s
    v_c_dot_d_mps2: np.ndarray = field(default_factory=_zeros(3))  # desired d v^C/dt (feed-forward), m/s^2
    euler_d_rad: np.ndarray = field(default_factory=_zeros(3))  # desired phi, theta, psi, rad
    euler_dot_d_radps: np.ndarray = field(default_factory=_zeros(3))  # desired Euler rates, rad/s
    channel_mode: list = field(default_factory=lambda: [CMD_VELOCITY] * 3 + [CMD_ANGLE] * 3)
    h_com_m: float = 0.0  # commanded altitude (up), m
    h_dot_com_mps: float = 0.0  # commanded climb rate (up), m/s
    psi_dot_c_radps: float = 0.0  # commanded turn rate (eq:phi_dot_turn), rad/s
    phase: int = 0  # tiltwing_common.phases value
    hat_funnel_eta: float = 1.0  # eta(h_HAT), [0, 1]
    stick_conditioned: np.ndarray = field(default_factory=_zeros(4))  # dx, dy, dz, dh after conditioning
    stick_released: bool = False  # inceptor stale, invalid or released
