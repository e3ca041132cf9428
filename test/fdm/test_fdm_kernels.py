"""Compiled kernels of the model (tiltwing_model.kernels) and the plant (tiltwing_fdm.kernels)
against their plain Python (.py_func) and the pure-Python reference statements.

The compiled code must give the same numbers as the same code run by the interpreter (1e-12
relative, 1e-12 absolute below magnitude 1) on random states and actuators from hover to cruise
and in ground contact: loads, gear, station jacobian, effectiveness, single RK4 steps and the
outputs. Each comparison is of one evaluation from the same inputs: the two differ only in
rounding (the compiler may fuse multiply-adds, and does so differently on another CPU), a few
units in the last place of float64 (about 1e-16 relative) per operation, so 1e-12 leaves three
orders of magnitude for the operations of one step. Trajectories are not compared: over stiff
gear contact a last-bit difference grows from step to step, which says nothing about the kernels.
Also: the kernels' ISA and R_NB agree with the reference statements (test/support/
reference_models.py), the kernels' actuator indices are the layout's, and warm_up covers every
argument type the Python wrappers pass (no compile later, mid-flight).
"""

import math

import numpy as np
import pytest
from reference_models import calibrated_airspeed, density
from tiltwing_model.effectiveness import pseudo_control_effectiveness
from tiltwing_model.forces import force_model
from tiltwing_model.limits import actuator_limits

from tiltwing_common import actuator_layout as layout
from tiltwing_common.frames import c_from_b, rotation_nb, wrap_pi
from tiltwing_fdm import kernels as K
from tiltwing_fdm.model import TiltwingModel, forces_moments, ground_rest_height
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_model import kernels as MK

compiled = pytest.mark.skipif(not K._KERNELS, reason="NUMBA_DISABLE_JIT=1: nothing compiled to compare")


def _close(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    assert np.all(np.abs(a - b) <= 1e-12 * np.maximum(np.abs(b), 1.0)), np.max(np.abs(a - b))


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def _states(veh, n, seed):
    """n random (x, u): around the hover, 20 m/s and 50 m/s trims with perturbed attitude, speed,
    rates and actuators anywhere in their limits; a third of them low over or on the ground."""
    rng = np.random.default_rng(seed)
    lo, hi, _ = actuator_limits(veh)
    trims = [trim_hover(veh), trim_cruise(veh, 20.0), trim_cruise(veh, 50.0)]
    h_rest = ground_rest_height(veh)
    out = []
    for k in range(n):
        tr = trims[k % 3]
        x = tr.state()
        x[3:6] += rng.uniform(-1, 1, 3) * [0.5, 0.4, math.pi]
        x[6:9] += rng.normal(0.0, 4.0, 3)
        x[9:12] = rng.normal(0.0, 0.5, 3)
        if k % 3 == 0:
            x[2] = -h_rest + rng.uniform(-0.3, 0.1)  # gear in and out of contact
            x[3:5] *= 0.2
        u = np.clip(tr.u + rng.normal(0.0, 0.2, 15) * (hi - lo), lo, hi)
        if rng.random() < 0.15:
            u[:8] = 0.0
        out.append((x, u))
    return out


@compiled
def test_loads_gear_and_effectiveness_equal_plain_python(veh):
    fm = force_model(veh)
    cases = _states(veh, 150, 11)
    jit = []
    for x, u in cases:
        R = rotation_nb(*x[3:6])
        rho = density(-x[2])
        jit.append(
            (
                fm.loads(x, u),
                forces_moments(x, u, veh),
                pseudo_control_effectiveness(x, u, veh),
                fm.gear.loads(x[2], R, *x[6:12]),
                [
                    fm.station_jacobian(i, *x[6:12], rho, u[i], u[8 + i // 4], u[10 + fm.stations[i][5]])
                    for i in range(8)
                ],
            )
        )
    with K.pure_python():
        for (x, u), (ld, fmm, eff, gear, jac) in zip(cases, jit):
            R = rotation_nb(*x[3:6])
            rho = density(-x[2])
            ld_p = fm.loads(x, u)
            _close(ld[0] + ld[1], ld_p[0] + ld_p[1])
            assert ld[2] == ld_p[2]
            for a, b in zip(fmm, forces_moments(x, u, veh)):
                _close(a, b)
            nu, B = pseudo_control_effectiveness(x, u, veh)
            _close(eff[0], nu)
            _close(eff[1], B)
            g_p = fm.gear.loads(x[2], R, *x[6:12])
            _close(gear[:6], g_p[:6])
            assert gear[6] == g_p[6]
            for i in range(8):
                _close(jac[i], fm.station_jacobian(i, *x[6:12], rho, u[i], u[8 + i // 4], u[10 + fm.stations[i][5]]))
    contact = [c[3][6] for c in jit]
    assert any(contact) and not all(contact)  # both sides of the gear's contact were tested


@compiled
@pytest.mark.parametrize("aligned", [False, True])
def test_model_steps_and_outputs_equal_plain_python(veh, aligned):
    """Along 60-step trajectories from 12 random states under random commands, every single step:
    the interpreter's step from the compiled trajectory's state, outputs and the step's energy
    included; with the tilts
    independent and aligned (actuator kernel)."""
    v = veh.replace(**{"wing.tilt_aligned": aligned}) if aligned else veh
    lo, hi, _ = actuator_limits(v)
    rng = np.random.default_rng(5 + aligned)
    ma, mb = TiltwingModel(v, 0.01), TiltwingModel(v, 0.01)
    phases = set()
    for x, u in _states(v, 12, 21 + aligned):
        for m in (ma, mb):
            m.reset(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=u)
        for _ in range(60):
            cmd = np.clip(u + rng.normal(0.0, 0.1, 15) * (hi - lo), lo, hi)
            xa = ma.x
            mb.reset(
                r_n_m=xa[:3], euler_rad=xa[3:6], v_b_mps=xa[6:9], omega_b_radps=xa[9:12], u=ma.u_actual, t_s=ma.t_s
            )
            e_before = ma.energy_j
            ma.step(cmd)
            oa = ma.outputs()
            with K.pure_python():
                assert not hasattr(K.model_step, "py_func")  # the interpreter runs it
                assert not hasattr(MK.loads, "py_func")  # and the model's kernels too
                mb.step(cmd)
                ob = mb.outputs()
            phases.add((oa.on_ground, oa.phase))
            _close(ma.x, mb.x)
            _close(ma.u_actual, mb.u_actual)
            _close(ma.energy_j - e_before, mb.energy_j)  # the energy of this step (mb restarts each step)
            for name, val in vars(ob).items():
                if name in ("seq", "energy_kwh"):  # step counters and energy: mb restarts each step
                    continue
                if isinstance(val, (bool, int)):
                    assert getattr(oa, name) == val, name
                else:
                    _close(getattr(oa, name), val)
    assert {g for g, _ in phases} == {True, False} and len({p for _, p in phases}) >= 2


def test_kernel_copies_equal_the_reference_modules(veh):
    """kernels.density, calibrated_airspeed, rotation_nb, wrap_pi and the v^C of outputs_vector
    against the reference statements (reference_models, tiltwing_common.frames)."""
    prm = force_model(veh).prm
    for h in (-800.0, 0.0, 123.4, 2000.0, 10999.0, 15000.0):
        assert MK.density(prm, h) == pytest.approx(density(h), rel=1e-14)
        for v in (0.0, 10.0, 55.0, 120.0):
            assert MK.calibrated_airspeed(prm, v, h) == pytest.approx(calibrated_airspeed(v, h), rel=1e-14, abs=1e-12)
    rng = np.random.default_rng(2)
    m = TiltwingModel(veh, 0.01)
    for _ in range(20):
        e = rng.uniform(-math.pi, math.pi, 3)
        _close(MK.rotation_nb(*e), rotation_nb(*e))
        vb = rng.normal(0, 20, 3)
        m.reset(r_n_m=(0.0, 0.0, -50.0), euler_rad=e * [1, 0.45, 1], v_b_mps=vb)
        _close(m.outputs().v_c_mps, np.array(c_from_b(*(e * [1, 0.45, 1])[:2], vb)))
    # the same [-pi, pi) on both sides of the cut (odd multiples of pi map to -pi in both); 1e-12 rad
    # leaves room for a compiled modulo that rounds differently from the interpreter's
    for a in [*rng.uniform(-20.0, 20.0, 50), *(k * math.pi for k in range(-3, 4))]:
        assert K.wrap_pi(a) == pytest.approx(wrap_pi(a), abs=1e-12), a


@compiled
def test_warm_up_covers_the_argument_types_of_every_wrapper(veh):
    """After warm_up, calling the public API with lists, tuples, ints, float32 and strided arrays
    compiles nothing new (a compile in a running node would stall it for seconds)."""
    K.warm_up()
    kernels = [getattr(K, n) for n in K._KERNELS] + [getattr(MK, n) for n in MK._KERNELS]
    before = [len(k.signatures) for k in kernels]
    fm = force_model(veh)
    tr = trim_hover(veh)
    x, u = tr.state(), tr.u
    x_strided = np.repeat(x, 2)[::2]
    u32 = u.astype(np.float32)
    forces_moments(list(x), tuple(u), veh)
    forces_moments(x_strided, u32, veh)
    pseudo_control_effectiveness(list(x), list(u), veh)
    pseudo_control_effectiveness(x_strided, u32, veh)
    fm.loads(list(x), tuple(u), rotation_nb(0, 0, 0))
    fm.setup(list(u))
    fm.station(0, 1, 0, 0, 0, 0, 0, 1, 500, 1, 0)
    fm.station_setup(0, 500, 1, 0)
    fm.strip_loads([0, 1, 0, 1, 0, 0.5, 0, 0, 0], 1, 0, 0, 0, 0, 0, 1)
    fm.station_jacobian(np.int64(1), 1, 0, 0, 0, 0, 0, 1, 500, 1, 0)
    fm.airframe(1, 0, 0, 0, 0, 0, 1, 0)
    fm.airbrake_column(1, 0, 0, 1, 0)
    fm.gear.loads(0, list(rotation_nb(0, 0, 0)), 0, 0, 0, 0, 0, 0)
    m = TiltwingModel(veh, 0.01)
    m.rb.derivative(list(x), [0, 0, 0], (0, 0, 0))
    m.derivative(list(x), list(u))
    m.step(list(u))
    m.step(u32)
    m.step(np.repeat(u, 2)[::2])
    m.outputs()
    m.act.step(list(u))
    fm.effectiveness(list(x), tuple(u))
    from tiltwing_fdm.environment import Environment
    from tiltwing_fdm.sensors import SENSORS_SCHEMA, Sensors

    for e in (Environment({"turbulence.intensity": "light", "gust.amplitude_n_mps": [1, 0, 0]}), Environment()):
        e.sample(1, 0.01, 10, 3, 0)
        e.sample(np.float32(1.0), np.float64(0.01), np.int64(10), 3.0, 0.5)
        e.sample_at_state(1.0, 0.01, x, np.zeros(3))
    mw = TiltwingModel(veh, 0.01, Environment({"wind.speed_mps": 3.0}))
    mw.step(u)
    sen = Sensors(SENSORS_SCHEMA.defaults() | {"sensors.enabled": True, "sensors.rates.delay_s": 0.02}, 0.01)
    y = m.outputs()
    sen.sense(y)
    y.euler_rad, y.n_b, y.altitude_m, y.t_s = y.euler_rad.astype(np.float32), np.repeat(y.n_b, 2)[::2], 1, 0
    sen.sense(y)
    after = [len(k.signatures) for k in kernels]
    assert after == before


def test_kernel_actuator_indices_are_the_layout():
    """The model's kernels name the actuator vector's entries themselves (a compiled kernel's
    constants come from its own file); they are the entries of tiltwing_common.actuator_layout."""
    assert (MK.U_THRUST, MK.U_TILT_FRONT, MK.U_TILT_REAR, MK.U_ELEVON, MK.U_AIRBRAKE, MK.N_U) == (
        layout.THRUST.start,
        layout.TILT.start,
        layout.TILT.start + 1,
        layout.ELEVON.start,
        layout.AIRBRAKE,
        layout.N_U,
    )
    assert layout.THRUST.stop == MK.U_TILT_FRONT and layout.ELEVON.stop == MK.U_AIRBRAKE


_CACHE_SNIPPET = """
import numpy as np
from tiltwing_model import kernels as K
prm = np.full(K.N_PRM, 0.5)
prm[K.ISA_T0] = 2.0
R = K.rotation_nb(0.1, -0.2, 0.3)
out = (K.density(prm, 1.0), K.airframe(prm, 30.0, 1.0, 2.0, 0.1, 0.2, 0.3, 1.2, 0.4),
       K.gear_loads(np.ones((4, 3)), prm, 0.5, R, 1.0, 2.0, 3.0, 0.1, 0.2, 0.3))
kernels = (K.rotation_nb, K.density, K.airframe, K.gear_loads)
print(repr(out), sum(sum(k.stats.cache_misses.values()) for k in kernels),
      sum(sum(k.stats.cache_hits.values()) for k in kernels), sep="|")
"""


@compiled
def test_processes_compiling_into_one_cache_at_once_agree_and_fill_it(tmp_path):
    """Nodes start together: two processes compiling into the same empty cache at once both work
    and agree, and a third process then loads the kernels from that cache, compiling nothing."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    procs = [
        subprocess.Popen([sys.executable, "-c", _CACHE_SNIPPET], env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    first = [p.communicate(timeout=120)[0].strip().split("|") for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert first[0][0] == first[1][0] and all(int(f[1]) > 0 for f in first)  # both compiled
    third = (
        subprocess.run(
            [sys.executable, "-c", _CACHE_SNIPPET], env=env, stdout=subprocess.PIPE, text=True, timeout=120, check=True
        )
        .stdout.strip()
        .split("|")
    )
    assert third[0] == first[0][0] and third[1] == "0" and int(third[2]) == 4
