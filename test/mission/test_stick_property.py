"""No stick input breaks the envelope: property-based tests (hypothesis) in the in-process runner.

Random stick and heave sequences (steps, ramps, full deflections, rapid reversals;
pilot_interface.random_pilot) are flown for FLIGHT_S = 60 s from trimmed hover, transition and
cruise states (tiltwing_fdm.trim). For every sequence: no non-finite value, attitude and rates
within tab:Vars, v^C_x within V_min..V_max (sec:config), no ground contact faster than 2 m/s
vertical — all in tiltwing_eval.envelope — and the allocation never commands outside
the actuator limits (tiltwing_model.limits).

Settings: TILTWING_HYPOTHESIS_PROFILE=ci (default: 2 sequences per initial state, a few minutes in
all) or =long (25 per initial state). Either draws from the run's seed, a fresh one each run unless
--hypothesis-seed=N is given (test/conftest.py prints it in the header), so CI flies new sequences
every time and a failure is flown again with the printed seed. The margins of the controller's
bounds were tuned on seeds 3, 5 and 8 (docs/results.md); every other seed checks them afresh. The run prints how many sequences
were flown and how many violated the envelope. Shrinking is off (each example is a 60 s flight);
a failure reports the generated sequence as drawn.

Known defect, reported as xfail and not as a pass: from the transition start a few per cent of
the drawn sequences (3 of 75 in the seeded surveys, with this law and with the one before it)
carry the aircraft through the stall corridor with the thrusts saturated, and the pitch rate
overshoots its bound (|theta_dot| up to about 1.5 times 5 deg/s for about 0.1 s; docs/results.md
"No stick input breaks the envelope"). A sequence whose only violations are those pitch-rate
bounds from the transition start xfails with the sequence in the message; any other violation,
from any start, fails. Left open: the fix is in the law (the tilt sweep through the corridor),
not in this test.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from tiltwing_model.limits import actuator_limits

from pilot_interface.random_pilot import KINDS, Piece, SequencePilot
from tiltwing_eval.envelope import actuator_command_violations, check_envelope
from tiltwing_fdm.model import NonFiniteStateError
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_tools.sim_chain import fly

pytestmark = pytest.mark.slow
FLIGHT_S = 60.0
_common = dict(
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    print_blob=True,
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
)  # no shrinking: 60 s flights
settings.register_profile("tiltwing-mission-ci", max_examples=2, **_common)
settings.register_profile("tiltwing-mission-long", max_examples=25, **_common)
_profile = os.environ.get("TILTWING_HYPOTHESIS_PROFILE", "ci")
if _profile not in ("ci", "long"):
    raise pytest.UsageError(f"TILTWING_HYPOTHESIS_PROFILE = {_profile!r}: use 'ci' or 'long'")
PROFILE = settings.get_profile(f"tiltwing-mission-{_profile}")

deflection = st.one_of(st.sampled_from([-1.0, -0.5, 0.0, 0.5, 1.0]), st.floats(-1.0, 1.0, allow_nan=False))
pieces = st.lists(
    st.builds(
        Piece,
        kind=st.sampled_from(KINDS),
        duration_s=st.floats(0.5, 20.0),
        target=st.tuples(deflection, deflection, deflection),
        heave=st.sampled_from([-1, 0, 1]),
        period_s=st.floats(0.2, 3.0),
    ),
    min_size=1,
    max_size=10,
)

STARTS = {"hover": (0.0, 100.0), "transition": (25.0, 120.0), "cruise": (50.0, 150.0)}  # m/s, m


@pytest.fixture(scope="session")
def trims(chain_params) -> dict:
    out = {}
    for name, (v, h) in STARTS.items():
        tr = trim_hover(chain_params.vehicle, h) if v == 0.0 else trim_cruise(chain_params.vehicle, v, altitude_m=h)
        assert tr.ok, f"no trim for {name}"
        x = tr.state()
        out[name] = dict(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    return out


SURVEY = os.environ.get("TILTWING_PROPERTY_SURVEY", "") not in ("", "0")
# A survey run (TILTWING_PROPERTY_SURVEY=1) counts every sequence and never stops.


def _fly_and_check(start, seq, trims, chain_params) -> tuple[list, dict]:
    """The violations of one 60 s flight and the fraction of each envelope bound it used."""
    problems: list = []
    used: dict = {}
    try:
        tr = fly(SequencePilot(seq), FLIGHT_S, chain_params, reset=trims[start])
    except (NonFiniteStateError, ValueError) as exc:
        problems.append(f"run aborted: {exc}")
    else:
        rep = check_envelope(tr)
        problems += rep.violations
        used = rep.used
        lo, hi, rate = actuator_limits(chain_params.vehicle)
        problems += actuator_command_violations(tr, lo, hi, rate)
    return problems, used


@pytest.mark.parametrize("start", list(STARTS))
@PROFILE
@given(seq=pieces)
def test_no_stick_sequence_leaves_the_envelope(start, seq, trims, chain_params, property_tally):
    problems, used = _fly_and_check(start, seq, trims, chain_params)
    text = f"from {start}: " + "; ".join(p.describe() for p in seq) + " -> " + "; ".join(problems)
    key = (start, repr(seq))
    seen = property_tally.setdefault("seen", set())
    if key not in seen:  # hypothesis replays a failing example once to report it
        seen.add(key)
        ran, failed = property_tally["by_start"].get(start, (0, 0))
        property_tally["by_start"][start] = (ran + 1, failed + bool(problems))
        property_tally["ran"] += 1
        property_tally["failed"] += bool(problems)
        closest = property_tally.setdefault("closest", {})
        for name, frac in used.items():
            if frac > closest.get(name, (0.0, ""))[0]:
                closest[name] = (frac, start)
        if problems:  # with the sequence as Python (Piece(...)) so that it can be flown again
            property_tally.setdefault("failures", []).append(f"{text}\n    sequence: {seq!r}")
    if not SURVEY:
        if problems and start == "transition" and all(_is_pitch_rate(p) for p in problems):
            pytest.xfail(f"known defect, the stall-corridor pitch transient (docs/results.md): {text}")
        assert not problems, text


def _is_pitch_rate(problem: str) -> bool:
    """The violation text of tiltwing_eval.envelope for the Euler or body pitch rate."""
    return problem.startswith(("|theta_dot| =", "|omega_y| ="))


def _hover_flight(trims, chain_params, target, duration_s, heave=0):
    return fly(
        SequencePilot([Piece("step", duration_s, target, heave)]), duration_s, chain_params, reset=trims["hover"]
    )


def test_combined_full_deflection_in_hover_stays_in_envelope(trims, chain_params):
    """Full aft + full left + full left yaw twist held in hover, heave centred and full sink: the
    aircraft yaws at the yaw-rate limit in backward-sideward flight and stays in the envelope
    (this diverged while the hover roll lacked the frame-rotation term psi_dot v^C_x)."""
    for heave in (0, -1):  # heave switch: -1 sink
        tr = _hover_flight(trims, chain_params, (-1.0, -1.0, -1.0), 30.0, heave)
        rep = check_envelope(tr)
        assert rep.ok, (heave, rep.violations)


@pytest.mark.parametrize("case", ["full_aft", "full_left_yaw"])
def test_limit_commanded_at_the_bound_is_not_overshot(trims, chain_params, case):
    """Full aft stick (V_min) and full left stick with full left yaw twist (15 deg/s) in hover:
    the closed loop stays inside tab:Vars (the reference bounds sit a margin inside it)."""
    target = (-1.0, 0.0, 0.0) if case == "full_aft" else (0.0, -1.0, -1.0)
    tr = _hover_flight(trims, chain_params, target, 15.0)
    rep = check_envelope(tr)
    assert rep.ok, rep.violations
