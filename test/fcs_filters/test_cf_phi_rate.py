"""phi_dot_d from phi_d through the derivative filter s / (tau s + 1) (limits.phi_dot_tau_s,
CommandFilter._phi_rate), against hand-derived values:

* a ramp of phi_d gives its slope exactly once the filter has settled (y_k = (phi_k - x_{k-1}) a / dt
  with x_k = x_{k-1} + a (phi_k - x_{k-1}): in steady state phi_k - x_{k-1} = r dt / a);
* a step decays by exp(-dt / tau) per step;
* tau = 0 is the difference quotient (phi_k - phi_{k-1}) / dt;
* white noise of std s on phi_d (the TRC's answer to the noise of the measured v^C_y) comes out
  with std (a / dt) s sqrt(2 / (2 - a)), a / sqrt(2 - a) of the difference quotient's s sqrt(2) / dt:
  0.069 at tau = 0.1 s, dt = 0.01 s (x is white noise low-passed, variance s^2 a / (2 - a),
  independent of phi_k).
"""

import math

import numpy as np
import pytest

from tiltwing_fcs.command_filter import CommandFilter

DT = 0.01


def rate_filter(tau):
    f = CommandFilter(params={"limits.phi_dot_tau_s": tau}, dt_s=DT)
    assert f._phi_rate(0.0, DT) == 0.0  # first step after a reset: no rate
    return f


def test_ramp_gives_its_slope_and_a_step_decays_with_tau():
    tau, r = 0.1, 0.2  # s, rad/s
    f = rate_filter(tau)
    ys = [f._phi_rate(r * DT * k, DT) for k in range(1, 301)]
    assert ys[-1] == pytest.approx(r, rel=1e-9)  # 30 tau: the transient exp(-30) is gone
    g = rate_filter(tau)
    a = 1.0 - math.exp(-DT / tau)
    y = [g._phi_rate(0.1, DT) for _ in range(20)]
    assert y[0] == pytest.approx(0.1 * a / DT, rel=1e-12)
    for k in range(1, 20):
        assert y[k] == pytest.approx(y[k - 1] * math.exp(-DT / tau), rel=1e-9)


def test_zero_tau_is_the_difference_quotient():
    f = rate_filter(0.0)
    phis = [0.01, 0.05, 0.02, -0.03]
    prev = 0.0
    for p in phis:
        assert f._phi_rate(p, DT) == pytest.approx((p - prev) / DT, rel=1e-12)
        prev = p


def test_white_noise_is_attenuated_as_derived():
    tau, s = 0.1, 4.4e-4  # s; rad, the phi_d step noise the shipped sensors gave in hover
    noise = np.random.default_rng(11).normal(0.0, s, 200_000)
    f = rate_filter(tau)
    y = np.array([f._phi_rate(float(v), DT) for v in noise])[100:]
    a = 1.0 - math.exp(-DT / tau)
    expected = a / DT * s * math.sqrt(2.0 / (2.0 - a))
    # the sample std of 2e5 correlated samples: a few tenths of a percent; 3 % band
    assert np.std(y) == pytest.approx(expected, rel=0.03)
    assert expected / (s * math.sqrt(2.0) / DT) == pytest.approx(0.069, abs=0.001)
