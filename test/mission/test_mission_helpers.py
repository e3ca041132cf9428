"""The pure helpers behind the mission evidence, against hand-derived values: specific force
(tiltwing_eval.envelope), the stick-sequence pilot (pilot_interface.random_pilot) and the
release expectation (tiltwing_eval.release)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pilot_interface.random_pilot import Piece, SequencePilot
from tiltwing_common.frames import G_MPS2
from tiltwing_eval.envelope import actuator_command_violations, check_envelope, specific_force_g
from tiltwing_eval.release import CRUISE_EXPECTED, HOVER_EXPECTED, HOVER_OR_STEADY, STEADY_EXPECTED, expected_state
from tiltwing_fcs.interfaces import CMD_ACCELERATION, CMD_VELOCITY

G = G_MPS2  # the g of the load factor (tiltwing_common.load_factor)


def _turn_row(phi, v, coordinated):
    """One sample of a steady level turn at speed v with bank phi (body-frame v^B constant)."""
    psi_dot = G * math.tan(phi) / v if coordinated else 0.0
    omega = np.array([0.0, psi_dot * math.sin(phi), psi_dot * math.cos(phi)])
    return dict(euler=[phi, 0.0, 0.0], omega=omega, v_b=[v, 0.0, 0.0], v_b_dot=[0.0, 0.0, 0.0])


@pytest.mark.parametrize("coordinated, n_y_expected", [(True, 0.0), (False, -math.sin(math.radians(20)))])
def test_specific_force_is_zero_sideways_in_a_coordinated_turn(coordinated, n_y_expected):
    row = _turn_row(math.radians(20.0), 50.0, coordinated)
    traj = {
        "y.euler_rad": np.array([row["euler"]]),
        "y.omega_b_radps": np.array([row["omega"]]),
        "y.v_b_mps": np.array([row["v_b"]]),
        "y.v_b_dot_mps2": np.array([row["v_b_dot"]]),
    }
    n = specific_force_g(traj)[0]
    assert n[1] == pytest.approx(n_y_expected, abs=1e-12)
    if coordinated:  # lift carries 1/cos(phi) g
        assert n[2] == pytest.approx(-1.0 / math.cos(math.radians(20.0)), rel=1e-12)


def test_sequence_pilot_steps_ramps_and_reversals():
    p = SequencePilot(
        [
            Piece("step", 2.0, (1.0, 0.0, 0.0), heave=1),
            Piece("ramp", 4.0, (0.0, -1.0, 0.5)),
            Piece("reversal", 2.0, (0.0, 0.8, 0.0), heave=-1, period_s=1.0),
        ]
    )
    assert p.deflection(1.0) == ((1.0, 0.0, 0.0), 1)
    (x, y, z), h = p.deflection(4.0)  # half way through the ramp from (1, 0, 0)
    assert (x, y, z, h) == pytest.approx((0.5, -0.5, 0.25, 0))
    assert p.deflection(6.2)[0] == pytest.approx((0.0, 0.8, 0.0))
    assert p.deflection(6.7)[0] == pytest.approx((0.0, -0.8, 0.0))
    assert p.deflection(100.0)[1] == -1  # holds the last piece
    hand = p.step(10.0, None)
    assert hand.hand_on and hand.position == [1.0, 0.0, 0.0] and hand.dh == 1.0


@pytest.mark.parametrize(
    "bad",
    [
        dict(kind="jump"),
        dict(duration_s=0.0),
        dict(target=(2.0, 0.0, 0.0)),
        dict(heave=2),
        dict(target=(math.nan, 0.0, 0.0)),
    ],
)
def test_piece_rejects_bad_values(bad):
    args = dict(kind="step", duration_s=1.0, target=(0.0, 0.0, 0.0), heave=0)
    args.update(bad)
    with pytest.raises(ValueError):
        Piece(**args)


def test_release_expectation_follows_hover_damping_and_zero_point():
    assert expected_state(CMD_VELOCITY, 0.0) == HOVER_EXPECTED
    assert expected_state(CMD_ACCELERATION, 0.0) == STEADY_EXPECTED
    assert expected_state(CMD_ACCELERATION, 1.0) == CRUISE_EXPECTED  # pushed on into cruise
    assert expected_state(CMD_ACCELERATION, -1.0) == HOVER_EXPECTED  # pushed on into hover
    assert (
        expected_state(CMD_ACCELERATION, -0.05) == HOVER_OR_STEADY
    )  # inside the dead zone: the stick's return decides
    assert expected_state(CMD_ACCELERATION, 0.05) == HOVER_OR_STEADY
    assert expected_state(CMD_ACCELERATION, 0.15) == CRUISE_EXPECTED  # beyond the 0.1 dead zone


def _traj(n=3, phi=0.0, v_x=10.0, u=None):
    t = np.arange(n) * 0.01
    return {
        "t": t,
        "y.euler_rad": np.tile([phi, 0.0, 0.0], (n, 1)),
        "y.omega_b_radps": np.zeros((n, 3)),
        "y.v_c_mps": np.tile([v_x, 0.0, 0.0], (n, 1)),
        "y.v_n_mps": np.zeros((n, 3)),
        "y.v_b_dot_mps2": np.zeros((n, 3)),
        "y.actuators": np.zeros((n, 15)),
        "y.on_ground": np.zeros(n, bool),
        "u_cmd": np.zeros((n, 15)) if u is None else u,
    }


def test_envelope_flags_bank_speed_and_nan():
    assert check_envelope(_traj()).ok
    assert any(v.startswith("|phi|") for v in check_envelope(_traj(phi=math.radians(46))).violations)
    assert any(v.startswith("v_c_x above V_max") for v in check_envelope(_traj(v_x=70.5)).violations)
    bad = _traj()
    bad["y.euler_rad"][1, 0] = math.nan
    assert check_envelope(bad).violations == ["non-finite value in y.euler_rad"]


def test_envelope_tilt_rate_skips_repeated_samples_and_still_sees_a_fast_tilt():
    """A bag's state 0 may be recorded more than once (lockstep rule 6: republished at the same
    time): the tilt rate is taken between samples apart in time only, so no 0/0, and a tilt of
    0.01 rad in one 10 ms step (1 rad/s) is still above the 30 deg/s bound (tab:Vars)."""
    traj = _traj(n=4)
    traj["t"] = np.array([0.0, 0.0, 0.01, 0.02])  # state 0 twice
    with np.errstate(all="raise"):  # a 0/0 would raise here
        assert check_envelope(traj).ok
        traj["y.actuators"][3, 8] = 0.01
        rep = check_envelope(traj)
    assert [v for v in rep.violations if v.startswith("|tilt_rate|")], rep.violations
    assert rep.used["|tilt_rate|"] == pytest.approx(1.0 / math.radians(30.0))


def test_envelope_reports_the_fraction_of_each_bound_used():
    rep = check_envelope(_traj(phi=math.radians(-36), v_x=35.0))
    assert rep.used["|phi|"] == pytest.approx(36.0 / 45.0)  # tab:Vars |phi| <= 45 deg
    assert rep.used["v_c_x above V_max"] == pytest.approx(35.0 / 70.0)
    assert rep.used["v_c_x below V_min"] == pytest.approx(-35.0 / 5.0)  # far above V_min = -5 m/s
    assert "tilt below 0 deg" not in rep.used  # a bound at 0 has no fraction


def test_actuator_command_check_sees_position_and_rate():
    lo, hi, rate = np.zeros(15), np.ones(15), np.full(15, 10.0)
    u = np.zeros((3, 15))
    u[1, 3] = 0.1  # 0.1 per 0.01 s = 10 /s: at the rate limit
    assert actuator_command_violations(_traj(u=u), lo, hi, rate) == []
    u[2, 3] = 0.3  # 20 /s
    assert len(actuator_command_violations(_traj(u=u), lo, hi, rate)) == 1
    u[2, 5] = 1.5  # above the upper limit (and too fast)
    texts = actuator_command_violations(_traj(u=u), lo, hi, rate)
    assert any("above upper limit" in s for s in texts)
