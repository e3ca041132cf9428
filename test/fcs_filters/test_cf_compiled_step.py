"""CommandFilter's compiled step (filter_kernel.filter_step) against the sub-filter objects stepped
in the interpreter (CommandFilter.compiled = False), which are the documented laws.

Random walks through hover, transition and cruise, with the stick in and out of the dead zone,
released and NaN sticks, weight on wheels, sink and climb, varying step lengths, a live gain change
and a restart. Every FilterOutput field and the sub-filters' state must agree. Tolerance 1e-12
relative plus 1e-12 absolute: both paths run the same IEEE operations in the same order (numba
without fastmath, the platform's libm for exp, tan and atan), so a difference beyond the last bits
is a wrong translation of a law, not round-off.
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_fcs.command_filter import CommandFilter

TOL = dict(rtol=1e-12, atol=1e-12)
FIELDS = ("v_c_d_mps", "v_c_dot_d_mps2", "euler_d_rad", "euler_dot_d_radps", "stick_conditioned")
SCALARS = ("t_s", "h_com_m", "h_dot_com_mps", "psi_dot_c_radps", "hat_funnel_eta")


def _outputs(rng, t, v_x, h):
    o = AircraftOutputs(
        t_s=t,
        v_c_mps=np.array([v_x, rng.normal(0.0, 1.0), rng.normal(0.0, 1.0)]),
        altitude_m=h,
        h_hat_m=h - 2.0,
        on_ground=bool(h < 2.5),
        euler_rad=rng.normal(0.0, 0.2, 3),
        chi_rad=float(rng.normal(0.0, 0.3)),
        beta_rad=float(rng.normal(0.0, 0.05)),
        r_n_m=np.array([0.0, 0.0, -h]),
    )
    o.actuators[8:10] = rng.uniform(0.0, math.pi / 2, 2)
    return o


def _state(f):
    return [
        *f.cond.y, f.forward.hd.r, f.forward.vdot_com, f.altitude.h_com, f.altitude.hdot_com, f.lateral.hd.r,
        f.lateral.a_y_c, f.lateral.psi_dot_c, f.lateral.a_trc, f.lateral.v_y_d_dot, *f.lateral.trc.v_f,
        *f.lateral.trc.integ, f.yaw.psi_prime, f.yaw.psi_dot_com, f._phi_prev,
    ]  # fmt: skip


def test_compiled_step_matches_the_sub_filters():
    rng = np.random.default_rng(21)
    fc, fi = CommandFilter(dt_s=0.01), CommandFilter(dt_s=0.01)
    fi.compiled = False
    t, v_x, h = 0.0, 0.0, 2.0
    for k in range(6000):
        if k == 3000:
            gains = {"altitude.k_h": 0.8, "lateral.trc_k_i": 0.2}
            fc.set_gains(gains)
            fi.set_gains(gains)
        if k == 4500:
            t = 0.0  # outputs older than the previous ones: both re-initialise
        t += float(rng.choice([0.01, 0.01, 0.005, 0.02, 0.5]))
        v_x = float(np.clip(v_x + rng.normal(0.0, 0.4), -3.0, 70.0))
        h = float(np.clip(h + rng.normal(0.0, 0.3), 2.0, 200.0))
        o = _outputs(rng, t, v_x, h)
        stick = rng.uniform(-1.2, 1.2, 4)
        stick[rng.random(4) < 0.3] *= 0.05  # inside the dead zone
        if rng.random() < 0.02:
            stick[int(rng.integers(4))] = math.nan
        released = bool(rng.random() < 0.03)
        dt = None if rng.random() < 0.9 else float(rng.uniform(0.001, 0.05))
        a = fc.step(stick.tolist(), o, released=released, dt_s=dt)
        b = fi.step(stick.tolist(), o, released=released, dt_s=dt)
        for name in FIELDS:
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), **TOL, err_msg=f"{name} at {k}")
        for name in SCALARS:
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), **TOL, err_msg=f"{name} at {k}")
        assert (a.channel_mode, a.phase, a.stick_released) == (b.channel_mode, b.phase, b.stick_released)
        np.testing.assert_allclose(_state(fc), _state(fi), **TOL, err_msg=f"state at {k}")


def test_position_hold_runs_the_sub_filters():
    """With the position hold enabled the step is the interpreted one, whatever ``compiled`` says."""
    f = CommandFilter({"position_hold.enabled": True}, dt_s=0.01)
    o = AircraftOutputs(t_s=0.0, on_ground=False, altitude_m=30.0, h_hat_m=30.0)
    o.actuators[8:10] = math.pi / 2
    f.step([0.0] * 4, o)
    o.t_s, o.r_n_m = 0.01, np.array([1.0, 0.0, -30.0])
    c = f.step([0.0] * 4, o)
    assert f.hold.r_hold is not None and c.v_c_d_mps[0] < 0.0  # pulled back towards the hold point
