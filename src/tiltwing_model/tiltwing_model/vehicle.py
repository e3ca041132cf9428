"""Vehicle data of the tandem tilt-wing (sec:config): the schema of every number and the Vehicle.

VEHICLE_PARAMS declares every vehicle number (unit, allowed range, meaning). The plant reads them
from the ``fdm`` section of ``params/aircraft.yaml`` (tiltwing_fdm.vehicle), the flight
controller's onboard model from the ``model.`` keys of the ``controller`` section of
``params/onboard_model.yaml`` (tiltwing_fcs.onboard_model): vehicle_schema() gives the schema
under either node name and key prefix. A :class:`Vehicle` holds the validated values and the
derived quantities the model needs (inertia matrix and inverse, strip areas, lift slope, stations).

Body frame B: origin at the centre of gravity, x forward, y right, z down. SI units, radians.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tiltwing_common.frames import G_MPS2
from tiltwing_common.params import Param, Schema

P = Param
VEHICLE_PARAMS = [
    # mass and inertia
    P("mass_kg", 750.0, 100.0, 5000.0, "kg", "take-off mass"),
    P("inertia.jxx_kgm2", 1400.0, 10.0, 1e5, "kg m^2", "roll inertia about the CG, body axes"),
    P("inertia.jyy_kgm2", 1100.0, 10.0, 1e5, "kg m^2", "pitch inertia about the CG, body axes"),
    P("inertia.jzz_kgm2", 2300.0, 10.0, 1e5, "kg m^2", "yaw inertia about the CG, body axes"),
    P(
        "inertia.jxz_kgm2",
        0.0,
        -1e4,
        1e4,
        "kg m^2",
        "product of inertia J_xz (J = [[Jxx,0,-Jxz],[0,Jyy,0],[-Jxz,0,Jzz]])",
    ),
    # wings
    P("wing.span_m", 6.2, 1.0, 20.0, "m", "span of each tilt wing"),
    P("wing.chord_m", 0.65, 0.1, 3.0, "m", "chord of each tilt wing (rectangular planform)"),
    P("wing.front_x_m", 1.9, 0.0, 10.0, "m", "front-wing pivot (quarter chord) ahead of the CG, body x"),
    P("wing.front_z_m", 0.2, -2.0, 2.0, "m", "front-wing pivot, body z (+ below the CG)"),
    P("wing.rear_x_m", -1.9, -10.0, 0.0, "m", "rear-wing pivot, body x (- behind the CG)"),
    P("wing.rear_z_m", -0.2, -2.0, 2.0, "m", "rear-wing pivot, body z (- above the CG)"),
    P("wing.tilt_aligned", False, unit="bool", doc="if true both wings follow the mean of the two tilt commands"),
    # airfoil / strip aerodynamics
    # up to 8: thick sections reach 2 pi (1 + 0.77 t/c), and a campaign's +20 % plant mismatch 7.54
    P("aero.cl_alpha_2d_per_rad", 2.0 * math.pi, 3.0, 8.0, "1/rad", "section lift slope (thin-airfoil 2 pi)"),
    P("aero.oswald", 0.9, 0.5, 1.0, "1", "span efficiency e for the 3D lift slope and induced drag"),
    P("aero.alpha0_rad", -0.035, -0.2, 0.1, "rad", "zero-lift angle of attack of the section"),
    P("aero.alpha_stall_rad", 0.28, 0.1, 0.5, "rad", "stall angle: centre of the blend to flat plate"),
    P("aero.stall_blend_rad", 0.03, 0.005, 0.3, "rad", "half-width of the attached/flat-plate blend"),
    P("aero.cd0", 0.009, 0.0, 0.1, "1", "section zero-lift drag coefficient"),
    P("aero.cd90", 1.98, 0.5, 2.5, "1", "flat-plate normal-force coefficient at 90 deg"),
    P("aero.cm0", -0.02, -0.2, 0.2, "1", "section pitching moment about the quarter chord"),
    P("aero.elevon_tau", 0.45, 0.0, 1.0, "1", "elevon effectiveness: d alpha_eff / d delta_e"),
    P("aero.elevon_cm_per_rad", -0.35, -2.0, 0.0, "1/rad", "d C_m / d delta_e of the section"),
    P(
        "aero.elevon_tau_stalled",
        0.2,
        0.0,
        1.0,
        "1",
        "elevon effectiveness d alpha_eff / d delta_e on the stalled (flat-plate) part",
    ),
    # propellers
    P(
        "prop.y_m",
        [-2.325, -0.775, 0.775, 2.325],
        -10.0,
        10.0,
        "m",
        "spanwise hub positions on each wing, left tip to right tip",
        length=4,
    ),
    P("prop.radius_m", 0.7, 0.1, 3.0, "m", "propeller radius"),
    P("prop.hub_offset_m", 0.5, 0.0, 3.0, "m", "hub ahead of the wing pivot along the chord line"),
    P(
        "prop.spin",
        [1, -1, 1, -1, -1, 1, -1, 1],
        -1,
        1,
        "1",
        "rotation sense per propeller about its thrust axis (+1 right-handed)",
        length=8,
    ),
    P("prop.torque_per_thrust_m", 0.06, 0.0, 0.5, "m", "reaction torque / thrust, Q = k T"),
    P("prop.slipstream_factor", 1.5, 0.0, 2.0, "1", "slipstream speed at the wing = V0 + k w_i (k=2 fully developed)"),
    P("prop.immersed_fraction", 0.9, 0.0, 1.0, "1", "fraction of each strip's area inside its slipstream"),
    # propeller map and motors (tiltwing_model.propulsion: model, data source, sizing)
    P("propulsion.ct0", 0.15, 0.02, 0.3, "1", "static thrust coefficient C_T0 = T / (rho n^2 D^4), n in rev/s"),
    P(
        "propulsion.j_zero_thrust",
        1.1,
        0.2,
        3.0,
        "1",
        "advance ratio J_0 = V / (n D) of zero thrust: C_T(J) = C_T0 (1 - J / J_0)",
    ),
    P(
        "propulsion.figure_of_merit",
        0.7,
        0.3,
        0.95,
        "1",
        "hover figure of merit FM: C_P0 = sqrt(2 / pi) C_T0^1.5 / FM (momentum theory in hover)",
    ),
    P(
        "propulsion.cp_drop_at_j0",
        0.75,
        0.0,
        1.0,
        "1",
        "k_P of C_P(J) = C_P0 (1 - k_P (J / J_0)^2): share of the static C_P lost at zero thrust",
    ),
    P("propulsion.n_max_rev_per_s", 55.0, 5.0, 500.0, "rev/s", "rotor speed limit per motor (55 rev/s = 3300 rpm)"),
    P("propulsion.shaft_power_max_w", 40000.0, 1e3, 1e7, "W", "shaft power limit per motor"),
    P(
        "propulsion.efficiency_electric",
        0.9,
        0.5,
        1.0,
        "1",
        "motor and motor controller efficiency: electrical power = shaft power / efficiency",
    ),
    # fuselage, fins, air brake
    P("fuselage.cda_m2", 0.5, 0.0, 10.0, "m^2", "fuselage and gear drag area C_D S"),
    P("fin.area_m2", 1.2, 0.0, 10.0, "m^2", "vertical fin area (both rear-wing tip fins)"),
    P("fin.cl_alpha_per_rad", 3.0, 0.0, 6.3, "1/rad", "fin side-force slope"),
    P("fin.x_m", -2.1, -10.0, 10.0, "m", "fin aerodynamic centre, body x"),
    P("fin.z_m", -0.7, -5.0, 5.0, "m", "fin aerodynamic centre, body z"),
    P("airbrake.area_m2", 0.8, 0.0, 10.0, "m^2", "air-brake reference area S"),
    P("airbrake.cw", 1.2, 0.0, 2.5, "1", "air-brake drag coefficient C_W"),
    P("airbrake.x_m", 0.0, -10.0, 10.0, "m", "air-brake centre of pressure, body x"),
    P("airbrake.z_m", 0.0, -5.0, 5.0, "m", "air-brake centre of pressure, body z"),
    # landing gear
    P("gear.x_m", [1.2, 1.2, -1.2, -1.2], -10.0, 10.0, "m", "contact points (skid ends), body x", length=4),
    P("gear.y_m", [-0.9, 0.9, -0.9, 0.9], -10.0, 10.0, "m", "contact points, body y", length=4),
    P("gear.z_m", 1.0, 0.1, 5.0, "m", "contact points below the CG, body z"),
    P(
        "gear.stiffness_npm",
        17500.0,
        1e3,
        1e7,
        "N/m",
        "spring stiffness per contact point (tiltwing_fdm README \"Gear\": leaf-spring gear, load factor 3 at 3.05 m/s sink)",
    ),
    P(
        "gear.damping_nspm",
        1100.0,
        0.0,
        1e6,
        "N s/m",
        "damper per contact point (heave damping ratio 0.5, tiltwing_fdm README \"Gear\")",
    ),
    P("gear.friction_mu", 0.5, 0.0, 2.0, "1", "Coulomb friction coefficient"),
    P("gear.friction_v_eps_mps", 0.3, 0.01, 5.0, "m/s", "slip speed below which friction is regularised (viscous)"),
    # actuators (limits and first-order bandwidth)
    P("act.thrust_max_n", 1250.0, 10.0, 1e5, "N", "maximum thrust per propeller"),
    P("act.thrust_rate_nps", 5000.0, 1.0, 1e6, "N/s", "thrust rate limit per propeller"),
    P("act.thrust_tau_s", 0.08, 0.001, 2.0, "s", "motor/propeller first-order time constant"),
    P("act.tilt_min_rad", 0.0, -0.2, 1.0, "rad", "lowest tilt (cruise)"),
    P("act.tilt_max_rad", math.pi / 2, 1.0, 1.8, "rad", "highest tilt (hover)"),
    P("act.tilt_rate_radps", math.radians(30.0), 0.01, 5.0, "rad/s", "tilt rate limit"),
    P("act.tilt_tau_s", 0.1, 0.001, 2.0, "s", "tilt servo first-order time constant"),
    P("act.elevon_max_rad", math.radians(25.0), 0.01, 1.0, "rad", "elevon deflection limit (symmetric)"),
    P("act.elevon_rate_radps", math.radians(60.0), 0.01, 10.0, "rad/s", "elevon rate limit"),
    P("act.elevon_tau_s", 0.05, 0.001, 2.0, "s", "elevon servo first-order time constant"),
    P("act.airbrake_max_rad", math.pi / 2, 0.1, 1.6, "rad", "air-brake deflection limit"),
    P("act.airbrake_rate_radps", math.radians(30.0), 0.01, 10.0, "rad/s", "air-brake rate limit"),
    P("act.airbrake_tau_s", 0.1, 0.001, 2.0, "s", "air-brake first-order time constant"),
]


def vehicle_schema(node: str, prefix: str = "") -> Schema:
    """VEHICLE_PARAMS as the schema of ``node``, each name preceded by ``prefix`` (e.g. 'model.')."""
    return Schema(node, [dataclasses.replace(p, name=prefix + p.name) for p in VEHICLE_PARAMS])


VEHICLE_SCHEMA = vehicle_schema("vehicle")


@dataclass
class Station:
    """One propeller with the wing strip in its slipstream (minimal strip model, sec:config)."""

    index: int  # propeller number - 1 (its thrust is entry `index` of the actuator vector)
    wing: int  # 0 front, 1 rear
    elevon: int  # elevon index 0..3 (front-left, front-right, rear-left, rear-right)
    x_m: float  # pivot x of its wing, body
    y_m: float  # spanwise position, body
    z_m: float  # pivot z of its wing, body
    spin: float  # +1 / -1 rotation sense about the thrust axis


@dataclass
class Vehicle:
    """Validated vehicle numbers (flat dotted names of VEHICLE_PARAMS in ``values``) and derived
    quantities, SI units."""

    values: dict[str, Any]
    mass_kg: float = 0.0
    g_mps2: float = 0.0
    inertia_kgm2: np.ndarray = field(default_factory=lambda: np.eye(3))
    inertia_inv: np.ndarray = field(default_factory=lambda: np.eye(3))
    aspect_ratio: float = 0.0
    cl_alpha_per_rad: float = 0.0  # 3D lift slope of every strip (lifting-line correction)
    strip_area_m2: float = 0.0
    disc_area_m2: float = 0.0
    stations: list[Station] = field(default_factory=list)

    def __post_init__(self) -> None:
        val = self.values
        self.mass_kg = val["mass_kg"]
        self.g_mps2 = G_MPS2  # the one g of the project (tiltwing_common.frames)
        jxz = val["inertia.jxz_kgm2"]
        self.inertia_kgm2 = np.array(
            [
                [val["inertia.jxx_kgm2"], 0.0, -jxz],
                [0.0, val["inertia.jyy_kgm2"], 0.0],
                [-jxz, 0.0, val["inertia.jzz_kgm2"]],
            ]
        )
        if np.linalg.det(self.inertia_kgm2) <= 0.0 or np.any(np.linalg.eigvalsh(self.inertia_kgm2) <= 0):
            raise ValueError("inertia matrix is not positive definite (check inertia.jxz_kgm2)")
        self.inertia_inv = np.linalg.inv(self.inertia_kgm2)
        span, chord = val["wing.span_m"], val["wing.chord_m"]
        self.aspect_ratio = span / chord
        a0 = val["aero.cl_alpha_2d_per_rad"]
        self.cl_alpha_per_rad = a0 / (1.0 + a0 / (math.pi * val["aero.oswald"] * self.aspect_ratio))
        self.strip_area_m2 = span * chord / 4.0
        self.disc_area_m2 = math.pi * val["prop.radius_m"] ** 2
        self.stations = []
        for i in range(8):
            w = i // 4
            y = val["prop.y_m"][i % 4]
            self.stations.append(
                Station(
                    index=i,
                    wing=w,
                    elevon=2 * w + (0 if y < 0.0 else 1),
                    x_m=val["wing.front_x_m"] if w == 0 else val["wing.rear_x_m"],
                    y_m=y,
                    z_m=val["wing.front_z_m"] if w == 0 else val["wing.rear_z_m"],
                    spin=float(val["prop.spin"][i]),
                )
            )
        if any(abs(y) > span / 2 for y in val["prop.y_m"]):
            raise ValueError("prop.y_m places a propeller outside the wing span")

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def replace(self, **overrides: Any) -> Vehicle:
        """A copy with some dotted parameters changed (validated), e.g. v.replace(**{'mass_kg': 800.})."""
        return Vehicle(VEHICLE_SCHEMA.resolve({**self.values, **overrides}, where="Vehicle.replace"))


def vehicle_from_params(values: Mapping[str, Any], prefix: str = "") -> Vehicle:
    """Vehicle from a flat mapping holding (at least) every VEHICLE_PARAMS name preceded by
    ``prefix``; other keys are ignored."""
    return Vehicle({p.name: values[prefix + p.name] for p in VEHICLE_PARAMS})
