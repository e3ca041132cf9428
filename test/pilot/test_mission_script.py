"""Scripted pilot and mission-script schema (pilot_interface.mission_script, sec:res:sim)."""

import math
import os

import numpy as np
import pytest

from force_feedback.hand import MODE_FORCE, MODE_POSITION
from pilot_interface.mission_script import MissionError, ScriptedPilot, load_mission, parse_mission
from tiltwing_common.aircraft_state import AircraftOutputs

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "params", "missions", "paper_mission.yaml")


def state(h=0.0, v=0.0, psi=0.0, phi=0.0, on_ground=False):
    return AircraftOutputs(
        altitude_m=h, v_c_mps=np.array([v, 0.0, 0.0]), euler_rad=np.array([phi, 0.0, psi]), on_ground=on_ground
    )


def fly(pilot, traj, t_end, dt=0.01):
    """Step the pilot along a given state trajectory traj(t); returns the hand inputs."""
    hands = []
    for n in range(int(round(t_end / dt)) + 1):
        t = n * dt
        hands.append((t, pilot.step(t, traj(t))))
        if pilot.progress.done:
            break
    return hands


def test_condition_met_ends_segment_and_next_one_starts():
    script = parse_mission(
        {
            "segments": [
                {"name": "climb", "hand": {"x": 0.2}, "heave": 1, "until": "h > 30 m", "timeout_s": 60},
                {"name": "level", "heave": 0, "duration_s": 2.0},
            ]
        }
    )
    pilot = ScriptedPilot(script)
    hands = fly(pilot, lambda t: state(h=2.0 * t), 30.0)
    assert [n for n, _ in pilot.progress.reached] == ["climb", "level"]
    t_climb = pilot.progress.reached[0][1]
    assert t_climb == pytest.approx(15.01, abs=1e-9)  # first sample with h > 30 m
    assert pilot.progress.reached[1][1] == pytest.approx(17.01, abs=1e-9)
    before = [h for t, h in hands if t < t_climb]
    after = [h for t, h in hands if t_climb <= t < 17.0]
    assert all(h.dh == 1.0 and h.mode[0] == MODE_POSITION and h.position[0] == 0.2 for h in before)
    # unlisted axes rest in the hand: force mode with no force
    assert before[0].mode[1] == MODE_FORCE and before[0].force_n[1] == 0.0 and before[0].hand_on
    assert all(h.dh == 0.0 and h.mode[0] == MODE_FORCE for h in after)
    assert pilot.progress.done and not pilot.progress.failed
    assert "complete" in pilot.progress.message


def test_condition_never_met_times_out_with_segment_named():
    script = parse_mission(
        {
            "segments": [
                {"name": "warmup", "duration_s": 1.0},
                {"name": "climb", "heave": 1, "until": "h > 30 m", "timeout_s": 10},
            ]
        }
    )
    pilot = ScriptedPilot(script)
    hands = fly(pilot, lambda t: state(h=5.0), 30.0)
    p = pilot.progress
    assert p.done and p.failed
    assert hands[-1][0] == pytest.approx(11.0, abs=0.011)
    assert "segment 2 'climb' timed out at t=11.00 s after 10 s" in p.message
    assert "'h > 30 m' not met (h = 5.00 m)" in p.message
    assert hands[-1][1].hand_on is False  # abort: the pilot lets go
    events = pilot.events()
    assert any("timed out" in e for e in events) and pilot.events() == []


def test_on_timeout_continue_goes_on_and_reports():
    script = parse_mission(
        {
            "on_timeout": "continue",
            "segments": [{"name": "a", "until": "v_c_x > 10 m/s", "timeout_s": 1}, {"name": "b", "duration_s": 1}],
        }
    )
    pilot = ScriptedPilot(script)
    fly(pilot, lambda t: state(v=0.0), 5.0)
    assert pilot.progress.done and pilot.progress.failed
    assert [n for n, _ in pilot.progress.reached] == ["b"] and len(pilot.progress.timeouts) == 1


def test_psi_turned_counts_through_the_wrap_and_sign():
    script = parse_mission({"segments": [{"name": "turn", "hand": {"y": 0.5}, "until": "psi turned 90 deg"}]})
    pilot = ScriptedPilot(script)
    rate = math.radians(10.0)
    fly(pilot, lambda t: state(psi=math.remainder(math.radians(170.0) + rate * t, 2 * math.pi)), 20.0)
    assert pilot.progress.reached[0][1] == pytest.approx(9.01, abs=1e-9)
    left = ScriptedPilot(parse_mission({"segments": [{"name": "t", "until": "psi turned -45 deg", "timeout_s": 15}]}))
    fly(left, lambda t: state(psi=rate * t), 20.0)  # turning right never satisfies a left turn
    assert left.progress.failed


def test_hold_and_or_conditions():
    script = parse_mission(
        {"segments": [{"name": "settle", "until": "phi > -2 deg and phi < 2 deg", "hold_s": 1.0, "timeout_s": 20}]}
    )
    pilot = ScriptedPilot(script)
    # phi decays through the band, bounces out once at t in [3, 3.5), then stays in
    fly(pilot, lambda t: state(phi=math.radians(5.0 if t < 2.0 or 3.0 <= t < 3.5 else 1.0)), 20.0)
    assert pilot.progress.reached[0][1] == pytest.approx(4.5, abs=0.011)
    pilot = ScriptedPilot(parse_mission({"segments": [{"name": "s", "until": "v_c_x < 2 m/s or h < 30 m"}]}))
    fly(pilot, lambda t: state(v=40.0, h=100.0 - 10.0 * t), 20.0)
    assert pilot.progress.reached[0][1] == pytest.approx(7.01, abs=1e-9)


@pytest.mark.parametrize(
    "segment, fragment",
    [
        ({"name": "a", "duration_s": 1, "speed": 3}, "unknown key"),
        ({"name": "a", "duration_s": 1, "hand": {"w": 0.1}}, "unknown axis 'w'"),
        ({"name": "a", "duration_s": 1, "hand": {"x": 1.5}}, "hand.x = 1.5 is outside"),
        ({"name": "a", "duration_s": 1, "heave": 2}, "heave = 2"),
        ({"name": "a", "duration_s": 1, "until": "h > 3 m"}, "exactly one of"),
        ({"name": "a"}, "exactly one of"),
        ({"name": "a", "until": "h > 30 km"}, "unit 'km'"),
        ({"name": "a", "until": "h > 30"}, "needs a unit"),
        ({"name": "a", "until": "altitude > 30 m"}, "unknown quantity 'altitude'"),
        ({"name": "a", "until": "h >> 30 m"}, "is not '<quantity>"),
        ({"name": "a", "until": "h > 1 m and v_c_x > 1 m/s or on_ground"}, "mixing"),
        ({"name": "a", "hand": "off", "force": {"x": 3}, "duration_s": 1}, "hand is off"),
        ({"name": "a", "hand": {"x": 0.1}, "force": {"x": 3}, "duration_s": 1}, "both a hand position and a force"),
        ({"name": "a", "duration_s": 5, "timeout_s": 2}, "shorter than duration_s"),
        ({"name": "a", "duration_s": float("nan")}, "not a finite number"),
    ],
)
def test_malformed_segment_rejected_with_segment_named(segment, fragment):
    doc = {"segments": [{"name": "ok", "duration_s": 1.0}, segment]}
    with pytest.raises(MissionError) as err:
        parse_mission(doc, "m.yaml")
    assert "m.yaml: segment 2 'a'" in str(err.value) and fragment in str(err.value)


def test_malformed_script_level_errors(tmp_path):
    with pytest.raises(MissionError, match="non-empty list"):
        parse_mission({"segments": []})
    with pytest.raises(MissionError, match="repeated: \\['a'\\]"):
        parse_mission({"segments": [{"name": "a", "duration_s": 1}, {"name": "a", "duration_s": 1}]})
    with pytest.raises(MissionError, match="cannot read"):
        load_mission(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("segments: [\n")
    with pytest.raises(MissionError, match="bad.yaml: not valid YAML"):
        load_mission(bad)


def test_paper_mission_flies_in_order_on_a_kinematic_stand_in():
    """The shipped script of sec:res:sim reaches every segment in order when the aircraft responds
    the way tab:inceptor_assignment says (stick x -> forward acceleration, y -> turn rate in cruise,
    heave -> climb rate); a plant of ideal first-order kinematics stands in for the closed loop."""
    script = load_mission(PAPER)
    assert len(script.segments) >= 10
    pilot = ScriptedPilot(script)
    dt, t = 0.05, 0.0
    h, v, psi, phi = 0.0, 0.0, 0.0, 0.0
    hand = None
    while not pilot.progress.done and t < 1500.0:
        s = state(h=h, v=v, psi=psi, phi=phi, on_ground=h <= 0.0)
        hand = pilot.step(t, s)
        dx = hand.position[0] if hand.mode[0] == MODE_POSITION else 0.0
        dy = hand.position[1] if hand.mode[1] == MODE_POSITION else 0.0
        v = min(55.0, max(0.0, v + dt * (2.5 * dx if dx < 0 else 5.0 * dx) - dt * 0.5 * v * (dx == 0) * (v < 10)))
        h = max(0.0, h + dt * 5.0 * hand.dh * (min(1.0, h / 30.0 + 0.2) if hand.dh < 0 else 1.0))
        psi_dot = math.radians(15.0) * dy if v > 37.0 else 0.0
        phi += dt * 5.0 * (math.atan(v * psi_dot / 9.81) - phi)
        psi = math.remainder(psi + dt * psi_dot, 2 * math.pi)
        t += dt
    assert pilot.progress.done and not pilot.progress.failed, pilot.progress.message
    assert [n for n, _ in pilot.progress.reached] == [s.name for s in script.segments]
    assert abs(math.degrees(psi)) > 75.0


def test_progress_events_parse_with_the_mission_job_log_pattern():
    """The mission job (tiltwing_tools.mission) reads segment progress back from these log lines."""
    from tiltwing_tools.mission import SEGMENT_LINE

    pilot = ScriptedPilot(
        parse_mission(
            {
                "segments": [
                    {"name": "climb", "heave": 1, "until": "h > 3 m", "timeout_s": 60},
                    {"name": "stuck", "until": "h > 300 m", "timeout_s": 1},
                ]
            }
        )
    )
    fly(pilot, lambda t: state(h=t), 10.0)
    found = [(m["i"], m["name"], m["what"], m["t"]) for e in pilot.events() for m in [SEGMENT_LINE.search(e)] if m]
    assert found == [
        ("1", "climb", "started", "0.00"),
        ("1", "climb", "reached", "3.01"),
        ("2", "stuck", "started", "3.01"),
        ("2", "stuck", "timed out", "4.01"),
    ]
