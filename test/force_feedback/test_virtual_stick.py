"""Virtual active stick (Force-Feedback subsection of sec:pilotcontrol) against the analytic
second-order responses of its mass-spring-damper model."""

import math

import pytest

from force_feedback.hand import MODE_FORCE, MODE_POSITION, HandInput
from force_feedback.virtual_stick import VirtualStick, heave_switch

M, KMAX, R0 = 0.2, 40.0, 0.25
BASE = {
    "stick.mass_kg": M,
    "stick.stiffness_max_n": KMAX,
    "cue.base_resistance": R0,
    "stick.grip_stiffness_n": 400.0,
    "stick.grip_damping_ratio": 0.7,
}


def released_response(t, x0, d0, k, zeta):
    """Free response of m x'' + c x' + k (x - d0) = 0 from rest at x0 (textbook forms)."""
    wn = math.sqrt(k / M)
    e0 = x0 - d0
    if zeta < 1.0:
        wd = wn * math.sqrt(1 - zeta**2)
        return d0 + e0 * math.exp(-zeta * wn * t) * (
            math.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * math.sin(wd * t)
        )
    if zeta == 1.0:
        return d0 + e0 * (1 + wn * t) * math.exp(-wn * t)
    s1 = -wn * (zeta - math.sqrt(zeta**2 - 1))
    s2 = -wn * (zeta + math.sqrt(zeta**2 - 1))
    return d0 + e0 * (s2 * math.exp(s1 * t) - s1 * math.exp(s2 * t)) / (s2 - s1)


@pytest.mark.parametrize("zeta", [0.2, 0.7, 1.0, 1.5])
@pytest.mark.parametrize("rate_hz", [100, 400])
def test_hand_off_returns_to_zero_point_with_given_damping(zeta, rate_hz):
    resistance = 0.6
    k = KMAX * (R0 + (1 - R0) * resistance)
    stick = VirtualStick({**BASE, "stick.damping_ratio": zeta}, dt_s=1.0 / rate_hz)
    stick.reset([0.9, -0.5, 0.0])
    d0 = [0.3, 0.1, 0.0]
    worst = 0.0
    for n in range(1, 3 * rate_hz + 1):
        out = stick.step(HandInput.off(), d0, [resistance] * 3)
        t = n / rate_hz
        worst = max(
            worst,
            abs(out.deflection[0] - released_response(t, 0.9, 0.3, k, zeta)),
            abs(out.deflection[1] - released_response(t, -0.5, 0.1, k, zeta)),
        )
        assert out.felt_force_n == [0.0, 0.0, 0.0] and out.hand_on is False
    assert worst < 1e-9
    for _ in range(10 * rate_hz):
        out = stick.step(HandInput.off(), d0, [resistance] * 3)
    assert out.deflection[0] == pytest.approx(0.3, abs=1e-6)


def test_released_overshoot_matches_damping_ratio():
    zeta = 0.3
    stick = VirtualStick({**BASE, "stick.damping_ratio": zeta}, dt_s=0.0025)
    stick.reset([1.0, 0.0, 0.0])
    xs = [stick.step(HandInput.off(), [0.0, 0, 0], [0.0] * 3).deflection[0] for _ in range(2000)]
    overshoot = -min(xs) / 1.0
    assert overshoot == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-3)


def test_hand_holding_position_against_a_ramping_zero_point():
    """m x'' + (c + c_g) x' + (k + k_g) x = k delta_0(t) + k_g p with delta_0 = a t: after the
    transient x = (k a t + k_g p)/K - C k a / K^2 and the felt force is k_g (p - x) - c_g x'."""
    zeta, zeta_g, k_g, a, p = 0.7, 0.7, 400.0, 0.2, 0.5
    dt = 0.0025
    stick = VirtualStick(
        {**BASE, "stick.damping_ratio": zeta, "stick.grip_damping_ratio": zeta_g, "stick.grip_stiffness_n": k_g},
        dt_s=dt,
    )
    k = KMAX * R0  # R = 0: base resistance only
    c, c_g = 2 * zeta * math.sqrt(k * M), 2 * zeta_g * math.sqrt(k_g * M)
    big_k, big_c = k + k_g, c + c_g
    hand = HandInput(hand_on=True, mode=[MODE_POSITION] * 3, position=[p, 0.0, 0.0])
    stick.reset([p, 0, 0])
    n = int(3.0 / dt)
    for i in range(n):
        # zero-order hold: delta_0 over step i is its value at the step's midpoint
        out = stick.step(hand, [a * (i + 0.5) * dt, 0.0, 0.0], [0.0] * 3)
    t = n * dt
    x_exp = (k * a * t + k_g * p) / big_k - big_c * k * a / big_k**2
    assert out.deflection[0] == pytest.approx(x_exp, abs=1e-5)
    # the staircase (zero-order-hold) input leaves a ripple of about 0.1 % on the sampled rate
    assert out.rate_per_s[0] == pytest.approx(k * a / big_k, rel=5e-3)
    assert out.felt_force_n[0] == pytest.approx(k_g * (p - x_exp) - c_g * k * a / big_k, abs=2e-3)
    # the hand feels the spring pulling towards the zero point: felt force = k (x - delta_0) + c x'
    assert out.felt_force_n[0] == pytest.approx(k * (x_exp - a * t) + c * k * a / big_k, abs=2e-3)


def test_force_mode_static_deflection_follows_resistance_and_stops_hold():
    for r, expect in ((0.0, 0.1 + 5.0 / (KMAX * R0)), (1.0, 0.1 + 5.0 / KMAX)):
        stick = VirtualStick({**BASE, "stick.damping_ratio": 1.0}, dt_s=0.01)
        hand = HandInput(hand_on=True, mode=[MODE_FORCE] * 3, force_n=[5.0, 0.0, 0.0])
        for _ in range(1000):
            out = stick.step(hand, [0.1, 0.0, 0.0], [r, 0.0, 0.0])
        assert out.deflection[0] == pytest.approx(expect, abs=1e-6)
        assert out.felt_force_n[0] == 5.0
    hand = HandInput(hand_on=True, mode=[MODE_FORCE] * 3, force_n=[0.0, -500.0, 0.0])
    for _ in range(200):
        out = stick.step(hand, [0.0] * 3, [0.0] * 3)
        assert -1.0 <= out.deflection[1] <= 1.0
    assert out.deflection[1] == -1.0 and out.rate_per_s[1] == 0.0


def test_very_stiff_grip_stays_stable_and_holds_the_equilibrium():
    stick = VirtualStick({**BASE, "stick.grip_stiffness_n": 1e7, "stick.grip_damping_ratio": 0.0}, dt_s=0.01)
    hand = HandInput.holding(0.4, -0.2, 0.1)
    for _ in range(400):
        out = stick.step(hand, [0.0] * 3, [1.0] * 3)
        assert all(abs(d) <= 1.0 for d in out.deflection)
    k = KMAX
    assert out.deflection[0] == pytest.approx(1e7 * 0.4 / (k + 1e7), abs=1e-3)


def test_heave_switch_three_positions_no_feedback():
    assert [heave_switch(v) for v in (-1.0, -0.6, -0.4, 0.0, 0.4, 0.5, 1.0)] == [-1, -1, 0, 0, 0, 1, 1]
    stick = VirtualStick(BASE, dt_s=0.01)
    out = stick.step(HandInput.off(dh=0.9), [1.0, 1.0, 0.0], [1.0] * 3)
    assert out.dh == 1.0  # latching switch: independent of cue and hand-off


def test_bad_hand_input_is_rejected_with_a_named_field():
    stick = VirtualStick(BASE, dt_s=0.01)
    with pytest.raises(ValueError, match=r"position\[1\]"):
        stick.step(HandInput(hand_on=True, mode=[1, 1, 1], position=[0.0, float("nan"), 0.0]), [0.0] * 3, [0.0] * 3)
    with pytest.raises(ValueError, match="mode"):
        stick.step(HandInput(hand_on=True, mode=[3, 1, 1]), [0.0] * 3, [0.0] * 3)
    with pytest.raises(ValueError, match="dt_s"):
        VirtualStick(BASE, dt_s=0.0)
