"""Effectiveness matrix vs finite differences, the fdm node's core logic, and msg conversion."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from tiltwing_model.effectiveness import pseudo_control_effectiveness

from tiltwing_fdm.fdm_core import FdmCore
from tiltwing_fdm.model import forces_moments, ground_rest_height
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import RUN_SCHEMA, load_vehicle


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def _nu(veh, x, u):
    f, m = forces_moments(x, u, veh)
    return np.array([f[0], f[2], m[0], m[1], m[2]])


def _cases(veh):
    h = trim_hover(veh)
    c20, c50 = trim_cruise(veh, 20.0), trim_cruise(veh, 50.0)
    out = []
    for tr, rates, extra in (
        (h, (0.05, -0.02, 0.1), 0.0),
        (c20, (0.0, 0.03, -0.05), 0.1),
        (c50, (0.1, 0.05, 0.02), 0.3),
    ):
        x = tr.state()
        x[9:12] = rates
        x[7] = 1.5
        u = tr.u.copy()
        u[14] = extra
        u[[0, 5, 10, 13]] += [20.0, -30.0, 0.02, -0.03]  # break the symmetry
        out.append((x, u))
    return out


def test_effectiveness_matches_finite_differences_of_forces_moments(veh):
    for x, u in _cases(veh):
        nu, B = pseudo_control_effectiveness(x, u, veh)
        assert np.allclose(nu, _nu(veh, x, u), rtol=1e-12, atol=1e-9)
        Bfd = np.zeros((5, 15))
        for j in range(15):
            h = 1.0 if j < 8 else 1e-5
            up, um = u.copy(), u.copy()
            up[j] += h
            um[j] -= h
            Bfd[:, j] = (_nu(veh, x, up) - _nu(veh, x, um)) / (2 * h)
        col = np.abs(Bfd).max(axis=0) + 1e-6
        assert np.all(np.abs(B - Bfd).max(axis=0) / col < 5e-3)
        # thrust of a hover propeller: mostly straight up
        assert B[1, 0] < -0.5 if u[8] > 1.5 else True


def test_effectiveness_structure_elevons_act_through_their_half_wing(veh):
    x, u = _cases(veh)[2]
    _, B = pseudo_control_effectiveness(x, u, veh)
    # in cruise the left elevons roll the aircraft one way, the right ones the other way
    assert B[2, 10] * B[2, 11] < 0 and B[2, 12] * B[2, 13] < 0
    # front trailing edge down pitches nose up, rear trailing edge down nose down
    assert B[3, 10] > 0 and B[3, 12] < 0


def _core(veh, **over):
    p = RUN_SCHEMA.resolve(over)
    return FdmCore(veh, p)


def test_core_starts_on_ground_and_pairs_commands_in_lockstep(veh):
    core = _core(veh, mode="lockstep")
    o = core.outputs()
    assert o.seq == 0 and o.on_ground and o.altitude_m == pytest.approx(ground_rest_height(veh))
    u = core.last_cmd.copy()
    assert core.on_command(u, state_seq=5) is None and not core.matched  # valid, wrong seq
    assert core.on_command(u, state_seq=0) is None and core.matched
    o = core.step()
    assert o.seq == 1 and not core.matched


@pytest.mark.parametrize(
    "bad, why",
    [
        (lambda u: u.__setitem__(3, math.nan), "NaN"),
        (lambda u: u.__setitem__(9, math.inf), "NaN or inf"),
        (lambda u: u.__setitem__(0, -10.0), "outside"),
        (lambda u: u.__setitem__(0, 2000.0), "outside"),
        (lambda u: u.__setitem__(8, 2.0), "outside"),
        (lambda u: u.__setitem__(12, -1.0), "outside"),
    ],
)
def test_core_rejects_bad_commands_and_holds_last_valid(veh, bad, why):
    core = _core(veh)
    good = trim_hover(veh).u
    assert core.on_command(good, 0) is None
    u = good.copy()
    bad(u)
    reason = core.on_command(u, 0)
    assert reason is not None and why in reason
    assert np.array_equal(core.last_cmd, good) and core.rejected == 1
    core.step()
    assert np.all(np.isfinite(core.model.u_actual))


def test_core_clips_round_off_beyond_limits(veh):
    core = _core(veh)
    u = trim_hover(veh).u.copy()
    u[0], u[8] = -1e-3, math.pi / 2 + 1e-5
    assert core.on_command(u, 0) is None
    assert core.last_cmd[0] == 0.0 and core.last_cmd[8] == pytest.approx(math.pi / 2, abs=1e-7)


def test_core_rejects_wrong_length(veh):
    core = _core(veh)
    assert "expected 15" in core.on_command(np.zeros(14), 0)


def test_core_stops_on_non_finite_state_and_reports_nothing(veh):
    core = _core(veh, **{"init.on_ground": False, "init.r_n_m": [0.0, 0.0, -100.0], "init.v_b_mps": [0.0, 0.0, 0.0]})
    core.model._x[6] = 1e300  # an absurd speed: the loads overflow to inf in one step
    assert core.step() is None
    assert core.stopped and "non-finite" in core.stopped
    assert core.outputs() is None and core.step() is None
    assert np.all(np.isfinite(core.model.x[:6]))


def test_core_hover_trim_initial_condition_holds_hover(veh):
    core = _core(veh, **{"init.on_ground": False, "init.r_n_m": [0.0, 0.0, -50.0], "init.u": "hover_trim"})
    for _ in range(300):
        o = core.step()
    assert o.altitude_m == pytest.approx(50.0, abs=0.05)
    assert np.all(np.abs(o.euler_rad[:2]) < 1e-3) and not o.on_ground


def test_state_msg_roundtrip_and_ros_frames(veh):
    from tiltwing_common.state_convert import (
        actuator_msg_to_u,
        outputs_to_odometry,
        outputs_to_state_msg,
        state_msg_to_outputs,
        u_to_actuator_msg,
    )

    core = _core(
        veh,
        **{
            "init.on_ground": False,
            "init.r_n_m": [100.0, -20.0, -50.0],
            "init.euler_rad": [0.1, -0.05, 0.8],
            "init.v_b_mps": [12.0, 1.0, -0.5],
            "init.u": "hover_trim",
        },
    )
    for _ in range(10):
        o = core.step()
    back = state_msg_to_outputs(outputs_to_state_msg(o, o.t_s))
    for name, val in vars(o).items():
        assert np.allclose(getattr(back, name), val, atol=1e-9), name
    u = trim_hover(veh).u
    assert np.array_equal(actuator_msg_to_u(u_to_actuator_msg(u, 0.0, 7)), u)
    odom = outputs_to_odometry(o, o.t_s)
    q = odom.pose.pose.orientation
    r_map_base = Rotation.from_quat([q.x, q.y, q.z, q.w])
    # base_link forward (FLU x) is body x: compare with R_NB e_x, expressed in ENU
    e_x_ned = Rotation.from_euler("ZYX", o.euler_rad[::-1]).apply([1.0, 0.0, 0.0])
    e_x_enu = np.array([e_x_ned[1], e_x_ned[0], -e_x_ned[2]])
    assert np.allclose(r_map_base.apply([1.0, 0.0, 0.0]), e_x_enu, atol=1e-9)
    assert np.allclose(
        [odom.pose.pose.position.x, odom.pose.pose.position.y, odom.pose.pose.position.z],
        [o.r_n_m[1], o.r_n_m[0], -o.r_n_m[2]],
    )


def test_effectiveness_signs_in_hover_match_the_configuration(veh):
    """Hover: left thrust rolls right (+m_x), front thrust pitches up (+m_y), thrust on the
    + spinning propellers yaws right (+m_z), every thrust lifts (-f_z); tilting a wing forward
    (smaller tilt) gives forward force (d f_x / d tilt < 0)."""
    tr = trim_hover(veh)
    _, B = pseudo_control_effectiveness(tr.state(), tr.u, veh)
    left = [i for i in range(8) if veh.stations[i].y_m < 0]
    right = [i for i in range(8) if veh.stations[i].y_m > 0]
    assert np.all(B[2, left] > 0) and np.all(B[2, right] < 0)
    assert np.all(B[3, 0:4] > 0) and np.all(B[3, 4:8] < 0)
    spin = np.array(veh.values["prop.spin"])
    assert np.all(B[4, :8][spin > 0] > 0) and np.all(B[4, :8][spin < 0] < 0)
    assert np.all(B[1, :8] < -0.9)
    assert np.all(B[0, 8:10] < 0)
