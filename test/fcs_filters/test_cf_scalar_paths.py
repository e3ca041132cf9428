"""The command filter's plain-float paths against the array statements they replace.

StickConditioner.step works per channel in floats and TrcFilter.step_scalar is TrcFilter.step for
one axis; both must give what the numpy statements give (dead_zone on the clipped stick and the
exact low-pass; the array TRC step), over random inputs including saturation and the dead zone.
Tolerance 1e-15 relative plus 1e-15 absolute: the same IEEE operations in the same order, so any
difference is a change of the law, not round-off.
"""

from __future__ import annotations

import math

import numpy as np

from tiltwing_fcs.command_filter.conditioning import StickConditioner, dead_zone
from tiltwing_fcs.command_filter.trc import TrcFilter

TOL = dict(rtol=1e-15, atol=1e-15)


def test_conditioner_matches_dead_zone_and_low_pass():
    rng = np.random.default_rng(3)
    for tau in (0.1, 0.0):
        c = StickConditioner(0.1, tau)
        y_ref = np.zeros(4)
        for _ in range(400):
            raw = rng.uniform(-1.4, 1.4, 4)
            raw[rng.random(4) < 0.2] = 0.0  # exact zeros and values inside the dead zone
            raw[rng.random(4) < 0.2] *= 0.05
            dt = float(rng.uniform(0.001, 0.05))
            u = dead_zone(np.clip(raw, -1.0, 1.0), 0.1)
            y_ref = u if tau <= 0.0 else y_ref + (1.0 - math.exp(-dt / tau)) * (u - y_ref)
            np.testing.assert_allclose(c.step(raw, dt), y_ref, **TOL)


def test_trc_scalar_step_matches_array_step():
    rng = np.random.default_rng(4)
    for k_i in (0.1, 0.0):
        f_arr, f_sc = TrcFilter(0.3, k_i, 0.8, 0.5, 0.5), TrcFilter(0.3, k_i, 0.8, 0.5, 0.5)
        f_arr.reset([1.0])
        f_sc.reset([1.0])
        for _ in range(400):
            v_d, v = rng.uniform(-6.0, 6.0, 2)  # large errors drive the integrator into its bound
            dt, w = float(rng.uniform(0.005, 0.05)), float(rng.uniform(0.0, 1.0))
            a_arr = float(f_arr.step([v_d], [v], dt, w)[0])
            a_sc = f_sc.step_scalar(float(v_d), float(v), dt, w)
            np.testing.assert_allclose(a_sc, a_arr, **TOL)
            np.testing.assert_allclose(f_sc.integ, f_arr.integ, **TOL)
            np.testing.assert_allclose(f_sc.v_f, f_arr.v_f, **TOL)
