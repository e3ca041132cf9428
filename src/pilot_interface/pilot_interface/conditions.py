"""End conditions of mission-script segments, parsed from short texts on the aircraft state.

Grammar (one clause, or clauses joined all by `` and `` or all by `` or ``):

* ``<quantity> <op> <value> <unit>`` with op one of ``< <= > >=``, e.g. ``h > 30 m``,
  ``v_c_x > 45 m/s``, ``phi < 2 deg``, ``climb_rate < 0.2 m/s``;
* ``psi turned <value> deg``: the heading has turned by at least value since the segment started
  (signed: + right, - left; unwrapped, so turns through +-180 deg count correctly);
* ``on_ground`` / ``airborne``.

Quantities come from tiltwing_common.aircraft_state.AircraftOutputs (SI, radians); units are converted at
this edge (m, ft; m/s, kt, km/h; deg, rad; g). No rclpy here.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["ConditionError", "Condition", "parse_condition", "QUANTITIES"]


class ConditionError(ValueError):
    """A condition text cannot be parsed; the message says why and what is allowed."""


# name -> (getter on AircraftOutputs, dimension)
QUANTITIES: dict[str, tuple[Callable, str]] = {
    "h": (lambda o: o.altitude_m, "length"),
    "h_hat": (lambda o: o.h_hat_m, "length"),
    "v_c_x": (lambda o: o.v_c_mps[0], "speed"),
    "v_c_y": (lambda o: o.v_c_mps[1], "speed"),
    "v_c_z": (lambda o: o.v_c_mps[2], "speed"),
    "climb_rate": (lambda o: -o.v_n_mps[2], "speed"),
    "v_tas": (lambda o: o.v_tas_mps, "speed"),
    "v_cas": (lambda o: o.v_cas_mps, "speed"),
    "v_gnd": (lambda o: o.v_gnd_mps, "speed"),
    "phi": (lambda o: o.euler_rad[0], "angle"),
    "theta": (lambda o: o.euler_rad[1], "angle"),
    "psi": (lambda o: o.euler_rad[2], "angle"),
    "gamma": (lambda o: o.gamma_rad, "angle"),
    "chi": (lambda o: o.chi_rad, "angle"),
    "n_z": (lambda o: o.n_b[2], "load"),
}
UNITS = {
    "length": {"m": 1.0, "ft": 0.3048},
    "speed": {"m/s": 1.0, "kt": 1852.0 / 3600.0, "km/h": 1.0 / 3.6},
    "angle": {"deg": math.pi / 180.0, "rad": 1.0},
    "load": {"g": 1.0},
}
OPS = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b}
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_CMP = re.compile(rf"^(\w+)\s*(<=|>=|<|>)\s*({_NUM})\s*(\S+)?$")
_TURN = re.compile(rf"^psi\s+turned\s+({_NUM})\s*(\S+)?$")


def _unit(dim: str, unit: str | None, text: str) -> float:
    allowed = ", ".join(UNITS[dim])
    if unit is None:
        raise ConditionError(f"{text!r}: the value needs a unit ({allowed})")
    if unit not in UNITS[dim]:
        raise ConditionError(f"{text!r}: unit {unit!r} is not one of {allowed}")
    return UNITS[dim][unit]


@dataclass
class _Clause:
    text: str
    kind: str  # "cmp", "turn", "ground"
    quantity: str = ""
    op: str = ""
    value_si: float = 0.0
    scale: float = 1.0  # SI per display unit
    unit: str = ""
    ground: bool = True
    psi_prev: float = 0.0
    turned: float = 0.0

    def reset(self, outputs) -> None:
        if self.kind == "turn":
            self.psi_prev = float(outputs.euler_rad[2])
            self.turned = 0.0

    def met(self, outputs) -> bool:
        if self.kind == "ground":
            return bool(outputs.on_ground) == self.ground
        if self.kind == "turn":
            psi = float(outputs.euler_rad[2])
            self.turned += math.remainder(psi - self.psi_prev, 2.0 * math.pi)
            self.psi_prev = psi
            return self.turned >= self.value_si if self.value_si >= 0 else self.turned <= self.value_si
        value = float(QUANTITIES[self.quantity][0](outputs))
        return not math.isnan(value) and OPS[self.op](value, self.value_si)

    def status(self, outputs) -> str:
        if self.kind == "ground":
            return f"on_ground = {bool(outputs.on_ground)}"
        if self.kind == "turn":
            return f"psi turned {self.turned / self.scale:.1f} {self.unit}"
        return f"{self.quantity} = {float(QUANTITIES[self.quantity][0](outputs)) / self.scale:.2f} {self.unit}"


def _clause(text: str) -> _Clause:
    t = text.strip()
    if t in ("on_ground", "airborne"):
        return _Clause(t, "ground", ground=(t == "on_ground"))
    m = _TURN.match(t)
    if m:
        scale = _unit("angle", m.group(2), t)
        return _Clause(t, "turn", value_si=float(m.group(1)) * scale, scale=scale, unit=m.group(2))
    m = _CMP.match(t)
    if not m:
        raise ConditionError(
            f"{t!r} is not '<quantity> <op> <value> <unit>', 'psi turned <value> deg', 'on_ground' or 'airborne'"
        )
    name, op, value, unit = m.groups()
    if name not in QUANTITIES:
        raise ConditionError(f"{t!r}: unknown quantity {name!r}; known: {', '.join(QUANTITIES)}")
    scale = _unit(QUANTITIES[name][1], unit, t)
    return _Clause(t, "cmp", quantity=name, op=op, value_si=float(value) * scale, scale=scale, unit=unit)


class Condition:
    """A parsed end condition; call reset(outputs) when its segment starts, then met(outputs)."""

    def __init__(self, text: str):
        if not isinstance(text, str) or not text.strip():
            raise ConditionError(f"{text!r}: a condition is a non-empty text such as 'h > 30 m'")
        self.text = text.strip()
        has_and, has_or = " and " in self.text, " or " in self.text
        if has_and and has_or:
            raise ConditionError(f"{self.text!r}: mixing 'and' and 'or' is ambiguous; split the segment")
        self.join = "or" if has_or else "and"
        self.clauses = [_clause(c) for c in self.text.split(f" {self.join} ")]

    def reset(self, outputs) -> None:
        for c in self.clauses:
            c.reset(outputs)

    def met(self, outputs) -> bool:
        results = [c.met(outputs) for c in self.clauses]  # every clause updates (turn tracking)
        return any(results) if self.join == "or" else all(results)

    def status(self, outputs) -> str:
        """What the state is now, in the condition's own units (for progress and timeout messages)."""
        return ", ".join(c.status(outputs) for c in self.clauses)


def parse_condition(text: str) -> Condition:
    """Condition from its text (raises ConditionError naming the clause)."""
    return Condition(text)
