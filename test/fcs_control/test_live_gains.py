"""Controller gains set while it runs (Controller.set_gains, the controller node's live
parameters): a retuned gain changes the next step's pseudo-control demand by exactly what the
rate loop's equation says, and nothing outside LIVE_GAINS can be set."""

import math

import numpy as np
import pytest

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.params import ParamError
from tiltwing_fcs.controller import LIVE_GAINS, Controller
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.onboard_model import OnboardModel
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle


@pytest.fixture(scope="module")
def hover():
    vehicle = load_vehicle()
    tr = trim_hover(vehicle)
    assert tr.ok
    return vehicle, np.asarray(tr.u, float)


def _outputs(u, seq, phi_rad=0.0):
    return AircraftOutputs(
        t_s=0.01 * seq,
        seq=seq,
        r_n_m=np.array([0.0, 0.0, -50.0]),
        euler_rad=np.array([phi_rad, 0.0, 0.0]),
        altitude_m=50.0,
        h_hat_m=50.0,
        on_ground=False,
        actuators=u.copy(),
    )


def test_roll_gain_set_live_changes_the_moment_demand_by_its_equation(hover):
    """Rate loop (ndi.py): theta_ddot_d = sigma_ddot + K_d (sigma_dot - e_dot) + K_p e, then
    m = J omega_dot_d + omega x J omega with omega_dot_d = T(phi, theta) theta_ddot_d + ... The first
    column of T is [1, 0, 0] at any attitude, so raising the roll K_p by dk changes the demanded
    moments by J[:, 0] dk e_phi, and nothing else of nu_desired."""
    vehicle, u = hover
    base, tuned = Controller(OnboardModel(vehicle), {}, 0.01), Controller(OnboardModel(vehicle), {}, 0.01)
    base.reset(_outputs(u, 0))
    tuned.reset(_outputs(u, 0))
    cmd = FilterOutput(t_s=0.01)
    k_p = list(base.p["ndi.k_p_att_per_s2"])
    tuned.set_gains({"ndi.k_p_att_per_s2": [k_p[0] + 10.0, k_p[1], k_p[2]]})
    y = _outputs(u, 1, phi_rad=0.05)  # disturbed in roll, the reference still at 0
    _, st0 = base.step(cmd, y)
    _, st1 = tuned.step(cmd, y)
    e_phi = st0.euler_ref_rad[0] - 0.05
    assert st1.euler_ref_rad[0] == st0.euler_ref_rad[0]  # the reference does not see K_p
    assert abs(e_phi) > 0.04
    dnu = st1.nu_desired - st0.nu_desired
    J = np.asarray(vehicle.inertia_kgm2, float)
    # 1e-9 relative: the same float operations on both sides but for the one changed product
    np.testing.assert_allclose(dnu[2:], J[:, 0] * 10.0 * e_phi, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(dnu[:2], 0.0, atol=1e-9)


def test_set_gains_checks_range_and_refuses_start_up_values(hover):
    vehicle, _ = hover
    c = Controller(OnboardModel(vehicle), {}, 0.01)
    with pytest.raises(ParamError) as err:
        c.set_gains({"ndi.k_vy_roll_per_s": 1e9})
    assert "ndi.k_vy_roll_per_s" in str(err.value) and "[0, 10] 1/s" in str(err.value)
    assert c.p["ndi.k_vy_roll_per_s"] != 1e9
    with pytest.raises(ValueError, match="tilt.schedule_weight"):
        c.set_gains({"tilt.schedule_weight": 1.0})
    c.set_gains({"hedge.max": [1.0] * 6, "ndi.k_v_per_s": [2.0, 2.0, 2.0]})
    assert c.k_v == [2.0, 2.0, 2.0] and c._hedge_max == [1.0] * 6
    assert set(LIVE_GAINS) <= set(c.p)
    assert math.isfinite(c.p["ndi.int_max_mps"])
