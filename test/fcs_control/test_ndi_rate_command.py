"""Angular-rate loop of the hybrid NDI (ndi.euler_accel_command): the PD on the Euler reference
written as a cascade with a bounded rate command (tab:Vars RC), against hand-derived values."""
import math

import pytest

from tiltwing_fcs.ndi import euler_accel_command

K_P, K_D = [16.0, 16.0, 6.0], [7.0, 7.0, 4.5]
R_MAX = [math.radians(30.0), math.radians(4.5), math.radians(14.5)]


def test_unclipped_cascade_equals_the_plain_pd():
    """Small errors: Theta_ddot_ref + K_d (Theta_dot_ref - Theta_dot) + K_p (Theta_ref - Theta)."""
    sd, sdd, err, ed = [0.01, -0.02, 0.05], [0.1, 0.0, -0.05], [0.002, -0.001, 0.01], [0.0, 0.01, 0.04]
    got = euler_accel_command(sd, sdd, err, ed, K_P, K_D, R_MAX)
    want = [sdd[i] + K_D[i] * (sd[i] - ed[i]) + K_P[i] * err[i] for i in range(3)]
    assert got == pytest.approx(want, rel=1e-12, abs=1e-15)


def test_large_pitch_error_commands_at_most_the_rate_bound():
    """Pitch 2 deg above its reference, reference at rest, aircraft still: the plain PD asks
    K_p 2 deg = 32 deg/s^2 towards it, which with K_d 7/s drives the pitch rate up to
    K_p/K_d 2 deg = 4.6 deg/s; the cascade bounds the rate command at 4.5 deg/s, and once the
    aircraft pitches at the bound it asks for no more acceleration."""
    err = [0.0, math.radians(-2.0), 0.0]
    still = euler_accel_command([0.0] * 3, [0.0] * 3, err, [0.0] * 3, K_P, K_D, R_MAX)
    assert still[1] == pytest.approx(-K_D[1] * R_MAX[1], rel=1e-12)
    at_bound = euler_accel_command([0.0] * 3, [0.0] * 3, err, [0.0, -R_MAX[1], 0.0], K_P, K_D, R_MAX)
    assert at_bound[1] == pytest.approx(0.0, abs=1e-15)
    faster = euler_accel_command([0.0] * 3, [0.0] * 3, err, [0.0, -math.radians(5.5), 0.0], K_P, K_D, R_MAX)
    assert faster[1] == pytest.approx(K_D[1] * math.radians(1.0), rel=1e-12)      # brakes back to 4.5


def test_axis_without_rate_gain_keeps_the_plain_form():
    got = euler_accel_command([0.0] * 3, [0.0] * 3, [0.1, 0.1, 0.1], [0.0] * 3, [4.0] * 3, [0.0] * 3, R_MAX)
    assert got == pytest.approx([0.4] * 3, rel=1e-12)
