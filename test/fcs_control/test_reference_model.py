"""Reference models (sec:refmodel, eq:pt2_filter): step response, limits, derivative consistency."""

import math

import numpy as np
import pytest

from tiltwing_common.frames import G_MPS2
from tiltwing_fcs.reference_model import InnerReference, LimitedSecondOrder, coordination_rate

BIG = 1e9


def unlimited(omega, zeta, dt):
    return LimitedSecondOrder([omega], [zeta], dt, -BIG, BIG, -BIG, BIG, -BIG, BIG)


def pt2_step(t, omega, zeta):
    """Analytic unit-step response of eq:pt2_filter for zeta < 1."""
    wd = omega * math.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))


@pytest.mark.parametrize("omega,zeta", [(2.0, 0.7), (0.8, 0.4), (5.0, 0.9)])
def test_step_response_matches_pt2(omega, zeta):
    dt = 1e-3
    rm = unlimited(omega, zeta, dt)
    n = int(round(8.0 / omega / dt))
    y = np.array([rm.step([1.0]).sigma[0] for _ in range(n)])
    t = np.arange(n) * dt
    assert np.max(np.abs(y - pt2_step(t, omega, zeta))) < 2e-3
    # overshoot of a second-order system: exp(-pi zeta / sqrt(1 - zeta^2))
    assert y.max() - 1.0 == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), abs=2e-3)


def test_critically_damped_step_has_no_overshoot_and_rise_time():
    dt = 1e-3
    omega = 3.0
    rm = unlimited(omega, 1.0, dt)
    y = np.array([rm.step([1.0]).sigma[0] for _ in range(4000)])
    t = np.arange(4000) * dt
    assert y.max() <= 1.0 + 1e-9
    np.testing.assert_allclose(y, 1.0 - (1.0 + omega * t) * np.exp(-omega * t), atol=2e-3)


def test_rate_and_acceleration_limits_hold_and_are_reached():
    dt = 0.01
    rm = LimitedSecondOrder([2.0], [0.8], dt, -5.0, 55.0, -2.5, 5.0, -5.0, 5.0)
    outs = [rm.step([50.0]) for _ in range(2000)]
    rate = np.array([o.sigma_dot[0] for o in outs])
    acc = np.array([o.sigma_ddot[0] for o in outs])
    assert rate.max() <= 5.0 + 1e-12 and rate.min() >= -2.5 - 1e-12
    assert np.abs(acc).max() <= 5.0 + 1e-12
    assert rate.max() == pytest.approx(5.0)  # the rate limit is active on a big step
    assert acc.max() == pytest.approx(5.0)
    assert outs[-1].sigma[0] == pytest.approx(50.0, abs=1e-3)
    # desired beyond the value bound: clipped to hi
    rm.reset([0.0])
    for _ in range(3000):
        o = rm.step([80.0])
    assert o.sigma[0] == pytest.approx(55.0, abs=1e-3)


def test_derivatives_match_finite_differences():
    dt = 0.01
    rm = LimitedSecondOrder([1.5, 3.0], [0.7, 1.0], dt, -1.0, 1.0, -0.6, 0.6, -2.0, 2.0)
    rng = np.random.default_rng(3)
    sig_d = np.repeat(rng.uniform(-1.2, 1.2, (20, 2)), 40, axis=0)
    hedge = np.where(np.arange(800)[:, None] % 200 < 50, 0.3, 0.0) * np.ones((1, 2))
    outs = [rm.step(sig_d[k], 0.0, hedge[k]) for k in range(800)]
    s = np.array([o.sigma for o in outs])
    sd = np.array([o.sigma_dot for o in outs])
    sdd = np.array([o.sigma_ddot for o in outs])
    # forward differences equal the step's mean rate and the held acceleration exactly
    np.testing.assert_allclose((s[1:] - s[:-1]) / dt, 0.5 * (sd[1:] + sd[:-1]), atol=1e-9)
    np.testing.assert_allclose((sd[1:] - sd[:-1]) / dt, sdd[:-1], atol=1e-9)
    # central difference of sigma against sigma_dot (second-order accurate)
    np.testing.assert_allclose((s[2:] - s[:-2]) / (2 * dt), sd[1:-1], atol=2.0 * dt)


def test_hedging_slows_the_reference():
    dt = 0.01
    a = unlimited(2.0, 0.7, dt)
    b = unlimited(2.0, 0.7, dt)
    for _ in range(100):
        ya = a.step([1.0]).sigma[0]
        yb = b.step([1.0], 0.0, [0.5]).sigma[0]
    # a constant hedge h lowers the response by the integral of h through 1/s^2 (minus feedback)
    assert yb < ya - 0.05


def test_rate_feedforward_removes_ramp_lag():
    dt = 0.01
    rm = unlimited(1.0, 0.9, dt)
    for k in range(3000):
        o = rm.step([0.5 * k * dt], 0.5)
    assert o.sigma[0] == pytest.approx(0.5 * 2999 * dt, abs=1e-3)


def test_turn_coordination_rate():
    phi = math.radians(20.0)
    assert coordination_rate(phi, 50.0, 10.0, 20.0) == pytest.approx(G_MPS2 * math.tan(phi) / 50.0)
    assert coordination_rate(phi, 5.0, 10.0, 20.0) == 0.0  # hover: roll means sideward motion
    assert coordination_rate(phi, 15.0, 10.0, 20.0) == pytest.approx(0.5 * G_MPS2 * math.tan(phi) / 15.0)
    assert coordination_rate(phi, -3.0, 10.0, 20.0) == 0.0


def test_inner_reference_turns_heading_with_roll_in_cruise():
    dt = 0.01
    big = dict(lo=-BIG, hi=BIG, rate_lo=-BIG, rate_hi=BIG, acc_lo=-BIG, acc_hi=BIG)
    ref = InnerReference(
        dt,
        dict(omega_rad_s=[1.0] * 3, zeta=[1.0] * 3, **big),
        dict(omega_rad_s=[3.0] * 3, zeta=[1.0] * 3, **big),
        10.0,
        20.0,
    )
    ref.reset([50.0, 0.0, 0.0], [0.0, 0.0, 3.0])
    phi = math.radians(15.0)
    for _ in range(1000):
        v, e = ref.step([50.0, 0, 0], np.zeros(3), [phi, 0.0, 3.0], np.zeros(3), np.zeros(6))
    rate = G_MPS2 * math.tan(phi) / 50.0
    assert e.sigma_dot[2] == pytest.approx(rate, rel=1e-3)
    # heading passed +pi without a jump back (psi_d is unwrapped, psi_ref grows continuously)
    assert e.sigma[2] > 3.0 + 0.8 * rate * 10.0


def test_euler_kinematics_inverse_and_derivative():
    from tiltwing_fcs.ndi import euler_rate_matrix, euler_rate_matrix_dot, euler_rate_matrix_inv

    phi, th, pd, td = 0.3, -0.4, 0.2, -0.1
    np.testing.assert_allclose(euler_rate_matrix_inv(phi, th) @ euler_rate_matrix(phi, th), np.eye(3), atol=1e-12)
    h = 1e-6
    fd = (euler_rate_matrix(phi + pd * h, th + td * h) - euler_rate_matrix(phi - pd * h, th - td * h)) / (2 * h)
    np.testing.assert_allclose(euler_rate_matrix_dot(phi, th, pd, td), fd, atol=1e-7)


def test_required_specific_force_in_hover_and_turn():
    from tiltwing_fcs.ndi import required_specific_force_b

    g = 9.80665
    # level hover, no acceleration: the body must push up with 1 g
    np.testing.assert_allclose(
        required_specific_force_b(np.zeros(3), np.zeros(3), 0.0, 0.0, 0.0, g), [0.0, 0.0, -g], atol=1e-12
    )
    # steady coordinated turn at bank phi: centripetal psi_dot v in C-y, total along body -z only
    phi, v = 0.3, 40.0
    psi_dot = g * math.tan(phi) / v
    s_b = required_specific_force_b(np.zeros(3), np.array([v, 0.0, 0.0]), psi_dot, phi, 0.0, g)
    np.testing.assert_allclose(s_b[:2], [0.0, 0.0], atol=1e-12)
    assert s_b[2] == pytest.approx(-g / math.cos(phi))


def test_rate_hedge_slows_the_reference_but_never_breaks_its_rate_bounds():
    dt = 0.01
    rm = LimitedSecondOrder([1.0], [0.9], dt, -5.0, 55.0, -2.5, 5.0, -5.0, 5.0)
    rm.reset([40.0])
    prev = 40.0
    for k in range(600):
        o = rm.step([0.0], 0.0, 0.0, [1.5 if k % 100 < 50 else -1.5])
        assert -2.5 - 1e-12 <= o.sigma_dot[0] <= 5.0 + 1e-12
        assert -2.5 * dt - 1e-12 <= rm.sigma[0] - prev <= 5.0 * dt + 1e-12
        prev = rm.sigma[0]
    free = LimitedSecondOrder([1.0], [0.9], dt, -5.0, 55.0, -2.5, 5.0, -5.0, 5.0)
    free.reset([40.0])
    hedged = LimitedSecondOrder([1.0], [0.9], dt, -5.0, 55.0, -2.5, 5.0, -5.0, 5.0)
    hedged.reset([40.0])
    for _ in range(200):
        free.step([0.0])
        hedged.step([0.0], 0.0, 0.0, [-1.0])  # the aircraft decelerates 1 m/s^2 less
    assert hedged.sigma[0] > free.sigma[0] + 1.0


def test_first_steps_equal_the_hand_derived_recurrence():
    """The discrete law of the module docstring, unlimited, from rest, unit step: outputs of the
    first three steps derived by hand (acceleration held over the step, trapezoidal position)."""
    omega, zeta, dt = 2.0, 0.7, 0.01
    rm = unlimited(omega, zeta, dt)
    k_r, k_a = omega / (2 * zeta), 2 * zeta * omega
    s, sd, expected = 0.0, 0.0, []
    for _ in range(3):
        acc = k_a * (k_r * (1.0 - s) - sd)
        expected.append((s, sd, acc))
        s, sd = s + (sd + 0.5 * acc * dt) * dt, sd + acc * dt
    assert expected[0][2] == pytest.approx(omega**2, rel=1e-12)  # first step: omega_0^2
    for want in expected:
        o = rm.step(1.0)
        np.testing.assert_allclose([o.sigma[0], o.sigma_dot[0], o.sigma_ddot[0]], want, rtol=1e-12, atol=1e-15)


def test_value_bound_is_not_overshot_when_the_feed_forward_pushes_at_the_rate_limit():
    """sigma_d ramps past hi with its feed-forward at the rate limit (full forward stick into
    V_max): the reference brakes within its acceleration bound and stops at hi, not beyond it
    (before, it ran 1.1 m/s through hi=69 m/s: 5 m/s^2 take 1 s to brake at 5 m/s^3)."""
    dt = 0.01
    rm = LimitedSecondOrder([1.2], [0.9], dt, -4.5, 69.0, -2.5, 5.0, -5.0, 5.0)
    rm.reset([50.0])
    outs = [rm.step([50.0 + 5.0 * k * dt], [5.0]) for k in range(1500)]
    s = np.array([o.sigma[0] for o in outs])
    acc = np.array([o.sigma_ddot[0] for o in outs])
    assert s.max() <= 69.0
    assert s[-1] == pytest.approx(69.0, abs=0.01)
    assert np.abs(acc).max() <= 5.0 + 1e-9
    # the same towards lo, with the hedge pushing outwards as well (the aircraft lags behind)
    rm.reset([0.0])
    for k in range(1500):
        o = rm.step([-2.5 * k * dt], [-2.5], 0.0, [1.0])
        assert o.sigma[0] >= -4.5 and o.sigma_dot[0] >= -2.5 - 1e-12
    assert rm.sigma[0] >= -4.5


@pytest.mark.parametrize("target_deg", [44.0, 80.0])
def test_acceleration_limited_step_towards_the_bound_does_not_pass_it(target_deg):
    """A 0 -> 44 deg roll step and one beyond the 45 deg bound with the 10 deg/s^2 bound active:
    the reference stays inside 45 deg (an acceleration-limited rate loop overshoots its target:
    at the bound the braking rate holds it), within the acceleration bound."""
    d2r = math.pi / 180.0
    rm = LimitedSecondOrder([2.5], [0.9], 0.01, -45 * d2r, 45 * d2r, -30 * d2r, 30 * d2r, -10 * d2r, 10 * d2r)
    outs = [rm.step([target_deg * d2r]) for _ in range(1500)]
    s = np.array([o.sigma[0] for o in outs]) / d2r
    acc = np.array([o.sigma_ddot[0] for o in outs]) / d2r
    assert s.max() <= 45.0
    assert s[-1] == pytest.approx(min(target_deg, 45.0), abs=0.05)
    assert np.abs(acc).max() <= 10.0 + 1e-9


def test_heading_reference_rate_with_turn_coordination_stays_in_its_bound():
    """35 deg of roll at 20 m/s coordinate to g tan(phi)/v = 19.7 deg/s, above the 14.5 deg/s
    psi rate bound: the heading reference (model plus psi_coord) moves at the bound, no faster."""
    dt, d2r = 0.01, math.pi / 180.0
    big = dict(lo=-BIG, hi=BIG, rate_lo=-BIG, rate_hi=BIG, acc_lo=-BIG, acc_hi=BIG)
    r_max = 14.5 * d2r
    ang = dict(
        omega_rad_s=[2.5, 2.0, 1.5],
        zeta=[0.9] * 3,
        lo=-BIG,
        hi=BIG,
        rate_lo=-r_max,
        rate_hi=r_max,
        acc_lo=-BIG,
        acc_hi=BIG,
    )
    ref = InnerReference(dt, dict(omega_rad_s=[1.0] * 3, zeta=[1.0] * 3, **big), ang, 10.0, 20.0)
    ref.reset([20.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    phi = 35 * d2r
    assert G_MPS2 * math.tan(phi) / 20.0 > r_max
    rates, psi = [], []
    for k in range(800):
        v, e = ref.step([20.0, 0, 0], np.zeros(3), [phi, 0.0, 0.1 * k * dt], [0.0, 0.0, 0.1], np.zeros(6))
        rates.append(e.sigma_dot[2])
        psi.append(e.sigma[2])
    assert max(np.abs(rates)) <= r_max + 1e-12
    assert rates[-1] == pytest.approx(r_max, rel=1e-9)
    assert (psi[-1] - psi[-2]) / dt <= r_max + 1e-5  # trapezoidal step of the model part


def test_roll_reference_is_bounded_to_the_bank_of_the_fastest_coordinated_turn():
    """At 20 m/s (coordination fully on) a 14.5 deg/s turn needs atan(14.5 deg/s 20 m/s / g) =
    27.3 deg of bank: a 40 deg roll command gives a roll reference of at most that, and its
    coordinated rate stays at the psi rate bound; in hover (5 m/s, no coordination) the 45 deg bound
    of tab:Vars holds."""
    dt, d2r = 0.01, math.pi / 180.0
    big = dict(lo=-BIG, hi=BIG, rate_lo=-BIG, rate_hi=BIG, acc_lo=-BIG, acc_hi=BIG)
    r_max = 14.5 * d2r
    att = np.array([45 * d2r, 15 * d2r, BIG])
    ang = dict(
        omega_rad_s=[2.5, 2.0, 1.5],
        zeta=[0.9] * 3,
        lo=-att,
        hi=att,
        rate_lo=[-BIG, -BIG, -r_max],
        rate_hi=[BIG, BIG, r_max],
        acc_lo=-BIG,
        acc_hi=BIG,
    )
    for v, want in ((20.0, math.atan(r_max * 20.0 / G_MPS2)), (5.0, 45 * d2r)):
        ref = InnerReference(dt, dict(omega_rad_s=[1.0] * 3, zeta=[1.0] * 3, **big), ang, 10.0, 20.0)
        ref.reset([v, 0.0, 0.0], [0.0, 0.0, 0.0])
        assert ref.coordinated_roll_bound(v) == pytest.approx(want, rel=1e-12)
        phis = [
            ref.step([v, 0, 0], np.zeros(3), [60 * d2r, 0.0, 0.0], np.zeros(3), np.zeros(6))[1].sigma[0]
            for _ in range(1000)
        ]
        assert max(phis) <= want + 1e-12
        assert phis[-1] == pytest.approx(want, abs=1e-3)
