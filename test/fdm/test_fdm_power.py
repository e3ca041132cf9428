"""Propulsion power (tiltwing_model.propulsion): hover power against momentum theory, the propeller
map against hand-computed values, the rotor limits capping the thrust, and the energy as the time
integral of the power."""

import math

import numpy as np
import pytest
from reference_models import density
from tiltwing_model.vehicle import VEHICLE_SCHEMA, Vehicle

from tiltwing_fdm.model import TiltwingModel
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_model import kernels as MK

# the map's numbers spelled out here, so that the hand values below do not follow the yaml
MAP = {
    "propulsion.ct0": 0.15,
    "propulsion.j_zero_thrust": 1.1,
    "propulsion.figure_of_merit": 0.7,
    "propulsion.cp_drop_at_j0": 0.75,
    "propulsion.efficiency_electric": 0.9,
    "prop.radius_m": 0.7,
}


def _vehicle(**changes) -> Vehicle:
    return Vehicle(VEHICLE_SCHEMA.resolve({**MAP, **changes}))


@pytest.fixture(scope="module")
def hover():
    """The plant at the hover trim of the shipped aircraft, 100 m up, at rest."""
    veh = load_vehicle()
    tr = trim_hover(veh, 100.0)
    model = TiltwingModel(veh, 0.01)
    x = tr.state()
    model.reset(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    return veh, tr, model


def test_hover_power_is_momentum_theory_over_the_figure_of_merit(hover):
    """At the hover trim (J = 0) each rotor's shaft power is P = T^1.5 / sqrt(2 rho A) / FM with
    FM = propulsion.figure_of_merit (0.7 shipped), A = pi R^2, rho of ISA at 100 m; the total
    electrical power is their sum over propulsion.efficiency_electric. Tolerance 1e-9 relative: the
    kernels reach the same number through C_T0, C_P0 and n, which differ from it only by rounding."""
    veh, tr, model = hover
    fm, eta = veh["propulsion.figure_of_merit"], veh["propulsion.efficiency_electric"]
    rho, area = density(100.0), math.pi * veh["prop.radius_m"] ** 2
    table = model.rotor_table()
    thrust = tr.u[:8]
    assert np.all(thrust > 500.0)  # a hover: every rotor carries a share of the weight
    assert np.allclose(table[:, MK.RT_V_AX], 0.0, atol=1e-12)  # at rest: no inflow
    p_ref = thrust**1.5 / math.sqrt(2.0 * rho * area) / fm
    assert table[:, MK.RT_P_SHAFT] == pytest.approx(p_ref, rel=1e-9)
    y = model.outputs()
    assert y.power_kw == pytest.approx(1e-3 * p_ref.sum() / eta, rel=1e-9)
    # about 170 kW for 750 kg: 8 rotors of 1.4 m at 19 kW shaft each (a figure to read, 10 %: the
    # trim shares the weight unevenly front/rear and the wings carry a little of it)
    assert y.power_kw == pytest.approx(
        8 * (veh.mass_kg * 9.80665 / 8) ** 1.5 / math.sqrt(2 * rho * area) / fm / eta / 1e3, rel=0.1
    )


def test_map_gives_the_hand_computed_thrust_and_power_at_an_advance_ratio():
    """J = 0.55 (J / J_0 = 0.5) at n = 40 rev/s, D = 1.4 m, rho = 1.225 kg/m^3, so V = J n D =
    30.8 m/s. By hand: C_T = 0.15 (1 - 0.5) = 0.075, T = rho n^2 D^4 C_T = 1.225 * 1600 * 3.8416 *
    0.075 = 564.715 N; C_P0 = sqrt(2/pi) 0.15^1.5 / 0.7 = 0.0662184, C_P = C_P0 (1 - 0.75 * 0.25) =
    0.0538025, P = rho n^3 D^5 C_P = 1.225 * 64000 * 5.37824 * 0.0538025 = 22686.0 W.
    The rotor speed for that thrust at that inflow must be 40 rev/s and its power that P; through
    the model, a wing at 0 tilt flying at 30.8 m/s gives every hub that inflow. Tolerances: 1e-12
    relative on n (closed form, rounding); 1e-5 on T and P (the hand values carry 6 digits)."""
    veh = _vehicle()
    from tiltwing_model.propulsion import coefficients, pack

    pp = pack(veh)
    rho, n, v = 1.225, 40.0, 0.55 * 40.0 * 1.4
    ct, cp = coefficients(pp, 0.55)
    assert (ct, cp) == pytest.approx((0.075, 0.0538025), rel=1e-5)
    t_hand, p_hand = 564.715, 22686.0
    assert rho * n**2 * 1.4**4 * ct == pytest.approx(t_hand, rel=1e-5)
    assert MK.rotor_speed(pp, t_hand, v, rho) == pytest.approx(n, rel=1e-5)
    assert MK.rotor_shaft_power(pp, n, v, rho) == pytest.approx(p_hand, rel=1e-5)
    t_exact = rho * n**2 * 1.4**4 * ct
    assert MK.rotor_speed(pp, t_exact, v, rho) == pytest.approx(n, rel=1e-12)
    # efficiency J C_T / C_P of this point: 0.55 * 0.075 / 0.0538025 = 0.767, below 1 as it must be
    assert 0.55 * ct / cp == pytest.approx(0.7667, abs=1e-4)

    model = TiltwingModel(veh, 0.01)
    u = np.zeros(15)
    u[:8] = t_exact  # tilt 0: every thrust axis along x^B
    model.reset(r_n_m=(0.0, 0.0, -500.0), v_b_mps=(v, 0.0, 0.0), u=u)
    table = model.rotor_table()
    assert table[:, MK.RT_V_AX] == pytest.approx(np.full(8, v), rel=1e-12)
    rho500 = density(500.0)  # the model flies at 500 m: the same J at the same n needs rho there
    assert table[:, MK.RT_N] == pytest.approx(MK.rotor_speed(pp, t_exact, v, rho500), rel=1e-12)
    n500 = table[0, MK.RT_N]
    j = v / (n500 * 1.4)
    ct500, cp500 = coefficients(pp, j)
    assert table[:, MK.RT_P_SHAFT] == pytest.approx(rho500 * n500**3 * 1.4**5 * cp500, rel=1e-12)
    assert rho500 * n500**2 * 1.4**4 * ct500 == pytest.approx(t_exact, rel=1e-12)


@pytest.mark.parametrize("limit", ["power", "speed"])
def test_rotor_limit_caps_a_thrust_command_above_it(limit):
    """At V = 30.8 m/s along every thrust axis (tilt 0), 500 m up, the rotor at n = 40 rev/s gives
    T(40) = rho n^2 D^4 C_T(J) with J = V / (n D) = 0.55 and takes P(40) = rho n^3 D^5 C_P(J)
    (hand formulas of the map). With the shaft power limit set to P(40) (speed limit far away), or
    the speed limit set to 40 rev/s (power limit far away), the thrust available is T(40): a
    command of 1200 N, held by the actuator, is delivered as T(40); a command of 300 N (below it) is
    delivered as it is. Tolerance 1e-9 relative: Newton's root of the power limit and rounding."""
    rho, n, v, d = density(500.0), 40.0, 30.8, 1.4
    x = 0.55 / 1.1
    cp0 = math.sqrt(2.0 / math.pi) * 0.15**1.5 / 0.7
    t40 = rho * n**2 * d**4 * 0.15 * (1.0 - x)
    p40 = rho * n**3 * d**5 * cp0 * (1.0 - 0.75 * x * x)
    if limit == "power":
        veh = _vehicle(**{"propulsion.shaft_power_max_w": p40, "propulsion.n_max_rev_per_s": 500.0})
    else:
        veh = _vehicle(**{"propulsion.shaft_power_max_w": 1e7, "propulsion.n_max_rev_per_s": n})
    model = TiltwingModel(veh, 0.01)
    u = np.zeros(15)
    u[:8] = 1200.0
    model.reset(r_n_m=(0.0, 0.0, -500.0), v_b_mps=(v, 0.0, 0.0), u=u)
    assert model.rotor_table()[:, MK.RT_T_AVAIL] == pytest.approx(np.full(8, t40), rel=1e-9)
    model.step(u)
    assert model.u_actual[:8] == pytest.approx(np.full(8, t40), rel=1e-9)
    assert model.capped_steps == 1
    # the power drawn at the limit: P(40) per rotor at the start of the step; at its end the state
    # has moved (1e-2: the inflow changes by the step's acceleration, a few cm/s)
    assert model.outputs().power_kw == pytest.approx(8 * p40 / 0.9 / 1e3, rel=1e-2)
    below = np.zeros(15)
    below[:8] = 300.0
    model.reset(r_n_m=(0.0, 0.0, -500.0), v_b_mps=(v, 0.0, 0.0), u=below)
    model.step(below)
    assert model.u_actual[:8] == pytest.approx(np.full(8, 300.0), rel=1e-12)
    assert model.capped_steps == 0


def test_energy_is_the_time_integral_of_the_power(hover):
    """Hover trim held for T = 20 s: the power stays constant (checked: within 0.1 %), and the
    energy is P T / 3.6e6 kWh. The bound: the integral of a power that lies between its smallest and
    largest sample differs from P(0) T by at most (max - min) T, plus 1e-9 relative for rounding."""
    veh, tr, _ = hover
    model = TiltwingModel(veh, 0.01)
    x = tr.state()
    model.reset(r_n_m=x[0:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    p0 = model.outputs().power_kw
    powers = [p0]
    t_run = 20.0
    for _ in range(int(round(t_run / 0.01))):
        model.step(tr.u)
        powers.append(model.outputs().power_kw)
    # the step's fast sum (motors_power) is the table's sum (electric_power): 1e-12, rounding
    assert powers[-1] == pytest.approx(1e-3 * model.fm.electric_power(model.x, model.u_actual), rel=1e-12)
    spread = max(powers) - min(powers)
    assert spread < 1e-3 * p0
    e = model.outputs().energy_kwh
    assert abs(e - p0 * 1e3 * t_run / 3.6e6) <= spread * 1e3 * t_run / 3.6e6 + 1e-9 * e
    assert model.outputs().t_s == pytest.approx(t_run, abs=1e-9)
    model.reset(r_n_m=x[0:3], euler_rad=x[3:6], u=tr.u)
    assert model.outputs().energy_kwh == 0.0  # reset starts the count again


def test_zero_thrust_draws_no_power():
    """On the ground at idle (zero thrust) the motors are stopped: no power, no energy."""
    model = TiltwingModel(load_vehicle(), 0.01)
    for _ in range(10):
        model.step(np.asarray(model.u_actual))
    y = model.outputs()
    assert y.power_kw == 0.0 and y.energy_kwh == 0.0
