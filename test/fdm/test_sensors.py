"""Sensor model (tiltwing_fdm.sensors): noise statistics, bias, delay, sample-and-hold, seeding,
the derived quantities, and off = identity.

Tolerances: the sample mean of N independent N(bias, sigma^2) draws has std sigma / sqrt(N)
(central limit), the sample std has std about sigma / sqrt(2 (N - 1)) (chi-square with N - 1
degrees of freedom); both are checked within 5 of those stds (a false failure once in ~10^6 per
channel, were the seed not fixed). Delay and sample-and-hold are exact in plant steps (no
tolerance: a step input is a step). Derived quantities are the module's own formulas checked
against independent ones (frames, the controller's specific force) to round-off (1e-12).
"""

import math

import numpy as np
import pytest

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_common.frames import G_MPS2, c_from_b, rotation_nb_matrix
from tiltwing_common.params import ParamError, load_params_file
from tiltwing_fcs.ndi import gravity_b, specific_force_measured
from tiltwing_fdm.sensors import PREFIX, SENSORS_SCHEMA, Sensors, sensors_or_none

DT = 0.01
D2R = math.pi / 180.0


def quiet(**overrides) -> dict:
    """Sensors on, every sigma and bias zero, then ``overrides`` (keys without 'sensors.')."""
    p = SENSORS_SCHEMA.defaults()
    for k, v in p.items():
        if "sigma" in k or "bias" in k:
            p[k] = [0.0] * 3 if isinstance(v, list) else 0.0
    p[PREFIX + "enabled"] = True
    p.update({PREFIX + k: v for k, v in overrides.items()})
    return p


def state(k: int, **fields) -> AircraftOutputs:
    """Outputs at step k of a moving, rotating aircraft (values chosen, not flown)."""
    y = AircraftOutputs(
        t_s=k * DT,
        seq=k,
        r_n_m=np.array([10.0, -5.0, -100.0]),
        euler_rad=np.array([0.1, 0.05, 2.0]),
        omega_b_radps=np.array([0.02, -0.01, 0.03]),
        v_n_mps=np.array([20.0, 5.0, -1.0]),
        n_b=np.array([0.05, 0.02, -1.1]),
        v_tas_mps=21.0,
        v_cas_mps=20.0,
        alpha_rad=0.04,
        beta_rad=0.01,
        altitude_m=100.0,
        h_hat_m=99.0,
        on_ground=False,
    )
    for name, v in fields.items():
        setattr(y, name, v)
    return y


def test_off_is_identity():
    s = Sensors(SENSORS_SCHEMA.defaults(), DT)
    assert not s.enabled
    y = state(0)
    assert s.sense(y) is y  # the very object: bit-identical
    assert sensors_or_none(SENSORS_SCHEMA.defaults(), DT) is None


def test_noise_mean_is_bias_and_std_is_sigma():
    n = 20000
    sig, bias = [0.1, 0.2, 0.3], [0.5, -0.5, 1.0]  # deg/s
    s = Sensors(quiet(**{"rates.sigma_degps": sig, "rates.bias_degps": bias, "altitude.sigma_m": 0.5}), DT)
    rates, alt = [], []
    for k in range(n):
        out = s.sense(state(k, omega_b_radps=np.zeros(3), altitude_m=100.0))
        rates.append(out.omega_b_radps)
        alt.append(out.altitude_m)
    rates = np.degrees(np.array(rates))
    sig, bias = np.array(sig), np.array(bias)
    assert np.all(np.abs(rates.mean(axis=0) - bias) < 5 * sig / math.sqrt(n))
    assert np.all(np.abs(rates.std(axis=0, ddof=1) / sig - 1.0) < 5 / math.sqrt(2 * (n - 1)))
    alt = np.array(alt)
    assert abs(alt.mean() - 100.0) < 5 * 0.5 / math.sqrt(n)
    assert abs(alt.std(ddof=1) / 0.5 - 1.0) < 5 / math.sqrt(2 * (n - 1))
    # the three axes are independent draws (correlation of independent series ~ 1/sqrt(n))
    c = np.corrcoef(rates.T)
    assert np.all(np.abs(c[np.triu_indices(3, 1)]) < 5 / math.sqrt(n))


@pytest.mark.parametrize("delay_s, steps", [(0.0, 0), (0.01, 1), (0.05, 5), (0.123, 12)])
def test_delay_is_exact_in_plant_steps(delay_s, steps):
    s = Sensors(quiet(**{"velocity.delay_s": delay_s}), DT)
    assert s.delay_steps("velocity") == steps
    k_step = 20
    seen = []
    for k in range(60):
        v = np.array([1.0, 0.0, 0.0]) if k >= k_step else np.zeros(3)
        seen.append(s.sense(state(k, v_n_mps=v)).v_n_mps[0])
    first = int(np.flatnonzero(np.array(seen) == 1.0)[0])
    assert first == k_step + steps
    assert np.all(np.array(seen[:first]) == 0.0)


def test_delay_reports_the_start_value_at_first():
    s = Sensors(quiet(**{"altitude.delay_s": 0.1}), DT)
    assert [s.sense(state(k, altitude_m=50.0 + k)).altitude_m for k in range(12)] == [50.0] * 11 + [51.0]


def test_sample_and_hold_at_the_sensor_rate():
    # 25 Hz at a 100 Hz plant: a new sample every 4 steps, at t = j / 25 s, held in between
    s = Sensors(quiet(**{"attitude.rate_hz": 25.0, "attitude.sigma_deg": [0.5, 0.5, 0.5]}), DT)
    theta = [s.sense(state(k, euler_rad=np.array([0.0, 0.001 * k, 0.0]))).euler_rad[1] for k in range(40)]
    theta = np.array(theta)
    changes = np.flatnonzero(np.diff(theta) != 0.0) + 1
    assert list(changes) == list(range(4, 40, 4))
    # a sample is the true value at its instant plus noise of sigma 0.5 deg (5 sigma)
    for j, k in enumerate(range(0, 40, 4)):
        assert abs(theta[k] - 0.001 * k) < 5 * 0.5 * D2R, j


def test_rate_zero_samples_every_step_with_fresh_noise():
    s = Sensors(quiet(**{"altitude.sigma_m": 1.0}), DT)
    a = [s.sense(state(k)).altitude_m for k in range(10)]
    assert len(set(a)) == 10


def test_seeded_repeatability():
    p = SENSORS_SCHEMA.defaults() | {PREFIX + "enabled": True, PREFIX + "seed": 7}

    def run(params):
        s = Sensors(params, DT)
        outs = [s.sense(state(k)) for k in range(50)]
        return np.array([np.concatenate([o.omega_b_radps, o.v_n_mps, o.euler_rad]) for o in outs])

    a, b = run(p), run(p)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, run(p | {PREFIX + "seed": 8}))
    # reset restarts the streams
    s = Sensors(p, DT)
    first = [s.sense(state(k)).altitude_m for k in range(5)]
    s.reset()
    assert [s.sense(state(k)).altitude_m for k in range(5)] == first


def test_one_channel_rate_leaves_the_others_noise_alone():
    # each channel has its own stream: a slower attitude sensor does not change the rate gyros' draws
    p = SENSORS_SCHEMA.defaults() | {PREFIX + "enabled": True}
    a = Sensors(p, DT)
    b = Sensors(p | {PREFIX + "attitude.rate_hz": 10.0}, DT)
    ra = [a.sense(state(k)).omega_b_radps for k in range(30)]
    rb = [b.sense(state(k)).omega_b_radps for k in range(30)]
    assert np.array_equal(np.array(ra), np.array(rb))


def test_derived_quantities_follow_the_sensed_ones():
    bias = {
        "attitude.bias_deg": [1.0, -2.0, 10.0],
        "velocity.bias_mps": [0.5, -0.3, 0.2],
        "specific_force.bias_g": [0.01, 0.0, -0.02],
        "rates.bias_degps": [0.5, 0.0, -0.5],
        "altitude.bias_m": 3.0,
        "air_data.airspeed_bias_mps": 1.5,
        "air_data.alpha_bias_deg": 2.0,
        "air_data.beta_bias_deg": -1.0,
    }
    y = state(0)
    s = Sensors(quiet(**bias), DT).sense(y)
    e = y.euler_rad + np.radians(bias["attitude.bias_deg"])
    assert s.euler_rad == pytest.approx(e, abs=1e-12)
    assert s.v_n_mps == pytest.approx(y.v_n_mps + bias["velocity.bias_mps"], abs=1e-12)
    assert s.omega_b_radps == pytest.approx(y.omega_b_radps + np.radians(bias["rates.bias_degps"]), abs=1e-12)
    assert s.n_b == pytest.approx(y.n_b + bias["specific_force.bias_g"], abs=1e-12)
    # v^B and v^C of eq:vc from the sensed velocity and attitude (frames' own rotations)
    v_b = rotation_nb_matrix(e).T @ s.v_n_mps
    assert s.v_b_mps == pytest.approx(v_b, abs=1e-12)
    assert np.array(c_from_b(e[0], e[1], v_b)) == pytest.approx(s.v_c_mps, abs=1e-12)
    # the controller's measured specific force is g times the sensed load factor (eq:loadfactor)
    f = specific_force_measured(s.v_b_dot_mps2, s.omega_b_radps, s.v_b_mps, gravity_b(e[0], e[1], G_MPS2))
    assert np.array(f) == pytest.approx(G_MPS2 * s.n_b, abs=1e-12)
    assert s.altitude_m == pytest.approx(103.0) and s.r_n_m[2] == pytest.approx(-103.0)
    assert s.h_hat_m == pytest.approx(102.0)
    assert s.r_n_m[:2] == pytest.approx(y.r_n_m[:2])
    assert s.v_tas_mps == pytest.approx(22.5) and s.v_cas_mps == pytest.approx(21.5)
    assert s.alpha_rad == pytest.approx(y.alpha_rad + 2 * D2R) and s.beta_rad == pytest.approx(y.beta_rad - D2R)
    assert s.chi_rad == pytest.approx(math.atan2(4.7, 20.5))
    assert s.v_gnd_mps == pytest.approx(math.hypot(20.5, 4.7))
    assert (s.t_s, s.seq, s.on_ground) == (y.t_s, y.seq, y.on_ground)


def test_heading_stays_wrapped():
    s = Sensors(quiet(**{"attitude.bias_deg": [0.0, 0.0, 10.0]}), DT)
    out = s.sense(state(0, euler_rad=np.array([0.0, 0.0, math.radians(175.0)])))
    assert out.euler_rad[2] == pytest.approx(math.radians(-175.0))


def test_shipped_file_is_off_and_errors_name_file_key_and_range(tmp_path):
    from tiltwing_common.params import find_params_dir

    p = load_params_file(f"{find_params_dir()}/sensors.yaml", SENSORS_SCHEMA)
    assert p[PREFIX + "enabled"] is False
    bad = tmp_path / "sensors.yaml"
    bad.write_text("fdm:\n  ros__parameters:\n    sensors:\n      velocity:\n        delay_s: 2.0\n")
    with pytest.raises(ParamError, match=r"sensors\.yaml.*sensors\.velocity\.delay_s.*\[0, 1\] s"):
        Sensors.from_file(bad, DT)


# ---- the compiled sensor stage -------------------------------------------------------------------
def test_block_drawn_noise_is_one_draw_per_sample():
    """The noise drawn in blocks is each channel's Generator drawn one sample (3 values, 1 for the
    altitude) per sample instant, in order, across block ends: with zero truth, unit sigma, no bias
    and no delay the sensed value is the draw itself (0 + 0 + 1 w is w: exact)."""
    p = quiet(
        **{
            "rates.sigma_degps": [1.0 / D2R] * 3,
            "altitude.sigma_m": 1.0,
            "velocity.rate_hz": 20.0,
            "velocity.sigma_mps": [1.0, 1.0, 1.0],
            "seed": 11,
        }
    )
    s = Sensors(p, DT)
    zero = dict(omega_b_radps=np.zeros(3), altitude_m=0.0, v_n_mps=np.zeros(3))
    n_steps = 3 * 3 * Sensors.BLOCK_SAMPLES + 7  # past the ends of the rates' and altitude's blocks
    outs = [s.sense(state(k, **zero)) for k in range(n_steps)]
    rngs = [np.random.default_rng(q) for q in np.random.SeedSequence(11).spawn(6)]
    rates = np.array([rngs[0].standard_normal(3) for _ in range(n_steps)])
    alt = np.array([rngs[4].standard_normal(1)[0] for _ in range(n_steps)])
    # velocity at 20 Hz: a new draw at every fifth step, held between
    vel = [rngs[3].standard_normal(3) for _ in range(n_steps // 5 + 1)]
    assert np.array_equal(np.array([o.omega_b_radps for o in outs]), rates)
    assert np.array_equal(np.array([o.altitude_m for o in outs]), alt)
    assert np.array_equal(np.array([o.v_n_mps for o in outs]), np.array([vel[k // 5] for k in range(n_steps)]))


def test_compiled_stage_equals_plain_python():
    """Sensors.sense with the compiled kernel and with its plain Python (kernels.pure_python) over
    a run with delays, sample rates, noise and biases on every channel: the same numbers to
    round-off (1e-12 relative: one evaluation of the same statements, the compiler may fuse
    multiply-adds; the noise and the hold are exact)."""
    from tiltwing_fdm import kernels as K

    if not K._KERNELS:
        pytest.skip("NUMBA_DISABLE_JIT=1: nothing compiled to compare")
    p = SENSORS_SCHEMA.defaults() | {
        PREFIX + "enabled": True,
        PREFIX + "seed": 5,
        PREFIX + "rates.delay_s": 0.03,
        PREFIX + "attitude.rate_hz": 50.0,
        PREFIX + "velocity.delay_s": 0.05,
        PREFIX + "velocity.rate_hz": 10.0,
        PREFIX + "altitude.delay_s": 0.02,
        PREFIX + "air_data.rate_hz": 25.0,
        PREFIX + "specific_force.bias_g": [0.01, -0.02, 0.03],
    }
    a, b = Sensors(p, DT), Sensors(p, DT)
    for k in range(300):
        y = state(
            k,
            euler_rad=np.array([0.1 * math.sin(0.05 * k), 0.05, 3.1 + 0.01 * k]),
            v_n_mps=np.array([20.0 + 0.1 * k, 5.0, -1.0]),
            altitude_m=100.0 + 0.3 * k,
        )
        oa = a.sense(y)
        with K.pure_python():
            ob = b.sense(y)
        for name, val in vars(ob).items():
            got = getattr(oa, name)
            if isinstance(val, (bool, int)):
                assert got == val, name
            else:
                va, vb = np.asarray(got, float), np.asarray(val, float)
                assert np.all(np.abs(va - vb) <= 1e-12 * np.maximum(np.abs(vb), 1.0)), (k, name)
