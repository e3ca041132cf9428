"""Requirement 2 of sec:req: the side stick can be released at any time.

At seeded random instants of the paper mission (TILTWING_RELEASES, default 8, full check 50) and
at three instants picked by flight state in the transitions (conftest TARGETED_RELEASES), the hand
leaves the stick and the heave switch is centred. Each release is flown from the chain state
saved at that instant along the mission run (conftest ``mission``, nominal and perturbed start)
for SETTLE_S seconds. Checked:

* the envelope of tab:Vars and sec:config is never left (tiltwing_eval.envelope), and the
  allocation never commands outside the actuator limits;
* the flight state the command filter and the active stick define is reached
  (tiltwing_eval.release.expected_state; bands in test/support/release_checks.py).
A release in a steady transition keeps its speed (from the trim at 25 m/s).
"""

from __future__ import annotations

import numpy as np
import pytest
from release_checks import release_faults
from tiltwing_model.limits import actuator_limits

from tiltwing_common.phases import TRANSITION
from tiltwing_eval.envelope import actuator_command_violations, check_envelope
from tiltwing_eval.release import HandOff, expected_state
from tiltwing_fdm.trim import trim_cruise
from tiltwing_tools.chain_state import fly_from
from tiltwing_tools.sim_chain import fly

pytestmark = pytest.mark.slow
SETTLE_S = 30.0


def test_release(mission, release):
    state = mission.state_at(release)
    tr_m = mission.traj
    k = int(np.searchsorted(tr_m["t"], state.t_s))
    assert 0 < k < tr_m["t"].size, f"mission ended before the release instant {release}"
    zero_x = float(tr_m["stick.zero_point"][k - 1][0])
    expect = expected_state(
        tr_m["cmd.channel_mode"][k - 1][0], zero_x, mission.params.command_filter["stick.dead_zone"]
    )
    tr = fly_from(state, HandOff(), SETTLE_S)

    rep = check_envelope(tr)
    assert rep.ok, rep.violations
    lo, hi, rate = actuator_limits(mission.params.vehicle)
    assert actuator_command_violations(tr, lo, hi, rate) == []
    faults = release_faults(tr, expect, airborne_at_release=not bool(tr_m["y.on_ground"][k]))
    assert not faults, (
        f"released at {state.t_s:.1f} s (v^C_x {tr_m['y.v_c_mps'][k, 0]:.1f} m/s, zero point "
        f"{zero_x:.2f}, h {tr_m['y.altitude_m'][k]:.1f} m), expected {expect}: {faults}"
    )


def test_release_in_steady_transition_keeps_speed(chain_params):
    """Trimmed level flight at 25 m/s (mid transition, no acceleration commanded, stick zero point
    centred), hand off for SETTLE_S: the speed is held within 0.1 m/s and the altitude within 0.2 m
    (engineering bands), inside the envelope."""
    veh = chain_params.vehicle
    tr0 = trim_cruise(veh, 25.0, altitude_m=120.0)
    x = tr0.state()
    tr = fly(
        HandOff(),
        SETTLE_S,
        chain_params,
        reset=dict(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr0.u),
    )
    rep = check_envelope(tr)
    assert rep.ok, rep.violations
    assert np.all(tr["y.phase"] == TRANSITION)
    assert np.max(np.abs(tr["y.v_c_mps"][:, 0] - 25.0)) <= 0.1
    assert np.max(np.abs(tr["y.altitude_m"] - 120.0)) <= 0.2
