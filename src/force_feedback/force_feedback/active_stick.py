"""ActiveStick: cue laws and virtual stick chained, one step per call (Force-Feedback subsection).

Each step computes the cue (zero point delta_0 and resistance R per axis, cue_laws) from the
aircraft's control-frame forward speed v^C_x (m/s), roll angle phi (rad) and the commanded forward
acceleration (m/s^2, FcsCommand.v_c_dot_d_mps2.x), then advances the virtual stick (virtual_stick)
under the pilot's hand. Used by the active_stick node and by in-process runs alike. No rclpy here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import astuple, dataclass, field
from typing import Any

from tiltwing_common.lockstep import PARTNER_PARAMS
from tiltwing_common.params import Param, Schema

from .cue_laws import CUE_SCHEMA, cue, cue_params
from .evdev_bridge import EVDEV_PARAMS
from .stick_kernels import cue_xy
from .virtual_stick import STICK_SCHEMA, StickOutput, VirtualStick

__all__ = ["ACTIVE_STICK_SCHEMA", "LIVE_CUE", "ActiveStick", "ActiveStickOutput"]

NODE_PARAMS = [
    Param(
        "backend",
        "virtual",
        choices=("virtual", "evdev"),
        doc="virtual: stick model driven by /pilot/hand; evdev: a Linux force-feedback joystick",
    ),
    Param("rate_hz", 100.0, 1.0, 2000.0, "Hz", "stick step rate (simulation time) in trigger 'timer'"),
    Param(
        "trigger",
        "timer",
        choices=("timer", "state"),
        doc="step on a sim-time timer at rate_hz, or once per /fdm/state with dt from the stamps",
    ),
    Param(
        "hand_timeout_s",
        0.5,
        0.0,
        60.0,
        "s",
        "no /pilot/hand for this long (simulation time) counts as hand off; 0 = never",
    ),
    Param(
        "hand_wait_s",
        0.0,
        0.0,
        10.0,
        "s",
        "trigger 'state' (lockstep with a pilot on simulation time, tiltwing_common.lockstep rule 7): "
        "wall time a state waits for the /pilot/hand stamped with its stamp before the stick steps "
        "with the latest hand (the pilot must answer every state: its rate_hz the loop's, as tiltwing launch "
        "sets it); 0 = step at once with the latest hand",
    ),
]
# the cue-law parameters may change while the stick runs (ActiveStick.set_cue); the stick model,
# the backend and the rates are set at start-up
LIVE_CUE = tuple(CUE_SCHEMA.names())
ACTIVE_STICK_SCHEMA = Schema(
    "active_stick", NODE_PARAMS + PARTNER_PARAMS + list(CUE_SCHEMA) + list(STICK_SCHEMA) + EVDEV_PARAMS
)


@dataclass
class ActiveStickOutput:
    stick: StickOutput
    zero_point: list = field(default_factory=lambda: [0.0] * 3)
    resistance: list = field(default_factory=lambda: [0.0] * 3)
    base_resistance: float = 0.25


class ActiveStick:
    """Cue + virtual stick, parameters from ACTIVE_STICK_SCHEMA (or its cue./stick. subsets)."""

    def __init__(self, params: Mapping[str, Any] | None = None, dt_s: float = 0.01):
        params = dict(params or {})
        self.cue_params = cue_params(params)
        self._cue_values = {k: params[k] for k in LIVE_CUE if k in params}
        self.stick = VirtualStick(params, dt_s)
        self._cue_of, self._cue_args = None, ()

    def set_cue(self, changes: Mapping[str, Any]) -> None:
        """Take new cue-law values (CUE_SCHEMA names) from the next step on; ParamError (naming
        the parameter and its range, or the violated relation such as phi_lim < phi_max) leaves
        the cue as it was."""
        bad = sorted(set(changes) - set(LIVE_CUE))
        if bad:
            raise ValueError(f"not tunable while running: {', '.join(bad)}")
        self.cue_params = cue_params({**self._cue_values, **changes})
        self._cue_values.update(changes)

    def cue(self, v_c_x_mps: float, phi_rad: float, v_c_dot_x_cmd_mps2: float) -> tuple[list, list]:
        return cue(v_c_x_mps, phi_rad, v_c_dot_x_cmd_mps2, self.cue_params)

    def step(
        self, hand, v_c_x_mps: float, phi_rad: float, v_c_dot_x_cmd_mps2: float, dt_s: float | None = None
    ) -> ActiveStickOutput:
        """One step: cue from the state and command (cue_laws.cue, compiled: stick_kernels.cue_xy),
        stick moved by the hand under that cue."""
        cp = self.cue_params
        if cp is not self._cue_of:  # the CueParams values in their order, for the compiled cue
            self._cue_of, self._cue_args = cp, astuple(cp)
        d0x, d0y, rx, ry = cue_xy(v_c_x_mps, phi_rad, v_c_dot_x_cmd_mps2, *self._cue_args)
        d0, r = [d0x, d0y, 0.0], [rx, ry, 0.0]
        out = self.stick.step(hand, d0, r, dt_s)
        return ActiveStickOutput(out, d0, r, cp.base_resistance)
