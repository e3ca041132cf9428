"""Hover damping eq:hover_damping: both branches, the boundary r = r_th, its equilibria and the
phase portrait (fig:hover_damping_portrait) for the forward channel's gains."""

import math

import pytest

from tiltwing_fcs.command_filter.forward import forward_k_zeta
from tiltwing_fcs.command_filter.hover_damping import HoverDamping, hover_damping_equilibrium, hover_damping_rate

# forward channel of the paper: K_eff = vdot_max = 5, delta_th = 0.7, V_h/t = r_th = 10, K_omega = 3
K_EFF, R_TH, K_OMEGA = 5.0, 10.0, 3.0
K_ZETA = forward_k_zeta(K_EFF, 0.7, R_TH)


def test_k_zeta_of_the_paper():
    assert K_ZETA == pytest.approx(5.0 * 0.7 / 10.0) == pytest.approx(0.35)


def test_undamped_branch_above_threshold():
    # r > r_th: dr/dt = K_eff delta
    assert hover_damping_rate(12.0, K_EFF * 0.4, R_TH, K_OMEGA, K_ZETA) == pytest.approx(2.0)
    assert hover_damping_rate(10.0001, 0.0, R_TH, K_OMEGA, K_ZETA) == 0.0


def test_damped_branch_below_and_exactly_at_threshold():
    # r <= r_th: dr/dt = K_omega (K_eff delta - K_zeta r)
    assert hover_damping_rate(4.0, K_EFF * 0.4, R_TH, K_OMEGA, K_ZETA) == pytest.approx(3 * (2.0 - 1.4))
    # exactly at r_th the damped branch applies: 3 (2 - 3.5) = -4.5 (the undamped one would give +2)
    assert hover_damping_rate(10.0, K_EFF * 0.4, R_TH, K_OMEGA, K_ZETA) == pytest.approx(-4.5)
    assert hover_damping_rate(-3.0, 0.0, R_TH, K_OMEGA, K_ZETA) == pytest.approx(3 * 0.35 * 3.0)


def test_equilibrium_at_delta_th_is_the_threshold():
    assert hover_damping_equilibrium(K_EFF * 0.7, K_ZETA) == pytest.approx(R_TH)


def test_step_is_exact_for_a_held_input_in_both_branches():
    hd = HoverDamping(R_TH, K_OMEGA, K_ZETA, r=2.0)
    hd.step(K_EFF * 0.2, 0.1)  # damped: r_eq = 1/0.35, decay rate 3*0.35
    r_eq = 1.0 / 0.35
    assert hd.r == pytest.approx(r_eq + (2.0 - r_eq) * math.exp(-1.05 * 0.1))
    hd.reset(15.0)
    hd.step(K_EFF * -0.2, 0.1)  # undamped: pure integration
    assert hd.r == pytest.approx(15.0 - 0.1)


@pytest.mark.parametrize("delta", [-0.6, -0.2, 0.0, 0.2, 0.5, 0.7])
def test_phase_portrait_converges_to_the_damped_equilibrium(delta):
    """fig:hover_damping_portrait: below delta_th each fixed deflection has r = K_eff delta / K_zeta."""
    for r0 in (-5.0, 0.0, 9.0):
        hd = HoverDamping(R_TH, K_OMEGA, K_ZETA, r=r0)
        for _ in range(3000):  # 30 s at 100 Hz, >> 1/(K_omega K_zeta) = 0.95 s
            hd.step(K_EFF * delta, 0.01)
        assert hd.r == pytest.approx(K_EFF * delta / K_ZETA, abs=1e-6)
        assert hd.damped()


def test_phase_portrait_above_delta_th_leaves_hover_and_accelerates():
    hd = HoverDamping(R_TH, K_OMEGA, K_ZETA, r=0.0)
    for _ in range(3000):
        hd.step(K_EFF * 0.75, 0.01)
    assert not hd.damped()
    r1 = hd.r
    hd.step(K_EFF * 0.75, 0.01)
    assert hd.r - r1 == pytest.approx(K_EFF * 0.75 * 0.01)  # undamped acceleration command


def test_above_threshold_only_delta_zero_is_an_equilibrium():
    hd = HoverDamping(R_TH, K_OMEGA, K_ZETA, r=25.0)
    for _ in range(1000):
        hd.step(0.0, 0.01)
    assert hd.r == 25.0  # released stick in cruise: speed kept
    hd.step(K_EFF * -0.1, 1.0)
    assert hd.r == pytest.approx(24.5)


@pytest.mark.parametrize("delta", [-0.5, 0.3, 0.6])
def test_phase_portrait_through_the_reference_model_ends_at_the_equilibrium(delta):
    """fig:hover_damping_portrait: (sigma_ref, sigma_dot_ref) of the forward filter through the
    limited second-order reference model (eq:pt2_filter) ends at (K_eff delta / K_zeta, 0)."""
    from tiltwing_fcs import reference_model as ref_mod
    from tiltwing_fcs.command_filter.forward import ForwardFilter

    f = ForwardFilter(5.0, -2.5, 0.7, 3.0, 10.0, -5.0, 70.0)
    f.reset(0.0)
    ref = ref_mod.LimitedSecondOrder(1.2, 0.9, 0.01, -5.0, 70.0, -2.5, 5.0, -5.0, 5.0)
    ref.reset([0.0])
    for _ in range(4000):
        v_d, vdot_d = f.step(delta, 1.0, 0.01)
        out = ref.step([v_d], [vdot_d])
    k_eff = 5.0 if delta >= 0 else 2.5
    assert out.sigma[0] == pytest.approx(k_eff * delta / K_ZETA, abs=1e-3)
    assert out.sigma_dot[0] == pytest.approx(0.0, abs=1e-4)
