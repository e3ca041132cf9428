"""Propeller map and motor limits of the eight rotors: speed, shaft and electrical power, thrust
available (docs/power.md).

Propeller (per rotor, diameter D = 2 prop.radius_m, NACA coefficients with n in rev/s):
  J = V_ax / (n D),  C_T(J) = C_T0 (1 - J / J_0),  C_P(J) = C_P0 (1 - k_P (J / J_0)^2),
  T = rho n^2 D^4 C_T(J),  P_shaft = rho n^3 D^5 C_P(J),
  C_P0 = sqrt(2 / pi) C_T0^1.5 / FM, so that in hover (J = 0) P_shaft = T^1.5 / sqrt(2 rho A) / FM,
  momentum theory's ideal power over the figure of merit FM (A = pi D^2 / 4).
V_ax is the axial inflow at the hub (tiltwing_model.kernels.hub_axial_inflow, the velocity the
slipstream of the strip model sees); V_ax < 0 (axial descent, where momentum theory has no valid
solution) is taken as 0, as for the slipstream. Zero thrust stops the motor (n = 0, no power).

Data source: no measured data of this aircraft's propellers exist here. The form is the generic
one of fixed-pitch propeller data (NACA TR-640, Hartman and Biermann 1938; the UIUC propeller
database, Brandt and Selig 2011): C_T falling nearly linearly from its static value to zero at
J_0, C_P falling more slowly, still positive at zero thrust and zero a little beyond. The numbers
are chosen, not fitted: J_0 = 1.1 (a pitch of about one diameter), so that at the speed limit
the rotors still give 370 N each at V_max = 70 m/s (sec:config; level flight there takes about
230 N each); C_T0 = 0.15; FM = 0.75 is typical of a good hover rotor (Leishman, Principles of
Helicopter Aerodynamics: 0.7-0.8), a propeller pitched for 70 m/s does less, FM = 0.7 here;
k_P = 0.75 (C_P at zero thrust 25 % of static, zero at 1.15 J_0). They give a peak propeller
efficiency J C_T / C_P of 0.83 near J = 0.73, below 1 everywhere.
Motor (per rotor): speed limit 55 rev/s (3300 rpm: tip speed 242 m/s, Mach 0.71; helical tip
Mach 0.74 at 70 m/s); shaft power limit 40 kW, so the actuators' 1250 N thrust limit holds up to
10 m/s of axial inflow (it needs 32.5 kW in hover at sea level); motor and motor controller
efficiency 0.90 (about 0.93 x 0.97, constant over the load).

The compiled kernels are in tiltwing_model.kernels (rotor_speed, rotor_shaft_power,
rotor_thrust_available, rotor_table, electric_power); pack() gives their constants pp.
SI units (speeds in rev/s as the coefficients define them).
"""

from __future__ import annotations

import math

import numpy as np

from . import kernels as K


def static_power_coefficient(ct0: float, figure_of_merit: float) -> float:
    """C_P0 = sqrt(2 / pi) C_T0^1.5 / FM: the static C_P that makes the hover power momentum
    theory's ideal T^1.5 / sqrt(2 rho A) over FM."""
    return math.sqrt(2.0 / math.pi) * ct0**1.5 / figure_of_merit


def pack(vehicle) -> np.ndarray:
    """The kernels' propulsion constants pp (K.N_PP, indices K.PP_*) of a vehicle."""
    val = vehicle.values
    pp = np.zeros(K.N_PP)
    pp[K.PP_CT0] = val["propulsion.ct0"]
    pp[K.PP_J0] = val["propulsion.j_zero_thrust"]
    pp[K.PP_CP0] = static_power_coefficient(val["propulsion.ct0"], val["propulsion.figure_of_merit"])
    pp[K.PP_KP] = val["propulsion.cp_drop_at_j0"]
    pp[K.PP_NMAX] = val["propulsion.n_max_rev_per_s"]
    pp[K.PP_PMAX] = val["propulsion.shaft_power_max_w"]
    pp[K.PP_ETA] = val["propulsion.efficiency_electric"]
    pp[K.PP_D] = 2.0 * val["prop.radius_m"]
    return pp


def coefficients(pp: np.ndarray, j: float) -> tuple[float, float]:
    """(C_T, C_P) of the map at advance ratio j (J < 0 taken as 0)."""
    x = max(j, 0.0) / pp[K.PP_J0]
    return pp[K.PP_CT0] * (1.0 - x), pp[K.PP_CP0] * (1.0 - pp[K.PP_KP] * x * x)
