"""Cases 2a-2c (tiltwing_ocp.piloted): the symbolic command filter and cue laws against the
simulation's own functions (case 2b on a coarse grid: test_ocp_case2b.py).

The statements are the smooth stand-ins of the piloted module docstring; each band below is the
stand-in's own worst case (from its smoothing width), checked at random inputs away from the
switches (a jump of the simulation cannot be matched next to it by any smooth function; those
inputs are measured too and written in docs/ocp.md, not bounded here).
"""

from __future__ import annotations

from tiltwing_ocp import piloted as P

# band of each statement (same unit as the statement) and why
BANDS = {
    # smooth ramps (x + sqrt(x^2 + eps^2))/2 are off by at most eps/2 at the corner, / (1 - d) rescale
    "dead zone": P.EPS_DZ / 2 / 0.9 * 1.01,
    # [x]_0^1 off by at most eps/2, squared: 2 * eps/2
    "HAT funnel": P.EPS_SAT * 1.01,
    # |dx| off by at most EPS_ABS, times (vdot_max + vdot_min)/2 = 1.25 m/s^2
    "forward acceleration command": 1.25 * P.EPS_ABS * 1.01,
    # the command's error times K_omega (3) in the damped branch, the hover-damping tanh tail at 3
    # widths (0.5 (1 - tanh 3) = 0.0025) times the branches' difference (<= 25 m/s^2), and the rate
    # limits' smooth min/max (EPS_RATE / 2 each)
    "forward filter rate (hover damping, envelope)": 3 * 1.25 * P.EPS_ABS + 0.0025 * 25 + P.EPS_RATE + 0.02,
    # |dh| off by EPS_ABS times (hdot_max - k_neg)/2 <= 1.35 m/s; the sink gain's floor EPS_SINK/2
    # times |dh|; the deceleration funnel's EPS_SAT times hdot_min (4) m/s
    "climb-rate command": 1.35 * P.EPS_ABS + P.EPS_SINK_MPS / 2 + 4 * P.EPS_SAT + 0.01,
    # blend [.]_0^1 (EPS_SAT of 3.2 m/s^2 over 10 m/s) and the on-switch's tanh tail at 3 widths times
    # the largest turn rate 0.25 rad/s; the divisor's smooth max at V_h/t
    "turn rate command psi_dot_c": 0.0025 * 0.26 + 0.02 * 0.35 + 0.006,
    # [.]_0^1 off by EPS_SAT / 2, squared
    "yaw-stick fade": P.EPS_SAT * 1.01,
    # the smooth clip at phi_max: EPS_PHI / 2
    "roll command phi_d": P.EPS_PHI_RAD / 2 * 1.01,
    # trapezoid's [.]_0^1 EPS_SAT / 2 each (product), and the sign's tanh tail at 3 widths (0.0025 * 2)
    "cue law delta_0,x": P.EPS_SAT + 0.005 + 1e-3,
    # the ramp's corner EPS_PHI/2 over (phi_max - phi_lim) = 0.52 rad, and the on-switch's tanh tail
    # at 3 widths times the largest zero point (1)
    "cue law delta_0,y": P.EPS_PHI_RAD / 2 / 0.52 + 0.0025 + 1e-3,
}


def test_symbolic_filter_and_cue_laws_equal_the_simulation_within_their_bands():
    r = P.check_filter_against_simulation(n=400, seed=3)
    assert set(r) == set(BANDS)
    bad = {k: (v[1], BANDS[k]) for k, v in r.items() if not v[1] <= BANDS[k]}
    assert not bad, bad


def test_the_symbolic_filter_steps_to_the_simulations_equilibria():
    """A held full forward stick in hover: the damped branch's equilibrium of the simulation
    (eq:hover_damping, r = K_eff delta / K_zeta) is where the smooth rate is zero, to the tanh
    tail; a full aft stick in cruise decelerates at vdot_x,min."""
    fp = P.FilterParams()
    d = 0.5  # below delta_th = 0.7: the equilibrium lies in hover (V_h/t d / delta_th = 7.1 m/s)
    r_eq = P.forward_command_s(d, 1.0, fp) / fp.k_zeta_x
    # 0.7 = forward.delta_th of params/command_filter.yaml; the smooth |d| is EPS_ABS short, times
    # (vdot_max + vdot_min)/2 = 1.25 m/s^2, over K_zeta
    assert abs(r_eq - fp.v_ht * d / 0.7) < 1.25 * P.EPS_ABS / fp.k_zeta_x * 1.01
    assert abs(P.forward_rate_s(d, 1.0, r_eq, fp)) < 1e-2  # tanh tail at 2.9 m/s = 5.8 widths
    # the command and its limit meet at vdot_min: the smooth max is EPS_RATE/2 above, plus sabs' error
    assert abs(P.forward_rate_s(-1.0, 1.0, 40.0, fp) - fp.vdot_min) < P.EPS_RATE / 2 + 1.25 * P.EPS_ABS


# No coarse-grid solve of case 2 here: case 2a does not converge on 8 nodes per phase, whose grid
# does not resolve the forward filter's hover damping either (docs/ocp.md, "Cases 2a-2c"); a test
# that is skipped or expected to fail would check nothing.
