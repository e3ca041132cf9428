"""Ground handling with weight on wheels (tiltwing_fcs CONTROLLER.md "Ground handling"), in the
in-process chain (pilot -> active stick -> command filter -> controller -> fdm).

Requirements and the reasons of their bounds:
* on the ground with any held stick and heave (sink or hold) the aircraft stays where it is:
  ground speed <= 0.2 m/s and drift <= 0.5 m over 60 s (the ground-handling requirement);
* take-off with the stick deflected does not slide or tip: until the gear is clear, ground speed
  <= 0.2 m/s, drift <= 0.1 m (the skids' regularised friction creeps at v_eps = 0.3 m/s per
  friction force mu N, and lift-off takes about 1 s), attitude within 1 deg of level (a tip-over
  on these skids needs atan(0.9 m / 1 m) = 42 deg of roll) and heading within 0.5 deg;
* a landing with 3 m/s of ground speed left stops within 3 m (a few metres; the skids on
  concrete, mu = 0.5, stop 3 m/s within 0.9 m once they carry the whole weight);
* every run inside the envelope of tab:Vars (tiltwing_eval.envelope.check_envelope).
Instants are picked by flight state (the touchdown is the first step on the ground after
take-off), never by a clock time.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from pilot_interface.mission_script import ScriptedPilot, parse_mission
from pilot_interface.random_pilot import Piece, SequencePilot
from tiltwing_eval.envelope import check_envelope
from tiltwing_fdm.model import ground_rest_height
from tiltwing_fdm.trim import trim_hover
from tiltwing_tools.chain_state import fly_from
from tiltwing_tools.sim_chain import fly

pytestmark = pytest.mark.slow

V_GND_MAX_MPS = 0.2  # ground-handling requirement: stays where it is
DRIFT_MAX_M = 0.5  # ground-handling requirement, over 60 s
HOLD_S = 60.0


def _drift_m(traj, k0: int = 0) -> float:
    """Largest horizontal distance (m) from the position at row k0."""
    r = traj["y.r_n_m"][k0:, :2]
    return float(np.hypot(*(r - r[0]).T).max())


def _assert_stays_put(traj, what: str):
    v_gnd = traj["y.v_gnd_mps"]
    assert traj["y.on_ground"].all(), f"{what}: left the ground"
    assert v_gnd.max() <= V_GND_MAX_MPS, f"{what}: ground speed {v_gnd.max():.3f} m/s"
    assert _drift_m(traj) <= DRIFT_MAX_M, f"{what}: drifted {_drift_m(traj):.3f} m"
    rep = check_envelope(traj)
    assert not rep.violations, f"{what}: {rep.violations}"


def test_paper_mission_touchdown_state_is_the_first_step_on_the_ground(touchdown):
    st = touchdown
    assert st is not None, "the paper mission never touched down"
    y = st.model.outputs()
    assert y.on_ground and 0.0 < y.v_n_mps[2] < 1.0  # touchdown requirement: sink below 1 m/s


def test_sink_held_60_s_after_the_paper_mission_touchdown_stays_put(touchdown):
    traj = fly_from(touchdown, SequencePilot([Piece("step", HOLD_S, (0.0, 0.0, 0.0), heave=-1)]), HOLD_S)
    _assert_stays_put(traj, "sink held after the paper mission's touchdown")
    # the mechanism: ground idle and hover tilt (no force against the ground), nothing wound up
    u = traj["u_actual"][-1]
    assert np.all(u[:8] <= 1e-6) and np.allclose(u[8:10], math.pi / 2, atol=1e-6)
    assert traj["status.solver_status_text"][-1].startswith("ground hold")


STICKS = list(itertools.product((-1.0, 0.0, 1.0), repeat=3))


@pytest.mark.parametrize("heave", [-1, 0], ids=["sink", "hold"])
@pytest.mark.parametrize("stick", STICKS, ids=[f"x{x:+.0f}y{y:+.0f}z{z:+.0f}" for x, y, z in STICKS])
def test_any_held_stick_and_heave_on_the_ground_stays_put(touchdown, stick, heave):
    traj = fly_from(touchdown, SequencePilot([Piece("step", HOLD_S, stick, heave=heave)]), HOLD_S)
    _assert_stays_put(traj, f"stick {stick} heave {heave:+d} after touchdown")
    psi = traj["y.euler_rad"][:, 2]
    assert abs(psi[-1] - psi[0]) < math.radians(0.5), "the yaw stick turned the aircraft on the ground"


TAKEOFF_STICKS = [
    (1.0, 0.0, 0.0),
    (-1.0, 0.0, 0.0),
    (0.0, 1.0, 0.0),
    (0.0, -1.0, 0.0),
    (0.0, 0.0, 1.0),
    (1.0, 1.0, 1.0),
    (-1.0, -1.0, -1.0),
]


@pytest.mark.parametrize("stick", TAKEOFF_STICKS, ids=[f"x{x:+.0f}y{y:+.0f}z{z:+.0f}" for x, y, z in TAKEOFF_STICKS])
def test_takeoff_with_deflected_stick_does_not_slide_or_tip(chain_params, stick):
    """From rest on the ground (the mission's start), stick deflected and heave up held."""
    traj = fly(SequencePilot([Piece("step", 12.0, stick, heave=1)]), 12.0, params=chain_params)
    air = np.nonzero(~traj["y.on_ground"].astype(bool))[0]
    assert air.size, "did not lift off"
    k = int(air[0])  # first step with the gear clear
    assert traj["y.altitude_m"][-1] > 10.0, "did not climb away"
    ground = slice(0, k)
    assert traj["y.v_gnd_mps"][ground].max() <= V_GND_MAX_MPS
    assert _drift_m({"y.r_n_m": traj["y.r_n_m"][ground]}) <= 0.1
    e = traj["y.euler_rad"][ground]
    assert np.abs(e[:, :2]).max() < math.radians(1.0), "tipped on the gear"
    assert abs(e[-1, 2] - e[0, 2]) < math.radians(0.5), "turned on the gear"
    rep = check_envelope(traj)
    assert not rep.violations, rep.violations


def test_landing_with_3_mps_forward_speed_stops_within_a_few_metres(chain_params):
    """Hover trim 0.15 m above the ground with 3.3 m/s forward and 0.3 m/s sink, sink held: the
    command filter and controller start from that state (their reset), the touchdown keeps
    about 3 m/s (checked), the skids stop it."""
    veh = chain_params.vehicle
    h0 = ground_rest_height(veh) + 0.15
    traj = fly(
        SequencePilot([Piece("step", 20.0, (0.0, 0.0, 0.0), heave=-1)]),
        20.0,
        params=chain_params,
        reset=dict(r_n_m=(0.0, 0.0, -h0), v_b_mps=(3.3, 0.0, 0.3), u=trim_hover(veh).u),
    )
    og = traj["y.on_ground"].astype(bool)
    k = int(np.nonzero(og)[0][0])
    assert traj["y.v_gnd_mps"][k] >= 2.9, "precondition: touchdown with about 3 m/s"
    assert og[k:].all(), "bounced off the ground"
    assert _drift_m(traj, k) <= 3.0
    assert traj["y.v_gnd_mps"][-1] <= 0.01  # at rest at the end
    rep = check_envelope(traj)
    assert not rep.violations, rep.violations


HOP = {
    "name": "short_hop",
    "default_timeout_s": 60,
    "on_timeout": "abort",
    "segments": [
        {"name": "ground", "hand": {"x": 0.0, "y": 0.0, "z": 0.0}, "heave": 0, "duration_s": 2.0},
        {"name": "climb", "hand": {"x": 0.0, "y": 0.0, "z": 0.0}, "heave": 1, "until": "h > 12 m", "timeout_s": 30},
        {"name": "hover", "hand": {"x": 0.0, "y": 0.0, "z": 0.0}, "heave": 0, "duration_s": 5.0},
        {"name": "land", "hand": {"x": 0.0, "y": 0.0, "z": 0.0}, "heave": -1, "until": "on_ground", "timeout_s": 120},
        {"name": "sink_held", "hand": {"x": 0.0, "y": 0.0, "z": 0.0}, "heave": -1, "duration_s": HOLD_S},
    ],
}


def test_short_hop_with_sink_held_after_touchdown_stays_put(chain_params):
    pilot = ScriptedPilot(parse_mission(HOP, "short_hop"))
    traj = fly(pilot, 200.0, params=chain_params, stop=lambda t, y: pilot.progress.done)
    assert pilot.progress.done and not pilot.progress.failed, pilot.progress.message
    og = traj["y.on_ground"].astype(bool)
    k_air = int(np.nonzero(~og)[0][0])
    k = k_air + int(np.nonzero(og[k_air:])[0][0])  # touchdown: first step on the ground after take-off
    after = {key: v[k:] for key, v in traj.items() if isinstance(v, np.ndarray) and v.shape[:1] == og.shape}
    assert after["t"][-1] - after["t"][0] >= HOLD_S - 0.5
    _assert_stays_put(after, "short hop, sink held after touchdown")
    rep = check_envelope(traj)
    assert not rep.violations, rep.violations
