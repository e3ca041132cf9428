"""A synthetic hover-like effectiveness matrix for allocation tests (no flight model needed).

Eight propellers with vertical thrust lines (tilt 90 deg) at x = +-1.9 m, y = +-0.9, +-2.6 m, with
alternating rotation directions (reaction torque 0.05 N m per N), four elevons in the slipstream
(deflecting it fore/aft), an air brake acting on f_x. Columns: 8 thrusts, 4 elevons, air brake.
"""

import numpy as np

X = np.array([1.9] * 4 + [-1.9] * 4)
Y = np.array([-2.6, -0.9, 0.9, 2.6] * 2)
SPIN = np.array([1, -1, 1, -1, -1, 1, -1, 1], float)
LO = np.array([0.0] * 8 + [-0.5] * 4 + [0.0])
HI = np.array([1250.0] * 8 + [0.5] * 4 + [np.pi / 2])
RATE = np.array([5000.0] * 8 + [2.0] * 4 + [1.0])
NU_SCALE = np.array([7355.0, 7355.0, 4000.0, 4000.0, 4000.0])


def hover_effectiveness() -> np.ndarray:
    """d nu / d u, 5 x 13, nu = [f_x, f_z, m_x, m_y, m_z] (N, N m)."""
    B = np.zeros((5, 13))
    B[1, :8] = -1.0
    B[2, :8] = -Y
    B[3, :8] = X  # m_y = -x f_z = x T
    B[4, :8] = 0.05 * SPIN
    ye = np.array([-1.8, 1.8, -1.8, 1.8])
    B[0, 8:12] = -300.0
    B[4, 8:12] = 300.0 * ye
    B[3, 8:12] = -300.0 * 0.3
    B[0, 12] = -200.0
    return B
