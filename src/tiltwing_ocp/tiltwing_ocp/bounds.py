"""Bounds and rate bounds of the optimal-control problem (tab:Vars), boundary conditions
x_0..x_3 (sec:res:ocp) and the feasibility pre-check that rejects contradicting bounds by name.

SI units and radians inside; tab:Vars gives angles in degrees (converted here, labelled).
Controls of case 0 (the open-loop aircraft, actuators are the controls), tab:Vars' thrust
variables on this airframe's eight propellers:
    T_i = (T_sum + s_x,i T_dx + s_y,i T_dy + s_z,i T_dz) / 8,
s_x = -sign(y_i) (more thrust on the left: a positive roll moment), s_y = +1 front / -1 rear
(a positive pitch moment), s_z = the propeller's spin sense (its reaction torque in hover yaws). The three sign vectors are orthogonal, so T_dx = sum_i s_x,i T_i, and
so on. Tilts, elevons and air brake are the simulation's actuators: tab:Vars has one tilt
delta_w and no elevons; this airframe has two tilts and four elevons (params/aircraft.yaml),
bounded by the simulation's own limits where tab:Vars has none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import sim

D = math.radians
M_BIG = 1e4  # tab:Vars' "M", a large value standing for infinity


@dataclass
class Bound:
    """One variable: lower/upper bound and lower/upper rate of change (per s), SI."""

    name: str
    unit: str
    lo: float
    hi: float
    rate_lo: float = -math.inf
    rate_hi: float = math.inf


@dataclass
class ProblemSpec:
    """Everything the transcription needs besides the model: state and control bounds (in the
    order of the vectors), per-propeller thrust limits, t_f and phase-duration bounds, boundary
    conditions (name -> value) at the four nodes x_0..x_3."""

    states: list[Bound]
    controls: list[Bound]
    thrust_max_n: float
    tf_lo: float = 1.0
    tf_hi: float = 300.0
    phase_lo_s: float = 0.5
    boundary: list[dict] = field(default_factory=list)

    def state_index(self, name: str) -> int:
        return [b.name for b in self.states].index(name)


def state_bounds() -> list[Bound]:
    """tab:Vars state variables in the order of dynamics.STATE_NAMES. r_z's upper bound is R_Z_MAX_M
    instead of 0: the symbolic model has no landing gear (dynamics module docstring)."""
    B = Bound
    return [
        B("r_n_x_m", "m", -1e4, 1e4, -60.0, 60.0),
        B("r_n_y_m", "m", -1e4, 1e4, -60.0, 60.0),
        B("r_n_z_m", "m", -220.0, R_Z_MAX_M, -10.0, 10.0),
        B("phi_rad", "rad", -D(45), D(45), -D(30), D(30)),
        B("theta_rad", "rad", -D(15), D(15), -D(5), D(5)),
        B("psi_rad", "rad", -M_BIG, M_BIG, -D(15), D(15)),
        B("v_b_x_mps", "m/s", -5.0, 55.0, -2.5, 5.0),
        B("v_b_y_mps", "m/s", -5.0, 5.0, -2.5, 2.5),
        B("v_b_z_mps", "m/s", -10.0, 10.0, -5.0, 5.0),
        B("omega_b_x_radps", "rad/s", -D(30), D(30), -D(10), D(10)),
        B("omega_b_y_radps", "rad/s", -D(15), D(15), -D(10), D(10)),
        B("omega_b_z_radps", "rad/s", -D(15), D(15), -D(10), D(10)),
    ]


R_Z_MAX_M = -5.0  # lowest flight: CG 5 m above ground, clear of the gear's reach


def control_bounds_case0(vehicle) -> list[Bound]:
    """Case-0 controls: tab:Vars thrust variables (T_sum, T_dx, T_dy, T_dz), both tilts, four
    elevons (simulation limits) and the air brake (tab:Vars)."""
    lo, hi, rate = sim.actuator_limits(vehicle)
    B = Bound
    out = [
        B("T_sum_n", "N", 0.0, 10e3, -1e3, 1e3),
        B("T_dx_n", "N", -5e2, 5e2, -1e2, 1e2),
        B("T_dy_n", "N", -5e2, 5e2, -1e2, 1e2),
        B("T_dz_n", "N", -5e2, 5e2, -1e2, 1e2),
    ]
    for j in (8, 9):
        out.append(
            B(
                sim.ACTUATOR_NAMES[j] + "_rad",
                "rad",
                max(lo[j], 0.0),
                min(hi[j], D(90)),
                -min(rate[j], D(30)),
                min(rate[j], D(30)),
            )
        )
    for j in range(10, 14):
        out.append(B(sim.ACTUATOR_NAMES[j] + "_rad", "rad", lo[j], hi[j], -rate[j], rate[j]))
    out.append(B("airbrake_rad", "rad", 0.0, min(hi[14], D(90)), -D(30), D(30)))
    return out


def thrust_mixer(vehicle) -> np.ndarray:
    """8 x 4 matrix M with T = M [T_sum, T_dx, T_dy, T_dz] (module docstring)."""
    c = sim.constants(vehicle)
    st = c["st"]
    s_x = -np.sign(st[:, 1])
    s_y = np.where(st[:, 4] == 0, 1.0, -1.0)
    s_z = st[:, 3]
    return np.column_stack([np.ones(8), s_x, s_y, s_z]) / 8.0


def boundary_conditions() -> list[dict]:
    """x_0..x_3 of sec:res:ocp; 'v_c_mps' is v^C of eq:vc. x_0 also fixes r^N_x = r^N_y = 0 (the
    origin; the paper leaves them free, any value is a translation) and, as the paper's x_0, leaves
    phi and psi free."""
    return [
        {
            "r_n_x_m": 0.0,
            "r_n_y_m": 0.0,
            "r_n_z_m": -30.0,
            "theta_rad": 0.0,
            "v_b_x_mps": 0.0,
            "v_b_y_mps": 0.0,
            "v_b_z_mps": 0.0,
            "omega_b_x_radps": 0.0,
            "omega_b_y_radps": 0.0,
            "omega_b_z_radps": 0.0,
        },
        {"r_n_z_m": -200.0, "v_c_mps": (50.0, 0.0, 0.0), "phi_rad": 0.0, "psi_rad": 0.0},
        {"r_n_z_m": -200.0, "v_c_mps": (50.0, 0.0, 0.0), "phi_rad": 0.0, "psi_rad": D(90)},
        {"r_n_z_m": -30.0, "v_c_mps": (0.0, 0.0, 0.0), "phi_rad": 0.0, "psi_rad": D(90)},
    ]


def case0_spec(vehicle) -> ProblemSpec:
    lo, hi, _ = sim.actuator_limits(vehicle)
    return ProblemSpec(
        states=state_bounds(),
        controls=control_bounds_case0(vehicle),
        thrust_max_n=float(hi[0]),
        boundary=boundary_conditions(),
    )


class InfeasibleBounds(ValueError):
    """Bounds of the problem contradict each other (the message names them)."""


def check_feasible(spec: ProblemSpec, n_phases: int = 3) -> None:
    """Raise InfeasibleBounds naming every contradiction found before solving: a lower bound above
    its upper bound (value or rate), a boundary condition outside its variable's bounds, a speed at
    a boundary node that the v^B bounds cannot reach, t_f bounds that no phase durations meet."""
    errors = []
    for kind, bounds in (("state", spec.states), ("control", spec.controls)):
        for b in bounds:
            if not b.lo <= b.hi:
                errors.append(f"{kind} {b.name}: lower bound {b.lo:g} > upper bound {b.hi:g} {b.unit}")
            if not b.rate_lo <= b.rate_hi:
                errors.append(f"{kind} {b.name}: lower rate {b.rate_lo:g} > upper rate {b.rate_hi:g} {b.unit}/s")
            if b.rate_lo > 0.0 or b.rate_hi < 0.0:
                errors.append(
                    f"{kind} {b.name}: rate bounds [{b.rate_lo:g}, {b.rate_hi:g}] exclude 0 (no steady value possible)"
                )
    if not 0.0 < spec.tf_lo <= spec.tf_hi:
        errors.append(f"t_f: lower bound {spec.tf_lo:g} s > upper bound {spec.tf_hi:g} s (or <= 0)")
    if n_phases * spec.phase_lo_s > spec.tf_hi:
        errors.append(
            f"t_f: upper bound {spec.tf_hi:g} s < {n_phases} phases x minimum phase duration {spec.phase_lo_s:g} s"
        )
    by_name = {b.name: b for b in spec.states}
    vb = [by_name[n] for n in ("v_b_x_mps", "v_b_y_mps", "v_b_z_mps")]
    v_reach = math.sqrt(sum(max(b.lo**2, b.hi**2) for b in vb))
    for k, bc in enumerate(spec.boundary):
        for name, val in bc.items():
            if name == "v_c_mps":
                speed = math.sqrt(sum(v * v for v in val))
                if speed > v_reach:
                    errors.append(
                        f"boundary x_{k} |v^C| = {speed:g} m/s: beyond the v^B bounds (at most {v_reach:g} m/s)"
                    )
                continue
            b = by_name.get(name)
            if b is None:
                errors.append(f"boundary x_{k}: unknown variable {name}")
            elif not b.lo <= val <= b.hi:
                errors.append(
                    f"boundary x_{k} {name} = {val:g} {b.unit}: outside the bounds of state {name} [{b.lo:g}, {b.hi:g}]"
                )
    if errors:
        raise InfeasibleBounds("contradicting bounds:\n  " + "\n  ".join(errors))
