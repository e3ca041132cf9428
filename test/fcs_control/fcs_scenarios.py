"""Closed-loop scenarios for the controller tests: trimmed starts and step commanders."""

import math

import numpy as np

from tiltwing_fcs.controller import CONTROLLER_SCHEMA
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.reference_model import LimitedSecondOrder
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_tools.sim_chain import run_closed_loop

_TRIMS = {}


def trim_state(vehicle, v_mps: float) -> dict:
    """TiltwingModel.reset keywords of level trim at v_mps (hover for 0), 100 m up (cached)."""
    if v_mps not in _TRIMS:
        tr = trim_hover(vehicle) if v_mps == 0.0 else trim_cruise(vehicle, v_mps)
        assert tr.ok
        x = tr.state()
        _TRIMS[v_mps] = dict(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)
    return _TRIMS[v_mps]


def step_commander(v0, dv_c, deuler, t_step=0.5):
    """Desired v^C = v0 + dv_c and Euler angles = deuler (rad) from t_step on (zero before)."""

    def commander(t, y):
        on = t >= t_step - 1e-9
        return FilterOutput(
            t_s=t,
            v_c_d_mps=np.asarray(v0, float) + (np.asarray(dv_c, float) if on else 0.0),
            euler_d_rad=np.asarray(deuler, float) * on,
        )

    return commander


def expected_reference(log, params=None, dt=0.01):
    """The un-hedged reference-model response (v^C, Euler) to the logged desired values, from the
    logged initial state: what the closed loop should follow."""
    p = CONTROLLER_SCHEMA.resolve(params or {})
    vel = LimitedSecondOrder(
        p["ref.vel.omega_radps"],
        p["ref.vel.zeta"],
        dt,
        p["ref.vel.lo_mps"],
        p["ref.vel.hi_mps"],
        p["ref.vel.rate_lo_mps2"],
        p["ref.vel.rate_hi_mps2"],
        -np.asarray(p["ref.vel.acc_max_mps3"]),
        p["ref.vel.acc_max_mps3"],
    )
    amax = np.array([*p["ref.att.max_rad"], 1e9])
    att = LimitedSecondOrder(
        p["ref.att.omega_radps"],
        p["ref.att.zeta"],
        dt,
        -amax,
        amax,
        -np.asarray(p["ref.att.rate_max_radps"]),
        p["ref.att.rate_max_radps"],
        -np.asarray(p["ref.att.acc_max_radps2"]),
        p["ref.att.acc_max_radps2"],
    )
    vel.reset(log["y.v_c_mps"][0])
    att.reset(log["y.euler_rad"][0])
    v = np.array([vel.step(d).sigma for d in log["cmd.v_c_d_mps"]])
    e = np.array([att.step(d).sigma for d in log["cmd.euler_d_rad"]])
    return v, e


def wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


__all__ = ["trim_state", "step_commander", "expected_reference", "run_closed_loop", "wrap"]
