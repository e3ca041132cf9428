"""Clearance campaign specifications (``tiltwing campaign SPEC.yaml``): what varies, and the cases.

A spec is a YAML file::

    name: release_sweep            # names the output folder
    seed: 20261218                 # base seed: case i draws from numpy SeedSequence(seed).spawn(n)[i]
    pilot: mission                 # mission (a mission script, default the paper mission) or random_sticks
    mission: params/missions/paper_mission.yaml   # optional, relative to the spec's folder
    t_max_s: 400                   # simulated seconds at most per run
    rate_hz: 100                   # integration and control rate
    grid:                          # every combination of these values (optional)
      release.at_v_c_x_mps: [20.0, 30.0]
    random:                        # n random draws (optional; with a grid: n draws per grid point)
      n: 10
      factors:
        plant.mass_kg: {uniform: [0.8, 1.2]}
        release.direction: {choice: [accelerating, decelerating]}

Factors (each a value per case; grid values or a distribution {uniform: [a, b]}, {normal:
[mean, sd]}, {choice: [...]}, {integer: [a, b]} (a whole number a..b, both included: a seed of
the run's own, e.g. param.environment.turbulence.seed)):

* ``release.at_v_c_x_mps`` (m/s), ``release.direction`` (accelerating | decelerating),
  ``release.settle_s`` (s, default 30): the stick is let go (hand off, heave centred) the first
  time v^C_x passes the speed in that direction; the run goes on settle_s more.
* ``plant.<aircraft key>``: a factor on that number of the plant (the simulated aircraft) only,
  so the controller's onboard model no longer matches it (model mismatch, e.g. plant.mass_kg).
* ``param.<file>.<key>``: the value of a key of params/<file>.yaml (aircraft, controller,
  command_filter, force_feedback, sensors) for plant and controller alike (a changed design);
  ``param.sensors.<key>`` is the key ``sensors.<key>`` of sensors.yaml (``param.sensors.seed``);
  of environment (``param.environment.turbulence.seed``, ``param.environment.wind.speed_mps``)
  for the plant, the only reader of the wind; of onboard_model for the controller's model only,
  e.g. its mismatch factors (``param.onboard_model.mismatch.mass: {uniform: [0.8, 1.2]}``: the
  controller inverts a lighter or heavier aircraft than it flies).
* ``sticks.seed``: random stick sequences (pilot random_sticks) are drawn from the case's own
  seed; ``sticks.pieces`` [min, max] pieces of ``sticks.piece_s`` [min, max] s each, after a
  ``sticks.climb_s`` (s, default 12) climb from the ground.

Every case is a plain dict (picklable: it crosses process and cluster boundaries) and carries
its seed, so a run repeats wherever it runs. No rclpy here.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

PILOTS = ("mission", "random_sticks")
PARAM_FILES = ("aircraft", "onboard_model", "controller", "command_filter", "force_feedback", "sensors", "environment")
RELEASE_KEYS = ("release.at_v_c_x_mps", "release.direction", "release.settle_s")
STICK_KEYS = ("sticks.pieces", "sticks.piece_s", "sticks.climb_s")
DISTRIBUTIONS = ("uniform", "normal", "choice", "integer")


class SpecError(ValueError):
    """A campaign spec that cannot be run; the message names the file and the key."""


@dataclass
class CampaignSpec:
    name: str
    seed: int
    pilot: str = "mission"
    mission: str | None = None
    t_max_s: float = 400.0
    rate_hz: float = 100.0
    grid: dict = field(default_factory=dict)
    n_random: int = 0
    random: dict = field(default_factory=dict)
    fixed: dict = field(default_factory=dict)  # sticks.* settings (not varied)
    source: str = ""

    def digest(self) -> str:
        """Hash of everything that decides the cases and their runs (resume checks it)."""
        d = {
            k: getattr(self, k)
            for k in ("name", "seed", "pilot", "mission", "t_max_s", "rate_hz", "grid", "n_random", "random", "fixed")
        }
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _check_factor(where: str, key: str) -> None:
    if key in RELEASE_KEYS or key == "sticks.seed":
        return
    head, _, rest = key.partition(".")
    if head == "plant" and rest:
        return
    if head == "param":
        file, _, k = rest.partition(".")
        if file in PARAM_FILES and k:
            return
        raise SpecError(f"{where}: factor {key!r}: param.<file>.<key> with <file> one of {', '.join(PARAM_FILES)}")
    raise SpecError(
        f"{where}: unknown factor {key!r}; factors are {', '.join(RELEASE_KEYS)}, plant.<key>, "
        "param.<file>.<key>, sticks.seed"
    )


def load_spec(path: str | Path) -> CampaignSpec:
    """Read and check a spec (module docstring); SpecError naming the file and the key."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SpecError(f"{path}: cannot read the campaign spec ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise SpecError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise SpecError(f"{path}: a campaign spec is a mapping (name, seed, pilot, grid, random, ...)")
    known = {"name", "seed", "pilot", "mission", "t_max_s", "rate_hz", "grid", "random", "sticks"}
    for key in doc:
        if key not in known:
            raise SpecError(f"{path}: unknown key {key!r}; keys are {', '.join(sorted(known))}")
    for key in ("name", "seed"):
        if key not in doc:
            raise SpecError(f"{path}: {key!r} is missing")
    if not isinstance(doc["seed"], int) or doc["seed"] < 0:
        raise SpecError(f"{path}: seed = {doc['seed']!r} must be a whole number >= 0")
    pilot = doc.get("pilot", "mission")
    if pilot not in PILOTS:
        raise SpecError(f"{path}: pilot = {pilot!r} must be one of {', '.join(PILOTS)}")
    mission = doc.get("mission")
    if mission is not None:
        mission = str((path.parent / mission).resolve()) if not Path(mission).is_absolute() else mission
        if not Path(mission).is_file():
            raise SpecError(f"{path}: mission = {doc['mission']!r}: no such file")
    spec = CampaignSpec(
        name=str(doc["name"]),
        seed=int(doc["seed"]),
        pilot=pilot,
        mission=mission,
        t_max_s=_positive(path, doc, "t_max_s", 400.0),
        rate_hz=_positive(path, doc, "rate_hz", 100.0),
        source=str(path),
    )
    grid = doc.get("grid") or {}
    if not isinstance(grid, dict):
        raise SpecError(f"{path}: grid must map factor names to lists of values")
    for key, values in grid.items():
        _check_factor(f"{path}: grid", key)
        if not isinstance(values, list) or not values:
            raise SpecError(f"{path}: grid.{key} must be a non-empty list of values")
    spec.grid = grid
    rnd = doc.get("random") or {}
    if rnd:
        if not isinstance(rnd, dict) or not isinstance(rnd.get("n"), int) or rnd["n"] < 1:
            raise SpecError(f"{path}: random needs n (a whole number >= 1) and factors")
        spec.n_random = rnd["n"]
        for key, dist in (rnd.get("factors") or {}).items():
            _check_factor(f"{path}: random.factors", key)
            if not (isinstance(dist, dict) and len(dist) == 1 and next(iter(dist)) in DISTRIBUTIONS):
                raise SpecError(
                    f"{path}: random.factors.{key} must be one of "
                    "{uniform: [a, b]}, {normal: [mean, sd]}, {choice: [...]}, {integer: [a, b]}"
                )
            kind, args = next(iter(dist.items()))
            if kind in ("uniform", "normal") and not (
                isinstance(args, list) and len(args) == 2 and all(isinstance(a, (int, float)) for a in args)
            ):
                raise SpecError(f"{path}: random.factors.{key}.{kind} needs two numbers")
            if kind == "integer" and not (
                isinstance(args, list)
                and len(args) == 2
                and all(isinstance(a, int) and not isinstance(a, bool) for a in args)
                and args[0] <= args[1]
            ):
                raise SpecError(f"{path}: random.factors.{key}.integer needs two whole numbers a <= b")
            if kind == "choice" and not (isinstance(args, list) and args):
                raise SpecError(f"{path}: random.factors.{key}.choice needs a non-empty list")
            spec.random[key] = (kind, args)
    sticks = doc.get("sticks") or {}
    for key, value in sticks.items():
        if f"sticks.{key}" not in STICK_KEYS:
            raise SpecError(f"{path}: unknown sticks.{key}; keys are {', '.join(STICK_KEYS)}")
        spec.fixed[f"sticks.{key}"] = value
    if pilot == "random_sticks":
        spec.fixed.setdefault("sticks.pieces", [3, 6])
        spec.fixed.setdefault("sticks.piece_s", [2.0, 6.0])
        spec.fixed.setdefault("sticks.climb_s", 12.0)
    return spec


def _positive(path, doc, key, default) -> float:
    v = doc.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
        raise SpecError(f"{path}: {key} = {v!r} must be a number > 0")
    return float(v)


def _draw(rng: np.random.Generator, kind: str, args):
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if kind == "normal":
        return float(rng.normal(args[0], args[1]))
    if kind == "integer":
        return int(rng.integers(args[0], args[1], endpoint=True))
    return args[int(rng.integers(len(args)))]


def cases(spec: CampaignSpec) -> list[dict]:
    """Every case of the campaign: {'run_id', 'seed', 'inputs': {factor: value}} in a fixed order.

    Grid points in the order of the spec (the last factor varies fastest); with random factors,
    n draws per grid point. Case i's seed is SeedSequence(spec.seed).spawn(total)[i]'s first
    word, and its random factors (and stick sequence) are drawn from it, so adding a case at the
    end leaves the others as they were."""
    keys = list(spec.grid)
    points = [dict(zip(keys, combo)) for combo in itertools.product(*(spec.grid[k] for k in keys))] or [{}]
    per_point = max(spec.n_random, 1)
    total = len(points) * per_point
    seqs = np.random.SeedSequence(spec.seed).spawn(total)
    out = []
    for i, seq in enumerate(seqs):
        seed = int(seq.generate_state(1)[0])
        rng = np.random.default_rng(seed)
        inputs = dict(points[i // per_point])
        for key, (kind, args) in spec.random.items():
            inputs[key] = _draw(rng, kind, args)
        if spec.pilot == "random_sticks":
            inputs.setdefault("sticks.seed", seed)
        out.append({"run_id": f"r{i:05d}", "seed": seed, "inputs": inputs})
    return out
