"""The load factor n^B (eq:loadfactor).

    n^B = ( dv^B/dt + omega^B x v^B - g^B ) / g,      g^B = R_BN (0, 0, g)

in the body frame B (x forward, y right, z down), in units of g; dv^B/dt is the derivative of the
body-axis components of v^B (the left-hand side of eq:sys6dof_v), omega^B the body rate (rad/s),
v^B the velocity w.r.t. N in B (m/s). eq:loadfactor of the paper writes n^B = (dv^B/dt - g^B)/g
with d/dt in the inertial sense: the acceleration of the centre of gravity w.r.t. N, resolved in
B, which is the body-frame derivative plus omega^B x v^B. With eq:sys6dof_v this is f^B/(m g),
the specific force an accelerometer at the centre of gravity (and the pilot) feels:
* at rest or in steady level flight n^B = (0, 0, -1) (FRD: z down, the lift/thrust holding the
  aircraft up points up);
* in a steady coordinated level turn at bank phi, n^B = (0, 0, -1/cos phi): no lateral part
  (what the paper's turn coordination assumes there);
* in a steady wings-level pull-up at speed V and pitch rate q, n^B_z = -(1 + V q / g) at the
  bottom of the loop.
The body-frame derivative alone would report n^B_y = -sin(phi) in a coordinated turn.

g is tiltwing_common.frames.G_MPS2, the g of the paper's nomenclature (9.81 m/s^2): the unit of
n^B (1 g) and the gravitational acceleration of the flight dynamics and control laws alike. (The
ISA of tiltwing_model.atmosphere keeps its own defining constant g_0 = 9.80665 m/s^2 of the
barometric formula, which is part of the atmosphere's definition, not a load factor.)

Pure numpy; every function takes single vectors (3,) or stacks (N, 3).
"""

from __future__ import annotations

import math

import numpy as np

from .frames import G_MPS2


def _cross(a, b) -> np.ndarray:
    """a x b for (3,) or (N, 3) (np.cross costs ten times more on single vectors)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.stack(
        (
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ),
        axis=-1,
    )


def gravity_b(euler_rad, g_mps2: float = G_MPS2) -> np.ndarray:
    """g^B = R_BN (0, 0, g) in m/s^2 from the Euler angles (phi, theta, psi; rad), (3,) or (N, 3)."""
    e = np.asarray(euler_rad, dtype=float)
    phi, th = e[..., 0], e[..., 1]
    return g_mps2 * np.stack((-np.sin(th), np.sin(phi) * np.cos(th), np.cos(phi) * np.cos(th)), axis=-1)


def load_factor_b(v_b_dot_mps2, omega_b_radps, v_b_mps, euler_rad, g_mps2: float = G_MPS2) -> np.ndarray:
    """n^B of eq:loadfactor (module docstring), in g: (dv^B/dt + omega^B x v^B - g^B) / g."""
    a = np.asarray(v_b_dot_mps2, float) + _cross(omega_b_radps, v_b_mps)
    return (a - gravity_b(euler_rad, g_mps2)) / g_mps2


def v_b_dot_from_load_factor(n_b, omega_b_radps, v_b_mps, euler_rad, g_mps2: float = G_MPS2) -> np.ndarray:
    """dv^B/dt (body-frame derivative, m/s^2) from n^B (g): the inverse of load_factor_b,
    g n^B + g^B - omega^B x v^B. Single vectors take a plain-float path (the state message
    conversion calls this once per received message)."""
    if np.ndim(n_b) == 1:
        nx, ny, nz = np.asarray(n_b, float).tolist()
        p, q, r = np.asarray(omega_b_radps, float).tolist()
        u, v, w = np.asarray(v_b_mps, float).tolist()
        phi, th = np.asarray(euler_rad, float).tolist()[:2]
        ct = math.cos(th)
        return np.array(
            (
                g_mps2 * (nx - math.sin(th)) - (q * w - r * v),
                g_mps2 * (ny + math.sin(phi) * ct) - (r * u - p * w),
                g_mps2 * (nz + math.cos(phi) * ct) - (p * v - q * u),
            )
        )
    return g_mps2 * np.asarray(n_b, float) + gravity_b(euler_rad, g_mps2) - _cross(omega_b_radps, v_b_mps)
