"""The symbolic flight dynamics of tiltwing_ocp against the simulation's own derivative.

The exact variant must equal tiltwing_fdm's eq:sys6dof (kernels.derivative) at a few hundred
random states and actuator sets to 1e-9 relative: both evaluate the same algebra in float64, so
any larger difference is a wrong term, not rounding (rounding gives ~1e-14). The smooth variant,
which the collocation uses, differs only by its documented stand-ins; its largest difference is
reported and bounded.
"""

from __future__ import annotations

import numpy as np
import pytest
from tiltwing_ocp.dynamics import SymbolicModel, check_against_simulation, random_flight_points

from tiltwing_ocp import sim


@pytest.fixture(scope="module")
def model():
    return SymbolicModel()


def test_exact_symbolic_model_equals_simulation(model):
    rep = check_against_simulation(model, n=300, seed=7)
    print(rep)
    # same float64 algebra on both sides: 1e-9 relative leaves room only for rounding
    assert rep["exact_rel"] < 1e-9, rep


def test_smooth_stand_ins_stay_close_and_vanish_in_level_flight(model):
    rep = check_against_simulation(model, n=300, seed=11)
    print(rep)
    # the stand-ins (smoothed max(h, 0), |u_f|, |v^B|, widths 0.05-0.5 m/s) move a derivative by
    # a few percent at worst at random states (low thrust, descent through the disc)
    assert rep["smooth_rel"] < 0.05, rep
    # at cruise (50 m/s, thrust on, positive inflow) every stand-in is far from its kink:
    # the smoothing widths are 1e-3..1e-2 of the inflow and airspeed, effect below 1e-4
    x = np.zeros(12)
    x[2], x[6], x[8] = -200.0, 50.0, 1.0
    u = np.zeros(sim.N_U)
    u[:8] = 150.0
    ref = sim.sim_derivative(model.vehicle, x, u)
    f = np.asarray(model.f(x, u)).ravel()
    assert np.max(np.abs(f - ref) / np.maximum(np.abs(ref), 1.0)) < 1e-4


def test_random_points_are_above_the_gear(model):
    X, _ = random_flight_points(50, 3, model)
    # the symbolic model has no gear: every check point must be out of its reach
    assert np.all(X[:, 2] < -model.gear_reach_m)
