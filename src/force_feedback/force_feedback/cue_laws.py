"""Force-feedback cue laws of the active side stick (Force-Feedback subsection of sec:pilotcontrol).

Per stick axis x (longitudinal), y (lateral), z (yaw twist) the stick is configured by a zero
point delta_0 in [-1, 1] (where its spring pulls to) and a resistance R in [0, 1] that comes on
top of a base resistance (the paper uses 0.25; ``base_resistance``).

Lateral axis, from the roll angle phi (rad) with a limit angle phi_lim < phi_max:

    delta_0,y = sign(phi) (|phi| - phi_lim) / (phi_max - phi_lim)   if v^C_x > V_h/t and |phi| > phi_lim
              = 0                                                    otherwise
    R_y       = |phi| / phi_lim   if |phi| <= phi_lim,   1 otherwise

The paper prints the active branch as ``-sign(phi) (phi_lim - phi) / (phi_max - phi_lim)``. For
phi > 0 that is the expression above; for phi < 0 the printed form would give a positive value
of (phi_lim + |phi|)/(phi_max - phi_lim), jumping at -phi_lim and breaking the mirror symmetry of a
left and a right bank. We read it with |phi| (odd in phi, continuous at +-phi_lim): the zero point
follows the bank ("with_roll"). ``lat_zero_point_direction = against_roll`` flips the sign (zero
point towards wings level) for studies; the default is the paper's printed sign.

Longitudinal axis, from the control-frame forward speed v^C_x (m/s, eq:vc) over the transition band
[V_h/t, V_t/c] with a blending width Delta V_ffb, signed by the commanded forward acceleration
vdot^C_x,c (m/s^2, FcsCommand.v_c_dot_d_mps2.x):

    delta_0,x = s * ( (v - V_h/t)/dV     on [V_h/t, V_h/t + dV)
                      1                  on [V_h/t + dV, V_t/c - dV]
                      (V_t/c - v)/dV     on (V_t/c - dV, V_t/c]
                      0                  otherwise )
    R_x       =       1 + (v - V_h/t)/dV on [V_h/t - dV, V_h/t)
                      (V_t/c - v)/dV     on [V_t/c - dV, V_t/c)
                      1                  on [V_h/t, V_t/c - dV)
                      0                  otherwise

Capture margin (a departure from the paper, ``cue.capture_margin_mps``, Delta V_cap): the
zero-point band above is widened by Delta V_cap at both ends, i.e. V_h/t and V_t/c in the
delta_0,x cases read V_h/t - Delta V_cap and V_t/c + Delta V_cap (the ramps keep their width
Delta V_ffb; Delta V_cap = 0 is the paper's law). Why: above V_h/t the forward filter commands an
acceleration (eq:hover_damping, undamped branch), so every speed there is a neutral equilibrium of a
centred stick. With the paper's band the zero point reaches 0 exactly at V_h/t, and the stick's
dead zone (0.1 of deflection = 0.5 m/s of speed at Delta V_ffb = 5 m/s) removes the last part of
the ramp: a stick released in a decelerating transition comes to rest in the dead zone while
v^C_x,d is still a few cm/s above V_h/t, and the aircraft flies on at about 10 m/s for ever. With
the margin the released stick still commands a deceleration when the aircraft passes V_h/t, so the
forward filter enters hover damping with margin and the transition ends in hover; likewise an
accelerating transition is carried to V_t/c + Delta V_cap - dead zone, inside the cruise regime.
Delta V_cap = 1.5 m/s is three dead-zone widths: at V_h/t the rested stick then sits at 0.3, and
commands -0.56 m/s^2 through the dead zone (larger than the 0.05 m/s^2 sign dead band below).

The paper's R_x cases "1 on [V_h/t, V_t/c)" and "(V_t/c - v)/dV on [V_t/c - dV, V_t/c)" overlap; the
ramp is taken on its interval (as listed above), which is the reading under which R_x is continuous
at V_t/c like every other boundary.

sign(0): s = sign(vdot^C_x,c) with |vdot^C_x,c| <= ``accel_sign_deadband_mps2`` counting as 0, and
sign(0) = 0: without a commanded acceleration the longitudinal zero point is the centre, so a
released stick (which settles at delta_0) commands nothing and stays there (no self-started
acceleration). Any commanded acceleration beyond the dead band pushes the zero point along it
("push through the transition", case 2c of sec:res:ocp).

Yaw twist z: the paper gives no law; delta_0,z = 0 and R_z = 0 (base resistance only).
All outputs are clipped to their ranges (delta_0 in [-1, 1], R in [0, 1]). No rclpy here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tiltwing_common.params import Param, ParamError, Schema

__all__ = ["CUE_SCHEMA", "CueParams", "cue", "cue_params", "lateral_cue", "longitudinal_cue", "sign_with_deadband"]

CUE_SCHEMA = Schema(
    "active_stick",
    [
        Param("cue.v_ht_mps", 10.0, 0.0, 100.0, "m/s", "hover/transition boundary V_h/t (sec:config)"),
        Param("cue.v_tc_mps", 37.0, 0.0, 100.0, "m/s", "transition/cruise boundary V_t/c (sec:config)"),
        Param(
            "cue.dv_ffb_mps", 5.0, 0.1, 50.0, "m/s", "blending width Delta V_ffb at the borders of the transition band"
        ),
        Param(
            "cue.capture_margin_mps",
            1.5,
            0.0,
            10.0,
            "m/s",
            "Delta V_cap: the longitudinal zero-point band is widened by this at both ends, so a "
            "released stick carries a transition into hover or cruise (0: the paper's law)",
        ),
        Param("cue.phi_lim_deg", 15.0, 0.1, 89.0, "deg", "roll limit angle phi_lim (< phi_max)"),
        Param("cue.phi_max_deg", 45.0, 0.2, 90.0, "deg", "maximum roll angle phi_max (tab:Vars: 45 deg)"),
        Param("cue.base_resistance", 0.25, 0.0, 1.0, "", "base resistance always applied (paper: 0.25)"),
        Param(
            "cue.accel_sign_deadband_mps2",
            0.05,
            0.0,
            5.0,
            "m/s^2",
            "|commanded forward acceleration| up to this counts as zero for sign() (sign(0) = 0)",
        ),
        Param(
            "cue.lat_zero_point_direction",
            "with_roll",
            unit="",
            choices=("with_roll", "against_roll"),
            doc="lateral zero point beyond phi_lim: paper's printed sign (with_roll) or flipped",
        ),
    ],
)


@dataclass(frozen=True)
class CueParams:
    """Cue-law parameters in SI units and radians (built from CUE_SCHEMA values by cue_params)."""

    v_ht_mps: float = 10.0
    v_tc_mps: float = 37.0
    dv_ffb_mps: float = 5.0
    capture_margin_mps: float = 1.5
    phi_lim_rad: float = math.radians(15.0)
    phi_max_rad: float = math.radians(45.0)
    base_resistance: float = 0.25
    accel_sign_deadband_mps2: float = 0.05
    lat_sign: float = 1.0  # +1 with_roll (paper), -1 against_roll

    def __post_init__(self) -> None:
        if not self.phi_lim_rad < self.phi_max_rad:
            raise ParamError(
                f"cue: phi_lim ({math.degrees(self.phi_lim_rad):g} deg) must be below "
                f"phi_max ({math.degrees(self.phi_max_rad):g} deg)"
            )
        if not self.v_ht_mps + self.dv_ffb_mps <= self.v_tc_mps - self.dv_ffb_mps:
            raise ParamError(
                f"cue: V_h/t + Delta V_ffb ({self.v_ht_mps + self.dv_ffb_mps:g} m/s) must "
                f"not exceed V_t/c - Delta V_ffb ({self.v_tc_mps - self.dv_ffb_mps:g} m/s)"
            )


def cue_params(values: Mapping[str, Any] | CueParams | None = None) -> CueParams:
    """CueParams from a flat parameter dict with the CUE_SCHEMA names (missing keys: defaults).

    Keys of other schemas in the same dict are ignored. Raises ParamError on bad values.
    """
    if isinstance(values, CueParams):
        return values
    names = set(CUE_SCHEMA.names())
    v = CUE_SCHEMA.resolve({k: x for k, x in (values or {}).items() if k in names}, where="cue")
    return CueParams(
        v_ht_mps=v["cue.v_ht_mps"],
        v_tc_mps=v["cue.v_tc_mps"],
        dv_ffb_mps=v["cue.dv_ffb_mps"],
        capture_margin_mps=v["cue.capture_margin_mps"],
        phi_lim_rad=math.radians(v["cue.phi_lim_deg"]),
        phi_max_rad=math.radians(v["cue.phi_max_deg"]),
        base_resistance=v["cue.base_resistance"],
        accel_sign_deadband_mps2=v["cue.accel_sign_deadband_mps2"],
        lat_sign=1.0 if v["cue.lat_zero_point_direction"] == "with_roll" else -1.0,
    )


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def sign_with_deadband(x: float, deadband: float) -> float:
    """sign(x) in {-1, 0, 1}, with |x| <= deadband (and NaN) giving 0."""
    if not abs(x) > deadband:  # also catches NaN
        return 0.0
    return 1.0 if x > 0 else -1.0


def lateral_cue(v_c_x_mps: float, phi_rad: float, p: CueParams) -> tuple[float, float]:
    """(delta_0,y, R_y) from v^C_x (m/s) and roll phi (rad); Force-Feedback subsection, lateral law."""
    a = abs(phi_rad)
    if v_c_x_mps > p.v_ht_mps and a > p.phi_lim_rad:
        d0 = p.lat_sign * math.copysign(1.0, phi_rad) * (a - p.phi_lim_rad) / (p.phi_max_rad - p.phi_lim_rad)
    else:
        d0 = 0.0
    r = a / p.phi_lim_rad if a <= p.phi_lim_rad else 1.0
    return _clip(d0, -1.0, 1.0), _clip(r, 0.0, 1.0)


def longitudinal_cue(v_c_x_mps: float, v_c_dot_x_cmd_mps2: float, p: CueParams) -> tuple[float, float]:
    """(delta_0,x, R_x) from v^C_x (m/s) and the commanded forward acceleration (m/s^2);
    Force-Feedback subsection, longitudinal law (interval reading and capture margin in the
    module docstring)."""
    v, lo, hi, dv = v_c_x_mps, p.v_ht_mps, p.v_tc_mps, p.dv_ffb_mps
    lo0, hi0 = lo - p.capture_margin_mps, hi + p.capture_margin_mps
    if lo0 <= v < lo0 + dv:
        shape = (v - lo0) / dv
    elif lo0 + dv <= v <= hi0 - dv:
        shape = 1.0
    elif hi0 - dv < v <= hi0:
        shape = (hi0 - v) / dv
    else:
        shape = 0.0
    d0 = sign_with_deadband(v_c_dot_x_cmd_mps2, p.accel_sign_deadband_mps2) * shape
    if lo - dv <= v < lo:
        r = 1.0 + (v - lo) / dv
    elif hi - dv <= v < hi:
        r = (hi - v) / dv
    elif lo <= v < hi - dv:
        r = 1.0
    else:
        r = 0.0
    return _clip(d0, -1.0, 1.0), _clip(r, 0.0, 1.0)


def cue(
    v_c_x_mps: float, phi_rad: float, v_c_dot_x_cmd_mps2: float, params: Mapping[str, Any] | CueParams | None = None
) -> tuple[list[float], list[float]]:
    """Zero point [delta_0,x, delta_0,y, delta_0,z] and resistance [R_x, R_y, R_z] of the stick.

    Inputs: control-frame forward speed v^C_x (m/s), roll angle phi (rad), commanded forward
    acceleration (m/s^2). The base resistance (params) is not included in R; the stick adds it.
    A NaN input gives the neutral cue on the axes it feeds (delta_0 = 0, R = 0 or 1 for NaN phi).
    """
    p = cue_params(params)
    if math.isnan(v_c_x_mps):
        v_c_x_mps = -math.inf  # outside every band: no longitudinal or lateral zero-point shift
    if math.isnan(phi_rad):
        d0y, ry = 0.0, 1.0
    else:
        d0y, ry = lateral_cue(v_c_x_mps, phi_rad, p)
    d0x, rx = longitudinal_cue(v_c_x_mps, v_c_dot_x_cmd_mps2, p)
    return [d0x, d0y, 0.0], [rx, ry, 0.0]
