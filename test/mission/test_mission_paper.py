"""The simulated mission of sec:res:sim, flown once per session in the in-process runner (fixture
``mission`` in conftest.py) with the default scripted pilot and the virtual active stick, and
checked against the paper's claims and the bounds of tab:Vars.

Bounds and their sources:
* envelope: tiltwing_eval.envelope (tab:Vars attitude, angular and Euler rates, vertical speed,
  tilt and tilt rate; sec:config V_min..V_max);
* reference-model rate limits: params/controller.yaml ref.* (tab:Vars reference-model rows);
* command-filter acceleration limits: tab:Vars v_dot^C_x,d in [-2.5, 5], v_dot^C_z,d in [-5, 5] m/s^2;
* turn coordination: engineering band |beta| <= 1 deg, lateral specific force <= 0.02 g;
* altitude settling: engineering band, overshoot <= 0.5 m after each climb or descent;
* touchdown: project requirement, vertical and ground speed below 1 m/s;
* mission time: tab:Vars t_f in [1, 300] s.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from tiltwing_model.limits import actuator_limits

from tiltwing_common.frames import G_MPS2, euler_rates_stack
from tiltwing_common.phases import CRUISE, HOVER, TRANSITION
from tiltwing_eval.envelope import CHECK_NAMES, actuator_command_violations, check_envelope, specific_force_g
from tiltwing_fcs.command_filter import CommandFilter
from tiltwing_fcs.controller import Controller
from tiltwing_fcs.interfaces import CMD_ACCELERATION, CMD_ANGLE, CMD_RATE, CMD_VELOCITY, FilterOutput
from tiltwing_fcs.reference_model import coordination_rate
from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_tools.chain_state import copy_controller

pytestmark = pytest.mark.slow
D2R = math.pi / 180.0
V_HT = 10.0  # sec:config V_h/t, m/s


def _segment_times(mission) -> dict:
    return dict(mission.pilot.progress.reached)


def test_every_segment_reached_in_order_without_timeout(mission):
    prog = mission.pilot.progress
    names = [s.name for s in mission.pilot.script.segments]
    assert prog.done and not prog.failed, prog.message
    assert prog.timeouts == []
    assert [n for n, _ in prog.reached] == names
    t_end = float(mission.traj["t"][-1])
    assert 1.0 <= t_end <= 300.0, f"mission took {t_end:.1f} s, outside tab:Vars t_f in [1, 300] s"


def test_all_three_phases_flown(mission):
    phases = set(np.unique(mission.traj["y.phase"]).tolist())
    assert phases == {HOVER, TRANSITION, CRUISE}


def test_channel_semantics_never_depend_on_phase(mission):
    """One law: v_y, v_z stay velocity and phi, theta angle commands throughout; v_x is a velocity
    command exactly while hover damping holds (v^C_x,d <= V_h/t, eq:hover_damping) and psi a rate
    command exactly while the yaw stick is effective (v^C_x < V_h/t), whatever phase is reported."""
    tr = mission.traj
    mode = np.array(tr["cmd.channel_mode"])
    assert np.all(mode[:, 1:3] == CMD_VELOCITY)
    assert np.all(mode[:, 3:5] == CMD_ANGLE)
    v_d = tr["cmd.v_c_d_mps"][:, 0]
    step = 5.0 * 0.01  # one step at vdot_x,max (tab:Vars)
    assert np.all(v_d[mode[:, 0] == CMD_VELOCITY] <= V_HT + step)
    assert np.all(v_d[mode[:, 0] == CMD_ACCELERATION] >= V_HT - step)
    v_x = tr["y.v_c_mps"][:, 0]
    assert np.all(v_x[mode[:, 5] == CMD_RATE] < V_HT + 1e-9)
    assert np.all(v_x[mode[:, 5] == CMD_ANGLE] >= V_HT - 1e-9)
    for ph in (TRANSITION, CRUISE):  # above V_h/t the same semantics in both
        sel = tr["y.phase"] == ph
        assert np.all(mode[sel, 5] == CMD_ANGLE)


@pytest.mark.parametrize("case", ["hover", "cruise"])
def test_controller_output_ignores_the_reported_phase(chain_params, case):
    """The controller has one law: the same command labelled hover, transition or cruise gives
    the same actuator command bit for bit (the phase is information only, sec:config)."""
    veh = chain_params.vehicle
    tr = trim_hover(veh, 100.0) if case == "hover" else trim_cruise(veh, 50.0, altitude_m=150.0)
    x = tr.state()
    model = TiltwingModel(veh, 0.01)
    model.reset(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    y = model.outputs()
    ctl = Controller(chain_params.onboard, chain_params.controller, 0.01)
    ctl.reset(y)
    v0 = float(y.v_c_mps[0])
    cmd = dict(v_c_d_mps=np.array([v0 + 2.0, 0.5, -1.0]), euler_d_rad=np.array([0.1, 0.0, 0.2]))
    outs = []
    for ph in (HOVER, TRANSITION, CRUISE):
        c = copy_controller(ctl)
        u = [c.step(FilterOutput(t_s=0.01 * k, phase=ph, **cmd), y)[0] for k in range(5)]
        outs.append(np.array(u))
    assert not np.allclose(outs[0][-1], tr.u)  # the command does move the actuators
    assert np.array_equal(outs[0], outs[1]) and np.array_equal(outs[0], outs[2])


def test_command_filter_output_ignores_the_phase(chain_params):
    """Same stick and state, only the tilt changed so that the reported phase goes from cruise to
    transition: every desired value is identical (no command semantics depends on the phase)."""
    veh = chain_params.vehicle
    tr = trim_cruise(veh, 45.0, altitude_m=150.0)
    x = tr.state()
    model = TiltwingModel(veh, 0.01)
    model.reset(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    y_cruise = model.outputs()
    act = np.array(y_cruise.actuators, float)
    act[8:10] = 30.0 * D2R
    y_trans = dataclasses.replace(y_cruise, actuators=act)
    res = []
    for y in (y_cruise, y_trans):
        cf = CommandFilter(chain_params.command_filter, 0.01)
        cf.reset(y)
        outs = [cf.step((0.6, -0.4, 0.3, 1.0), y) for _ in range(50)]
        res.append(outs)
    assert res[0][-1].phase == CRUISE and res[1][-1].phase == TRANSITION
    for a, b in zip(*res):
        for name in ("v_c_d_mps", "v_c_dot_d_mps2", "euler_d_rad", "euler_dot_d_radps"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert a.channel_mode == b.channel_mode and a.h_com_m == b.h_com_m


def test_reference_commands_have_no_jump(mission, chain_params):
    """Per step the references move at most by what the reference model allows: the rate limit
    plus the hedge of that step for v^C (PCH moves sigma at sigma_dot - hedge), the rate limit
    for phi and theta, and the rate limit plus the turn-coordination rate for psi."""
    tr, p = mission.traj, chain_params.controller
    dt = np.diff(tr["t"])[:, None]
    v, e, hedge = tr["status.v_c_ref_mps"], tr["status.euler_ref_rad"], tr["status.hedge"]
    rate_v = np.maximum(np.abs(p["ref.vel.rate_lo_mps2"]), np.abs(p["ref.vel.rate_hi_mps2"]))
    allowed_v = (rate_v[None, :] + np.abs(hedge[:-1, :3])) * dt + 1e-9
    assert np.all(np.abs(np.diff(v, axis=0)) <= allowed_v)
    rate_e = np.asarray(p["ref.att.rate_max_radps"], float)
    coord = np.array(
        [
            abs(coordination_rate(ph, vx, p["ref.coord_v_min_mps"], p["ref.coord_v_full_mps"]))
            for ph, vx in zip(e[:, 0], v[:, 0])
        ]
    )
    allowed_e = rate_e[None, :] * dt + 1e-9
    allowed_e[:, 2] += np.maximum(coord[:-1], coord[1:]) * dt[:, 0]
    assert np.all(np.abs(np.diff(e, axis=0)) <= allowed_e)


def test_desired_velocities_respect_the_filter_acceleration_limits(mission):
    """v^C_x,d and v^C_z,d (command filter) change per step within tab:Vars v_dot_d bounds."""
    tr = mission.traj
    rate = np.diff(tr["cmd.v_c_d_mps"], axis=0) / np.diff(tr["t"])[:, None]
    assert rate[:, 0].min() >= -2.5 - 1e-9 and rate[:, 0].max() <= 5.0 + 1e-9
    assert np.abs(rate[:, 2]).max() <= 5.0 + 1e-9


def test_velocity_reference_rate_within_tab_vars(mission, chain_params):
    """The velocity references' own rate (hedge included) stays inside the rate bounds of
    params/controller.yaml, the tab:Vars v_dot^C_d rows (the decelerating transition is where the
    hedge is largest)."""
    tr, p = mission.traj, chain_params.controller
    rate = np.diff(tr["status.v_c_ref_mps"], axis=0) / np.diff(tr["t"])[:, None]
    assert np.all(rate >= np.asarray(p["ref.vel.rate_lo_mps2"]) - 1e-6)
    assert np.all(rate <= np.asarray(p["ref.vel.rate_hi_mps2"]) + 1e-6)


@pytest.mark.parametrize("check", CHECK_NAMES)
def test_envelope_of_tab_vars_holds_at_all_times(mission, check):
    rep = check_envelope(mission.traj)
    assert check == "non-finite" or check in rep.max_abs or check == "ground contact"
    bad = [v for v in rep.violations if v.startswith(check)]
    assert not bad, bad


def test_allocation_commands_inside_actuator_limits(mission, chain_params):
    lo, hi, rate = actuator_limits(chain_params.vehicle)
    assert actuator_command_violations(mission.traj, lo, hi, rate) == []


def test_turn_is_coordinated(mission):
    """During the 90 deg turn (roll-in to roll-out): sideslip within 1 deg and lateral specific
    force within 0.02 g (engineering band), heading change 90 deg (+-3 deg, the script's stop
    criterion plus roll-out) and, in the steady part, the coordinated turn rate g tan(phi)/V
    (sec:refmodel) within 2 % and n^B = (0, 0, -1/cos phi) (eq:loadfactor)."""
    tr, seg = mission.traj, _segment_times(mission)
    t = tr["t"]
    turn = (t >= seg["cruise"]) & (t <= seg["roll_out"])
    beta = np.abs(tr["y.beta_rad"][turn])
    n_y = np.abs(specific_force_g(tr)[turn, 1])
    assert beta.max() <= 1.0 * D2R, f"max |beta| {math.degrees(beta.max()):.2f} deg"
    assert n_y.max() <= 0.02, f"max |n_y| {n_y.max():.4f} g"
    psi = np.unwrap(tr["y.euler_rad"][:, 2])
    k0, k1 = np.searchsorted(t, seg["cruise"]), np.searchsorted(t, seg["roll_out"] + 5.0)
    assert abs(math.degrees(psi[k1] - psi[k0]) - 90.0) <= 3.0
    phi = tr["y.euler_rad"][:, 0]
    banked = np.nonzero(turn & (np.abs(phi) > 0.9 * np.abs(phi[turn]).max()))[0]
    assert banked.size > 1000  # at least 10 s of steady bank
    steady = np.zeros(t.size, bool)  # its middle half: roll-in/out transients off
    steady[banked[banked.size // 4 : 3 * banked.size // 4]] = True
    psi_dot = euler_rates_stack(tr["y.euler_rad"], tr["y.omega_b_radps"])[steady, 2]
    v = np.linalg.norm(tr["y.v_n_mps"][steady][:, :2], axis=1)
    expected = G_MPS2 * np.tan(phi[steady]) / v
    assert np.max(np.abs(psi_dot / expected - 1.0)) <= 0.02
    # the fdm's n^B is eq:loadfactor as the specific force (the definition specific_force_g
    # recomputes from the logged states; round-off 1e-9 g) and, in the steady level bank, equals
    # the hand value (0, 0, -1/cos phi) within 0.01 g (engineering band: a 0.1 m/s^2 vertical or
    # lateral acceleration left over from the altitude and heading loops)
    n_b = tr["y.n_b"]
    np.testing.assert_allclose(n_b[turn], specific_force_g(tr)[turn], atol=1e-9)
    assert np.abs(n_b[steady, 1]).max() <= 0.01
    assert np.abs(n_b[steady, 2] + 1.0 / np.cos(phi[steady])).max() <= 0.01


def _heave_holds(tr):
    """(start, end) sample indices of each altitude hold that follows a climb or a descent."""
    dh = tr["stick.stick"][:, 3]
    change = np.nonzero(np.diff(dh) != 0)[0] + 1
    holds = []
    for n, i in enumerate(change):
        if dh[i] == 0 and dh[i - 1] != 0:
            j = change[n + 1] if n + 1 < len(change) else len(dh)
            holds.append((int(i), int(j), float(np.sign(dh[i - 1]))))
    return holds


def test_altitude_settles_after_each_change_without_overshoot(mission):
    """After each climb and descent (heave back to 0) the altitude settles on the held command
    without overshooting it by more than 0.5 m (engineering band; the paper: 'settles to the
    final value without an overshoot'), and is within 0.2 m and 0.1 m/s at the end of the hold."""
    tr = mission.traj
    h, h_com, v_z = tr["y.altitude_m"], tr["cmd.h_com_m"], tr["y.v_c_mps"][:, 2]
    holds = _heave_holds(tr)
    assert len(holds) >= 2  # after the climb and after the descent
    for i, j, direction in holds:
        h_final = h_com[j - 1]
        overshoot = direction * (h[i:j] - h_final)
        assert overshoot.max() <= 0.5, f"hold at {tr['t'][i]:.1f} s overshoots by {overshoot.max():.2f} m"
        assert abs(h[j - 1] - h_final) <= 0.2 and abs(v_z[j - 1]) <= 0.1


def test_altitude_descends_while_decelerating(mission):
    """sec:res:sim: after descending to 100 m, "deceleration and descent are applied
    simultaneously". Window by flight state: from the first sample after the turn's roll-out
    where v^C_x falls below 45 m/s (decelerating from the 51 m/s cruise) to the first where it
    falls below V_h/t (hover damping takes over the forward channel there). In each quarter of
    the window both v^C_x and the altitude fall, and the altitude command sinks at 0.5 m/s or
    more throughout: above the 0.3 m/s touchdown floor the altitude filter keeps when
    eta(vdot_x,d - vdot_x,min) = 0 (full aft stick), below the 1.2 m/s the half aft stick allows
    at full down heave (sec:pilotcontrol)."""
    tr, seg = mission.traj, _segment_times(mission)
    t, v_x, h = tr["t"], tr["y.v_c_mps"][:, 0], tr["y.altitude_m"]
    after = t >= seg["roll_out"]
    k0 = int(np.argmax(after & (v_x < 45.0)))
    k1 = k0 + int(np.argmax(v_x[k0:] < V_HT))
    assert after[k0] and v_x[k1] < V_HT and k1 - k0 > 1000  # decelerated for over 10 s
    h_dot_com = tr["cmd.h_dot_com_mps"][k0:k1]
    assert h_dot_com.max() <= -0.5, f"altitude command sinks at only {-h_dot_com.max():.2f} m/s"
    h_com = tr["cmd.h_com_m"]
    edges = np.linspace(k0, k1, 5).astype(int)
    for a, b in zip(edges[:-1], edges[1:]):
        assert v_x[b] < v_x[a] - 1.0, f"not decelerating {t[a]:.1f}..{t[b]:.1f} s"
        assert h[b] < h[a] - 1.0 and h_com[b] < h_com[a] - 1.0, f"not descending {t[a]:.1f}..{t[b]:.1f} s"


def test_touchdown_soft_and_slow(mission):
    rep = check_envelope(mission.traj)
    assert len(rep.touchdowns) == 1, rep.touchdowns  # one touchdown, no bounce
    t_td, v_down = rep.touchdowns[0]
    k = int(np.searchsorted(mission.traj["t"], t_td))
    v_gnd = float(mission.traj["y.v_gnd_mps"][k - 1])
    assert 0.0 < v_down < 1.0 and v_gnd < 1.0, (v_down, v_gnd)
