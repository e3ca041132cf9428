"""Stick release across the whole transition, by speed, with the actuators slower and faster.

The paper mission is flown in the in-process chain with the plant's actuator time constants
(thrust, tilt, elevons, air brake) scaled by 0.7, 1 and 1.3 while the controller keeps its
nominal onboard model. Along the decelerating transition (after cruise) the chain is saved at
every 0.5 m/s from V_t/c = 37 m/s down to 10.5 m/s (just above V_h/t = 10 m/s), along the
accelerating one (above 30 m) at every 2 m/s from 10.5 to 34.5 m/s, and from each state the hand
leaves the stick for 30 s. Each release must end where the command filter and the active stick
say (tiltwing_eval.release.expected_state): in a decelerating transition the released stick
rests aft of its dead zone and the flight ends in stationary hover, in an accelerating one forward
of it and the flight ends in steady cruise above V_t/c; where the zero point was inside the dead
zone either end state is right. Bands: test/support/release_checks.py. The envelope of tab:Vars
holds throughout.
"""

from __future__ import annotations

import numpy as np
import pytest
from release_checks import release_faults

from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_eval.envelope import check_envelope
from tiltwing_eval.release import CRUISE_EXPECTED, HOVER_EXPECTED, HandOff, expected_state
from tiltwing_tools.chain_state import fly_from, fly_recording

pytestmark = pytest.mark.slow
TAUS = ("act.thrust_tau_s", "act.tilt_tau_s", "act.elevon_tau_s", "act.airbrake_tau_s")
SETTLE_S = 30.0


class SpeedInstants:
    """save_when: a state the first time v^C_x passes each speed of ``speeds_mps`` in the
    direction of the sweep (decelerating: after the aircraft has cruised above 40 m/s;
    accelerating: above 30 m, before the cruise)."""

    def __init__(self, speeds_mps, decelerating: bool):
        self.pending = sorted(speeds_mps, reverse=decelerating)
        self.decelerating = decelerating
        self.cruised = False

    def __call__(self, t_s, y) -> int:
        vx = float(y.v_c_mps[0])
        self.cruised |= vx > 40.0
        n = 0
        while self.pending and (
            (self.decelerating and self.cruised and vx <= self.pending[0])
            or (not self.decelerating and not self.cruised and y.altitude_m > 30.0 and vx >= self.pending[0])
        ):
            self.pending.pop(0)
            n += 1
        return n


@pytest.mark.parametrize("direction", ["decelerating", "accelerating"])
@pytest.mark.parametrize("tau_scale", [1.0, 0.7, 1.3])
def test_release_anywhere_in_the_transition_ends_in_hover_or_cruise(chain_params, params_dir, tau_scale, direction):
    decel = direction == "decelerating"
    speeds = list(np.arange(37.0, 10.49, -0.5)) if decel else list(np.arange(10.5, 36.51, 2.0))
    veh = chain_params.vehicle
    plant = veh.replace(**{k: veh[k] * tau_scale for k in TAUS})
    instants = SpeedInstants(speeds, decel)
    pilot = ScriptedPilot(load_mission(params_dir / "missions" / "paper_mission.yaml"))
    traj, states = fly_recording(
        pilot,
        900.0,
        params=chain_params,
        save_when=instants,
        plant_vehicle=plant,
        stop=lambda t, y: pilot.progress.done or not instants.pending,
    )
    assert len(states) == len(speeds), f"the mission never passed {instants.pending} m/s"
    dead_zone = chain_params.command_filter["stick.dead_zone"]
    failures, outcomes = [], {}
    for v, st in zip(speeds, states):
        k = int(np.searchsorted(traj["t"], st.t_s))
        zero_x = float(traj["stick.zero_point"][k - 1][0])
        expect = expected_state(traj["cmd.channel_mode"][k - 1][0], zero_x, dead_zone)
        outcomes[expect] = outcomes.get(expect, 0) + 1
        tr = fly_from(st, HandOff(), SETTLE_S)
        rep = check_envelope(tr)
        faults = release_faults(tr, expect, airborne_at_release=True) + ([] if rep.ok else [str(rep.violations)])
        if faults:
            failures.append(f"{v:.1f} m/s (zero point {zero_x:+.2f}, expected {expect}): {faults}")
    assert not failures, "\n".join(failures)
    # the sweep is the transition's: nearly every release has a definite end state in its direction
    definite = outcomes.get(HOVER_EXPECTED if decel else CRUISE_EXPECTED, 0)
    assert definite >= len(speeds) - 2, outcomes
