"""Model mismatch on the controller's side (params/onboard_model.yaml ``mismatch.``,
tiltwing_fcs.onboard_model.apply_mismatch): the factors reach the onboard model and not the plant,
and each acts as derived by hand.

* mass, inertia and actuator time-constant factors: the controller's m, J and per-step actuator
  gains 1 - exp(-dt / (f tau)) change, the plant's do not (in the chain a campaign builds);
* CG offset d = (dx, 0, dz): every position of the model is measured from the assumed CG, so
  the model's moments are those about another point, m' = m - d x F; in hover at rest (no
  fuselage, fin or air-brake load, which act at the CG or need airspeed) the pitching moment and
  each column of its effectiveness obey m'_y = m_y - dz f_x + dx f_z to round-off;
* thrust effectiveness k: the model's loads at thrusts T are the unscaled model's at k T, and its
  thrust columns of B are k times the unscaled ones there (chain rule);
* the shipped file is neutral: the onboard model equals the plant unless a study sets factors.
"""

import math

import numpy as np
import pytest

from tiltwing_common.actuator_layout import THRUST
from tiltwing_common.params import find_params_dir, load_params_file
from tiltwing_fcs.onboard_model import MISMATCH, ONBOARD_MODEL_SCHEMA, OnboardModel
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.campaign_run import chain_params

DT = 0.01
FX, FZ, MY = 0, 1, 3  # rows of nu = [f_x, f_z, m_x, m_y, m_z]


def onboard(**mismatch):
    values = load_params_file(f"{find_params_dir()}/onboard_model.yaml", ONBOARD_MODEL_SCHEMA)
    return OnboardModel.from_params(values | {MISMATCH + k: v for k, v in mismatch.items()})


@pytest.fixture(scope="module")
def hover():
    tr = trim_hover(load_vehicle())
    x = np.asarray(tr.state(), float)
    x[6:12] = 0.0  # at rest: no airspeed, no rates
    return list(x), np.asarray(tr.u, float)


def test_factors_reach_the_onboard_model_and_not_the_plant():
    base, base_plant = chain_params({}, None)
    P, plant = chain_params(
        {
            "param.onboard_model.mismatch.mass": 1.1,
            "param.onboard_model.mismatch.inertia": [0.9, 1.2, 1.0],
            "param.onboard_model.mismatch.actuator_tau": [1.5, 1.0, 1.0, 1.0],
        },
        None,
    )
    assert P.onboard.mass_kg == pytest.approx(1.1 * base.onboard.mass_kg, rel=1e-12)
    J, J0 = P.onboard.inertia_kgm2, base.onboard.inertia_kgm2
    assert np.diag(J) == pytest.approx(np.diag(J0) * [0.9, 1.2, 1.0], rel=1e-12)
    tau = base.onboard.vehicle["act.thrust_tau_s"]
    assert P.onboard.step_gains(DT)[0] == pytest.approx(1.0 - math.exp(-DT / (1.5 * tau)), rel=1e-12)
    # the plant is the one of aircraft.yaml
    assert plant.values == base_plant.values
    assert plant.values["mass_kg"] == base.onboard.mass_kg


def test_a_cg_offset_moves_the_moment_reference_point(hover):
    x, u = hover
    nu0, B0 = onboard().effectiveness(x, u)
    dx, dz = 0.05, -0.02
    nu1, B1 = onboard(cg_offset_m=[dx, dz]).effectiveness(x, u)
    scale = np.abs(nu0[MY]) + np.abs(nu0[FZ]) * 0.05  # N m; round-off of sums of eight stations
    assert nu1[MY] == pytest.approx(nu0[MY] - dz * nu0[FX] + dx * nu0[FZ], abs=1e-9 * scale)
    assert nu1[[FX, FZ]] == pytest.approx(nu0[[FX, FZ]], rel=1e-12)
    expected = B0[MY] - dz * B0[FX] + dx * B0[FZ]
    assert B1[MY] == pytest.approx(expected, abs=1e-9 * np.abs(B0[FZ]).max())
    # a real change: a forward CG error of 5 cm moves the hover's pitching moment by 5 cm x weight
    assert abs(nu1[MY] - nu0[MY]) > 0.04 * abs(nu0[FZ])


def test_thrust_effectiveness_scales_the_thrust_the_model_believes(hover):
    x, u = hover
    k = 0.9
    nu_k, B_k = onboard(thrust_effectiveness=k).effectiveness(x, u)
    u_scaled = u.copy()
    u_scaled[THRUST] *= k
    nu_ref, B_ref = onboard().effectiveness(x, u_scaled)
    assert nu_k == pytest.approx(nu_ref, rel=1e-12, abs=1e-9)
    assert B_k[:, THRUST] == pytest.approx(k * B_ref[:, THRUST], rel=1e-12, abs=1e-9)
    others = np.ones(B_k.shape[1], bool)
    others[THRUST] = False
    assert B_k[:, others] == pytest.approx(B_ref[:, others], rel=1e-12, abs=1e-9)
    # the hover's vertical force is 10 % short in the model's eyes
    nu_1, _ = onboard().effectiveness(x, u)
    assert nu_k[FZ] / nu_1[FZ] == pytest.approx(0.9, rel=0.02)  # slipstream loads follow sqrt(T): not exactly k


def test_the_shipped_file_is_neutral():
    values = load_params_file(f"{find_params_dir()}/onboard_model.yaml", ONBOARD_MODEL_SCHEMA)
    for p in ONBOARD_MODEL_SCHEMA:
        if p.name.startswith(MISMATCH):
            assert values[p.name] == p.default, p.name
            neutral = 0.0 if p.name.endswith("cg_offset_m") else 1.0
            assert np.all(np.asarray(values[p.name]) == neutral), p.name
