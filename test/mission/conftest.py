"""Fixtures of the mission evidence: the paper mission flown in the in-process runner, once from
the nominal start and once from a start perturbed by 1e-9 m and 1e-9 m/s (``mission`` is
parametrized over both: whatever the suite asserts of the mission must not lean on the bits of
one run, which another CPU's rounding changes by far less than that), with chain states saved at
the seeded stick-release instants and at the targeted instants, picked by flight state; and the
tally of the property-based sequences.

Environment:
  TILTWING_RELEASES            number of release instants (default 8; the full check is 50)
  TILTWING_HYPOTHESIS_PROFILE  'ci' (default: few examples) or 'long'; both draw from the run's seed (test/conftest.py)
  TILTWING_PROPERTY_SURVEY     1: fly every drawn sequence and count violations without stopping
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_tools.chain_state import FirstTouchdown, fly_recording
from tiltwing_tools.sim_chain import ChainParams

PARAMS_DIR = Path(__file__).resolve().parents[2] / "params"
MISSION = PARAMS_DIR / "missions" / "paper_mission.yaml"
RELEASE_SEED = 8
RELEASE_WINDOW_S = (1.0, 225.0)  # release instants are drawn uniformly over the nominal mission
# targeted releases in the transitions, by flight state: accelerating through 25 m/s (above 30 m),
# decelerating (after cruise) through 38 m/s (air brake saturated) and through 22 m/s
TARGETED_RELEASES = ("accelerating-25mps", "decelerating-38mps", "decelerating-22mps")
DT_S = 0.01
PERTURBATION = 1e-9  # m and m/s: the start offset of the 'perturbed' mission (module docstring)

_TALLY: dict = {"ran": 0, "failed": 0, "by_start": {}}


def release_count() -> int:
    raw = os.environ.get("TILTWING_RELEASES", "8")
    try:
        n = int(raw)
    except ValueError:
        raise pytest.UsageError(f"TILTWING_RELEASES = {raw!r} is not a whole number") from None
    if not 1 <= n <= 1000:
        raise pytest.UsageError(f"TILTWING_RELEASES = {n} must be in 1..1000")
    return n


def release_instants(n: int) -> np.ndarray:
    """The first n of the seeded draws (so the CI instants are a subset of the full 50), s."""
    return np.random.default_rng(RELEASE_SEED).uniform(*RELEASE_WINDOW_S, n)


def perturbed_ground_start(vehicle, eps: float = PERTURBATION) -> dict:
    """TiltwingModel.reset arguments: resting on the ground at the origin (gear static deflection),
    every position component offset by eps m and every body velocity component by eps m/s."""
    from tiltwing_fdm.model import ground_rest_height

    return dict(r_n_m=(eps, eps, -ground_rest_height(vehicle) + eps), v_b_mps=(eps, eps, eps))


class ReleaseInstants:
    """save_when for fly_recording: a state at the first step at or after each random release
    time, and at the first step of each TARGETED_RELEASES condition; ``labels`` names the saved
    states in flight order."""

    def __init__(self, times_s):
        self.timed = sorted((float(t), f"random{i:02d}") for i, t in enumerate(times_s))
        self.targeted = list(TARGETED_RELEASES)
        self.cruised = False
        self.labels: list[str] = []

    def __call__(self, t_s, y) -> int:
        vx = float(y.v_c_mps[0])
        self.cruised |= vx > 40.0
        hit = {
            "accelerating-25mps": not self.cruised and vx >= 25.0 and y.altitude_m > 30.0,
            "decelerating-38mps": self.cruised and vx <= 38.0,
            "decelerating-22mps": self.cruised and vx <= 22.0,
        }
        n = len(self.labels)
        while self.timed and t_s >= self.timed[0][0] - 1e-9:
            self.labels.append(self.timed.pop(0)[1])
        while self.targeted and hit[self.targeted[0]]:
            self.labels.append(self.targeted.pop(0))
        return len(self.labels) - n


@dataclass
class MissionRun:
    traj: dict
    pilot: ScriptedPilot
    params: ChainParams
    states: dict = field(default_factory=dict)  # ChainState per release id

    def state_at(self, release: str):
        """The saved state of a release id (a random one's 'randomNN', or a targeted name)."""
        assert release in self.states, f"the mission never reached the release instant {release}"
        return self.states[release]


@pytest.fixture(scope="session")
def chain_params() -> ChainParams:
    return ChainParams.from_dir(PARAMS_DIR)


@pytest.fixture(scope="session", params=["nominal", "perturbed"])
def mission(request, chain_params) -> MissionRun:
    """The paper mission with states saved at the release instants, from the nominal start or the
    perturbed one (module docstring)."""
    pilot = ScriptedPilot(load_mission(MISSION))
    instants = ReleaseInstants(release_instants(release_count()))
    reset = perturbed_ground_start(chain_params.vehicle) if request.param == "perturbed" else None
    traj, states = fly_recording(
        pilot,
        900.0,
        params=chain_params,
        dt_s=DT_S,
        save_when=instants,
        stop=lambda t, y: pilot.progress.done,
        reset=reset,
    )
    return MissionRun(traj, pilot, chain_params, dict(zip(instants.labels, states)))


@pytest.fixture(scope="session")
def touchdown(chain_params):
    """The chain at the paper mission's touchdown (first step on the ground after take-off), from
    the nominal start: the ground-handling tests fly on from it."""
    pilot = ScriptedPilot(load_mission(MISSION))
    first = FirstTouchdown()
    _, states = fly_recording(
        pilot,
        900.0,
        params=chain_params,
        dt_s=DT_S,
        save_when=first,
        stop=lambda t, y: pilot.progress.done or first.done,
    )
    assert states, "the paper mission never touched down"
    return states[0]


@pytest.fixture(scope="session")
def property_tally() -> dict:
    return _TALLY


def pytest_generate_tests(metafunc):
    if "release" in metafunc.fixturenames:
        times = [float(t) for t in release_instants(release_count())]
        ids = [f"random{i:02d}" for i in range(len(times))]
        metafunc.parametrize(
            "release",
            ids + list(TARGETED_RELEASES),
            ids=[f"{i}-{t:.1f}s" for i, t in zip(ids, times)] + list(TARGETED_RELEASES),
        )


def pytest_terminal_summary(terminalreporter):
    if _TALLY["ran"]:
        per = ", ".join(f"{k}: {v[0]} ran / {v[1]} failed" for k, v in sorted(_TALLY["by_start"].items()))
        terminalreporter.write_line(
            f"stick-sequence properties: {_TALLY['ran']} sequences flown, "
            f"{_TALLY['failed']} violated the envelope ({per})"
        )
        closest = sorted(_TALLY.get("closest", {}).items(), key=lambda kv: -kv[1][0])[:6]
        if closest:
            terminalreporter.write_line(
                "  closest approach to the envelope (largest fraction of each bound used): "
                + ", ".join(f"{name} {100 * frac:.1f} % (from {start})" for name, (frac, start) in closest)
            )
        for text in _TALLY.get("failures", []):
            terminalreporter.write_line(f"  {text}")
