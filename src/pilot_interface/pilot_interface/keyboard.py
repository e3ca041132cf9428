"""Keyboard pilot: keys move the held stick position in steps (tab:inceptor_assignment axes).

A terminal gives key presses but no releases, so the hand holds a position that each key moves
by ``keyboard.step`` (deflection units), and the heave switch is set, not held:

    w / s   stick x forward / back (accelerate / decelerate)    arrows up / down do the same
    d / a   stick y right / left                                arrows right / left do the same
    e / q   yaw twist z right / left
    space   centre x, y, z          r / f / v   heave climb / sink / hold
    h       hand off / on the stick (off: the stick returns to its zero point by itself)

The node shows HELP and a live status line (status_line: the held stick, the heave switch, the
hand and the aircraft's phase, v^C_x, h, phi, psi) on the terminal the keys are typed into.

No rclpy here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from force_feedback.hand import MODE_POSITION, HandInput
from tiltwing_common.params import Param

__all__ = ["KEYBOARD_PARAMS", "KeyboardPilot", "ARROWS", "HELP", "FlightStatus", "split_keys", "status_line"]

KEYBOARD_PARAMS = [
    Param("keyboard.step", 0.1, 0.01, 1.0, "", "deflection change per key press"),
]
ARROWS = {"\x1b[A": "w", "\x1b[B": "s", "\x1b[C": "d", "\x1b[D": "a"}
MOVES = {"w": (0, +1), "s": (0, -1), "d": (1, +1), "a": (1, -1), "e": (2, +1), "q": (2, -1)}
HEAVE = {"r": 1.0, "f": -1.0, "v": 0.0}
HELP = (
    "keys: w/s stick x (or up/down), d/a stick y (or right/left), e/q twist z, space centre, "
    "r/f/v heave climb/sink/hold, h hand off/on, Ctrl-C quit"
)


@dataclass
class KeyboardPilot:
    """Held stick position, heave switch and hand state driven by key presses."""

    step: float = 0.1
    position: list = field(default_factory=lambda: [0.0] * 3)
    dh: float = 0.0
    hand_on: bool = True

    def press(self, key: str) -> bool:
        """Apply one key (a character or an arrow escape sequence); False if the key means nothing."""
        key = ARROWS.get(key, key)
        key = key.lower() if len(key) == 1 else key
        if key in MOVES:
            i, s = MOVES[key]
            self.position[i] = max(-1.0, min(1.0, round(self.position[i] + s * self.step, 6)))
        elif key == " ":
            self.position = [0.0] * 3
        elif key in HEAVE:
            self.dh = HEAVE[key]
        elif key == "h":
            self.hand_on = not self.hand_on
        else:
            return False
        return True

    def press_all(self, text: str) -> bool:
        """Apply every key in a chunk read from the terminal; True if any of them meant something."""
        return any([self.press(k) for k in split_keys(text)])

    def hand(self) -> HandInput:
        return HandInput(hand_on=self.hand_on, mode=[MODE_POSITION] * 3, position=list(self.position), dh=self.dh)

    def status(self) -> str:
        x, y, z = self.position
        return f"x {x:+.2f}  y {y:+.2f}  z {z:+.2f}  heave {self.dh:+.0f}  hand {'on' if self.hand_on else 'OFF'}"


PHASE_NAMES = {0: "hover", 1: "transition", 2: "cruise"}


@dataclass
class FlightStatus:
    """What the pilot needs of the aircraft state (tiltwing_msgs/AircraftState): flight phase
    (PHASE_*), forward speed v^C_x (m/s, eq:vc), altitude h (m), roll phi and heading psi (rad)."""

    phase: int
    v_c_x_mps: float
    altitude_m: float
    phi_rad: float
    psi_rad: float
    on_ground: bool = False


def status_line(keys: KeyboardPilot, flight: FlightStatus | None) -> str:
    """One terminal line: the pilot's inputs, then the flight state (angles in degrees, labelled);
    'no state yet' until the first /fdm/state arrived."""
    import math

    if flight is None:
        state = "no state yet"
    else:
        phase = PHASE_NAMES.get(flight.phase, "?") + (" (on ground)" if flight.on_ground else "")
        state = (
            f"{phase}  v_x {flight.v_c_x_mps + 0.0:5.1f} m/s  h {flight.altitude_m:6.1f} m  "
            f"phi {math.degrees(flight.phi_rad) + 0.0:+5.1f} deg  psi {math.degrees(flight.psi_rad) % 360.0:5.1f} deg"
        )
    return f"{keys.status()} | {state}"


def split_keys(text: str) -> list[str]:
    """Key presses in a chunk read from a terminal: arrow escape sequences kept whole."""
    keys, i = [], 0
    while i < len(text):
        if text.startswith("\x1b[", i) and i + 2 < len(text):
            keys.append(text[i : i + 3])
            i += 3
        else:
            keys.append(text[i])
            i += 1
    return keys
