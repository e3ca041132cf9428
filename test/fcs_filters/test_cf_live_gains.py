"""Command-filter gains set while it runs (CommandFilter.set_gains): the altitude channel follows
v^C_z,d = -K_h (h_com - h) with the new K_h from the next step on."""

import pytest

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.params import ParamError
from tiltwing_fcs.command_filter import CommandFilter
from tiltwing_fcs.command_filter.filter import LIVE_GAINS


def _y(k):
    o = AircraftOutputs(t_s=0.01 * k, seq=k, altitude_m=50.0, h_hat_m=50.0, on_ground=False)
    o.actuators[8:10] = 1.5707963
    return o


def test_altitude_gain_set_live_applies_from_the_next_step():
    cf = CommandFilter()
    for k in range(1, 11):
        out = cf.step((0.0, 0.0, 0.0, 0.8), _y(k))  # climb: h_com runs ahead of h
    assert out.h_com_m > 50.0
    assert out.v_c_d_mps[2] == pytest.approx(-0.5 * (out.h_com_m - 50.0), rel=1e-12)
    cf.set_gains({"altitude.k_h": 2.0})
    out = cf.step((0.0, 0.0, 0.0, 0.8), _y(11))
    # 1e-12 relative: one product, the same operands
    assert out.v_c_d_mps[2] == pytest.approx(-2.0 * (out.h_com_m - 50.0), rel=1e-12)
    cf.set_gains({"lateral.trc_k_p": 0.7, "position_hold.v_max_mps": 1.0})
    assert cf.lateral.trc.k_p == 0.7 and cf.hold.v_max == 1.0


def test_set_gains_checks_range_and_refuses_start_up_values():
    cf = CommandFilter()
    with pytest.raises(ParamError, match=r"altitude.k_h.*\[0.01, 10\] 1/s"):
        cf.set_gains({"altitude.k_h": 1e9})
    assert cf.altitude.k_h == 0.5
    with pytest.raises(ValueError, match="phase.v_ht_mps"):
        cf.set_gains({"phase.v_ht_mps": 12.0})
    assert all(name in cf.p for name in LIVE_GAINS)
