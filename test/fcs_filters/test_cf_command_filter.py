"""CommandFilter chain: initialisation with the current state, release, phase reported only,
envelope limits on every commanded quantity, step length from the state stamps, bad state,
optional position hold, channel modes of tab:inceptor_assignment."""

import math

import numpy as np
import pytest

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.phases import CRUISE, HOVER, TRANSITION
from tiltwing_fcs.command_filter import COMMAND_FILTER_SCHEMA, CommandFilter
from tiltwing_fcs.interfaces import CMD_ACCELERATION, CMD_ANGLE, CMD_RATE, CMD_VELOCITY

P = COMMAND_FILTER_SCHEMA.defaults()


def outputs(v=(0.0, 0.0, 0.0), h=50.0, psi=0.0, chi=None, tilt=math.pi / 2, t=0.0, r=(0.0, 0.0)):
    o = AircraftOutputs(
        t_s=t,
        v_c_mps=np.array(v, float),
        altitude_m=h,
        h_hat_m=h,
        on_ground=False,
        euler_rad=np.array([0.0, 0.0, psi]),
        chi_rad=psi if chi is None else chi,
        r_n_m=np.array([r[0], r[1], -h]),
    )
    o.actuators[8:10] = tilt
    return o


def test_reset_initialises_every_command_with_the_current_state():
    f = CommandFilter(dt_s=0.01)
    o = outputs(v=(20.0, 1.0, -2.0), h=80.0, psi=0.5)
    f.reset(o)
    c = f.step([0, 0, 0, 0], o, released=True)
    assert c.v_c_d_mps[0] == pytest.approx(20.0)  # undamped branch: speed kept
    assert c.h_com_m == pytest.approx(80.0) and c.v_c_d_mps[2] == pytest.approx(0.0)
    assert c.euler_d_rad[2] == pytest.approx(0.5)
    assert c.phase == TRANSITION and c.stick_released


def test_released_flag_overrides_a_deflected_stick():
    f, g = CommandFilter(dt_s=0.01), CommandFilter(dt_s=0.01)
    o = outputs(v=(5.0, 0.0, 0.0))
    for _ in range(50):
        a = f.step([1, 1, 1, 1], o, released=True)
        b = g.step([0, 0, 0, 0], o)
    assert np.all(a.stick_conditioned == 0.0) and a.v_c_d_mps == pytest.approx(b.v_c_d_mps)
    assert a.euler_d_rad == pytest.approx(b.euler_d_rad)


def test_phase_is_reported_but_never_changes_the_commands():
    f_transition, f_cruise = CommandFilter(dt_s=0.01), CommandFilter(dt_s=0.01)
    stick = [0.4, 0.3, 0.2, -0.5]
    for k in range(100):
        a = f_transition.step(stick, outputs(v=(40.0, 0.2, 0.1), tilt=math.radians(30), t=0.01 * k))
        b = f_cruise.step(stick, outputs(v=(40.0, 0.2, 0.1), tilt=math.radians(5), t=0.01 * k))
    assert (a.phase, b.phase) == (TRANSITION, CRUISE)
    for name in ("v_c_d_mps", "v_c_dot_d_mps2", "euler_d_rad", "euler_dot_d_radps"):
        assert getattr(a, name) == pytest.approx(getattr(b, name)), name
    assert (a.h_com_m, a.channel_mode) == (b.h_com_m, b.channel_mode)
    assert CommandFilter().step([0, 0, 0, 0], outputs(v=(10.0, 0, 0))).phase == HOVER


def test_envelope_limits_hold_under_random_sticks_and_states():
    rng = np.random.default_rng(7)
    f = CommandFilter(dt_s=0.02)
    for k in range(3000):
        if k % 200 == 0:
            o = outputs(
                v=(rng.uniform(-6, 75), rng.uniform(-6, 6), rng.uniform(-6, 6)),
                h=rng.uniform(0, 200),
                psi=rng.uniform(-3, 3),
                chi=rng.uniform(-3, 3),
                tilt=rng.uniform(0, math.pi / 2),
            )
            if k % 400 == 0:
                f.reset(o)  # start filters from hover and cruise states alike
        stick = rng.choice([-1.0, 1.0], 4) if k % 400 < 200 else rng.uniform(-1, 1, 4)
        c = f.step(stick, o)
        assert P["phase.v_min_mps"] <= c.v_c_d_mps[0] <= P["phase.v_max_mps"]
        assert abs(c.v_c_d_mps[1]) <= P["lateral.v_y_max_mps"]
        assert abs(c.v_c_d_mps[2]) <= P["altitude.v_z_max_mps"]
        assert P["forward.vdot_min_mps2"] - 1e-9 <= c.v_c_dot_d_mps2[0] <= P["forward.vdot_max_mps2"] + 1e-9
        assert abs(c.v_c_dot_d_mps2[1]) <= P["lateral.vdot_y_max_mps2"] + 1e-9
        assert abs(c.v_c_dot_d_mps2[2]) <= P["altitude.vdot_z_max_mps2"]
        assert abs(c.euler_d_rad[0]) <= P["limits.phi_max_rad"] and c.euler_d_rad[1] == 0.0
        assert abs(c.euler_dot_d_radps[0]) <= P["limits.phi_dot_max_radps"]
        assert abs(c.euler_dot_d_radps[2]) <= P["yaw.psi_dot_max_radps"]
        assert abs(c.psi_dot_c_radps) <= P["yaw.psi_dot_max_radps"]
        assert 0.0 <= c.hat_funnel_eta <= 1.0 and np.all(np.abs(c.stick_conditioned) <= 1.0)
        assert o.altitude_m - o.h_hat_m - P["altitude.ground_margin_m"] - 1e-9 <= c.h_com_m


def test_step_length_follows_the_state_stamps():
    f = CommandFilter(dt_s=0.01)
    f.step([0, 0, 0, 0], outputs(t=1.0))
    c = f.step([1, 0, 0, 0], outputs(t=1.02))
    assert c.stick_conditioned[0] == pytest.approx(1.0 - math.exp(-0.2))
    c = f.step([1, 0, 0, 0], outputs(t=1.02))  # no time passed: nominal step
    assert c.stick_conditioned[0] == pytest.approx(1.0 - math.exp(-0.2) * math.exp(-0.1))
    c = f.step([0, 0, 0, 0], outputs(v=(1.0, 0, 0), t=0.0))  # time went back: re-initialised
    assert c.v_c_d_mps[0] == pytest.approx(1.0 * math.exp(-1.05 * 0.01))


@pytest.mark.parametrize(
    "field, value", [("v_c_mps", np.array([math.nan, 0, 0])), ("altitude_m", math.inf), ("h_hat_m", math.nan)]
)
def test_non_finite_state_is_refused_naming_the_field(field, value):
    o = outputs()
    setattr(o, field, value)
    with pytest.raises(ValueError, match=field):
        CommandFilter().step([0, 0, 0, 0], o)


def test_position_hold_off_by_default_and_pulls_back_when_enabled():
    f = CommandFilter(dt_s=0.01)
    f.step([0, 0, 0, 0], outputs(r=(0.0, 0.0)))
    c = f.step([0, 0, 0, 0], outputs(r=(-2.0, 1.0)))
    assert c.v_c_d_mps[:2] == pytest.approx([0.0, 0.0])
    for psi, expected in ((0.0, [0.6, -0.3]), (math.pi / 2, [-0.3, -0.6])):
        f = CommandFilter({"position_hold.enabled": True}, dt_s=0.01)
        f.step([0, 0, 0, 0], outputs(r=(0.0, 0.0), psi=psi))  # captured here (at rest)
        c = f.step([0, 0, 0, 0], outputs(r=(-2.0, 1.0), psi=psi))
        assert c.v_c_d_mps[0] == pytest.approx(expected[0])
        assert c.v_c_d_mps[1] - f.lateral.v_y_d == pytest.approx(expected[1])
    c = f.step([0.5, 0, 0, 0], outputs(r=(-2.0, 1.0), psi=psi))  # stick moved: hold dropped
    assert f.hold.r_hold is None
    for _ in range(10):  # back inside the dead zone, low-pass still decaying
        c = f.step([0.05, -0.08, 0, 0], outputs(r=(-2.0, 1.0), psi=psi))
    assert 0.0 < c.stick_conditioned[0] and f.hold.r_hold is not None


def test_channel_modes_of_the_inceptor_assignment():
    hover = CommandFilter().step([0, 0, 0, 0], outputs())
    assert hover.channel_mode == [CMD_VELOCITY, CMD_VELOCITY, CMD_VELOCITY, CMD_ANGLE, CMD_ANGLE, CMD_RATE]
    cruise = CommandFilter().step([0, 0, 0, 0], outputs(v=(50.0, 0, 0), tilt=0.0))
    assert cruise.channel_mode == [CMD_ACCELERATION, CMD_VELOCITY, CMD_VELOCITY, CMD_ANGLE, CMD_ANGLE, CMD_ANGLE]
