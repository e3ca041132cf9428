"""Atmosphere in motion (tiltwing_fdm.environment): Dryden turbulence against its MIL-F-8785C
spectra and variance, seeding, the 1-cosine gust's load factor in cruise, steady wind in hover,
air data of the air-relative velocity, and still air leaving the plant exactly as it was."""

import math

import numpy as np
import pytest
from scipy import signal, stats

from tiltwing_common.frames import rotation_nb_matrix
from tiltwing_common.params import ParamError, load_params_file
from tiltwing_fdm import kernels as K
from tiltwing_fdm.environment import (
    ENVIRONMENT_SCHEMA,
    FT_M,
    KT_MPS,
    Dryden,
    Environment,
    dryden_scales,
    environment_from_params,
)
from tiltwing_fdm.model import TiltwingModel, force_model
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_model import kernels as MK


@pytest.fixture(scope="module")
def veh():
    return load_vehicle()


def env(**kw):
    """Environment from flat ENVIRONMENT_SCHEMA keys given with '__' for '.'."""
    return Environment({k.replace("__", "."): v for k, v in kw.items()})


# ---- Dryden forms --------------------------------------------------------------------------------
def test_scales_low_altitude_by_hand():
    """MIL-F-8785C low altitude at h = 100 ft, moderate (W_20 = 30 kt): L_w = h, L_u = L_v =
    h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W_20, sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4."""
    su, sv, sw, lu, lv, lw = dryden_scales(100.0 * FT_M, "moderate")
    k = 0.177 + 0.0823
    assert lw == pytest.approx(100.0 * FT_M, rel=1e-12)
    assert lu == lv == pytest.approx(100.0 / k**1.2 * FT_M, rel=1e-12)
    assert sw == pytest.approx(3.0 * KT_MPS, rel=1e-12)
    assert su == sv == pytest.approx(3.0 * KT_MPS / k**0.4, rel=1e-12)


def test_scales_high_and_medium_altitude():
    """Above 2000 ft: isotropic, L = 1750 ft, sigma from the exceedance table (1e-3 at 3750 ft:
    10.6 ft/s); between 1000 and 2000 ft linear between the two."""
    su, sv, sw, lu, lv, lw = dryden_scales(3750.0 * FT_M, "moderate")
    assert su == sv == sw == pytest.approx(10.6 * FT_M, rel=1e-12)
    assert lu == lv == lw == pytest.approx(1750.0 * FT_M, rel=1e-12)
    lo, hi = dryden_scales(1000.0 * FT_M, "severe"), dryden_scales(2000.0 * FT_M, "severe")
    mid = dryden_scales(1500.0 * FT_M, "severe")
    assert mid == pytest.approx(tuple(0.5 * (a + b) for a, b in zip(lo, hi, strict=True)), rel=1e-12)


def _dryden_record(intensity, seed, n, dt, h, v):
    d = Dryden(intensity, seed)
    out = np.empty((n, 3))
    for i in range(n):
        out[i] = d.sample(dt, h, v)
    return out


def _psd_u(f_hz, s, L, v):
    w = 2.0 * math.pi * f_hz
    return s * s * 2.0 * L / (math.pi * v) / (1.0 + (L * w / v) ** 2)


def _psd_vw(f_hz, s, L, v):
    w = 2.0 * math.pi * f_hz
    x = (L * w / v) ** 2
    return s * s * L / (math.pi * v) * (1.0 + 3.0 * x) / (1.0 + x) ** 2


def _aliased_one_sided_hz(psd, f, fs, *args):
    """The sampled process' one-sided PSD per Hz: the continuous one-sided PSD per rad/s (x 2 pi
    per Hz), folded back from every alias f + k fs (k = -200..200) as sampling does."""
    tot = np.zeros_like(f)
    for k in range(-200, 201):
        tot += psd(np.abs(f + k * fs), *args) * 0.5  # two-sided density at f + k fs
    return 2.0 * tot * 2.0 * math.pi


H_M, V_MPS = 30.0, 60.0  # 98 ft: L_u = 152 m, L_w = 30 m; time scales L/V of 2.5 s and 0.5 s
SEEDS = (1, 2, 3, 4)


@pytest.mark.parametrize("dt", [0.02, 0.05])
def test_dryden_spectra_match_mil_f_8785c(dt):
    """Welch PSD of u_g, v_g, w_g (moderate, 4 seeds, 150000 samples each) against the analytic
    Dryden PSD as sampled at this dt (aliases folded in: the discretisation is exact, so the sampled
    process has exactly that spectrum), band-averaged over groups of 16 bins from 0.01 Hz to 0.45 fs.

    Band: a Welch estimate with K segments (Hann, 50 % overlap) is sigma^2-distributed as
    chi^2_nu / nu with nu = 2 K / 1.056 per bin (Welch's variance factor for that overlap); Hann
    makes neighbouring bins correlated, so 16 bins are counted as 8 independent ones. Every band
    must lie inside the chi^2 quantiles of probability 1e-5 and 1 - 1e-5 (+-6.5 % here; 57 bands
    x 3 components x 2 step sizes: odds of a false failure under 1e-2, and the seeds are fixed, so
    a run that passes passes again). Measured: band ratios 0.96..1.04, their spread 1.3 % against
    the 1.5 % this count predicts (the per-bin spread, 4.2 %, is the chi^2 one: 4.3 %)."""
    n, nper = 150_000, 2048
    fs = 1.0 / dt
    su, sv, sw, lu, lv, lw = dryden_scales(H_M, "moderate")
    recs = [_dryden_record("moderate", s, n, dt, H_M, V_MPS) for s in SEEDS]
    k_seg = len(SEEDS) * (2 * n // nper - 1)
    nu = 2.0 * k_seg / 1.056 * 8.0
    lo_q, hi_q = stats.chi2.ppf(1e-5, nu) / nu, stats.chi2.ppf(1.0 - 1e-5, nu) / nu
    for j, (psd, s, L) in enumerate(((_psd_u, su, lu), (_psd_vw, sv, lv), (_psd_vw, sw, lw))):
        est = None
        for r in recs:
            f, p = signal.welch(r[:, j], fs=fs, window="hann", nperseg=nper, noverlap=nper // 2, detrend=False)
            est = p if est is None else est + p
        est /= len(recs)
        keep = (f >= 0.01) & (f <= 0.45 * fs)
        f, est = f[keep], est[keep]
        ref = _aliased_one_sided_hz(psd, f, fs, s, L, V_MPS)
        m = (len(f) // 16) * 16
        ratio = est[:m].reshape(-1, 16).mean(axis=1) / ref[:m].reshape(-1, 16).mean(axis=1)
        assert np.all((ratio > lo_q) & (ratio < hi_q)), (j, ratio.min(), ratio.max(), lo_q, hi_q)


def test_dryden_variance_is_sigma_squared():
    """Sample variance of u_g, v_g, w_g over 4 seeds x 6000 s equals sigma^2 of MIL-F-8785C.

    Band: for a Gaussian process the variance estimate over a record T has relative standard
    deviation sqrt(2 int rho^2 dtau / T); the Dryden correlations give int rho^2 = L/V for u and
    5/8 L/V for v, w. Each component must be within 4.5 of those standard deviations."""
    dt, n = 0.05, 120_000
    su, sv, sw, lu, lv, lw = dryden_scales(H_M, "moderate")
    rec = np.concatenate([_dryden_record("moderate", s, n, dt, H_M, V_MPS) for s in SEEDS])
    t_rec = len(SEEDS) * n * dt
    for j, (s, tint) in enumerate(((su, lu / V_MPS), (sv, 0.625 * lv / V_MPS), (sw, 0.625 * lw / V_MPS))):
        rel_sd = math.sqrt(2.0 * tint / t_rec)
        var = float(np.mean(rec[:, j] ** 2))  # zero-mean process: the mean is not estimated
        assert var / s**2 == pytest.approx(1.0, abs=4.5 * rel_sd), (j, var / s**2, rel_sd)


def test_seeded_turbulence_repeats_and_seeds_differ():
    """The same seed gives the same samples (also after reset); another seed other samples."""
    a = env(turbulence__intensity="severe", turbulence__seed=7)
    b = env(turbulence__intensity="severe", turbulence__seed=7)
    c = env(turbulence__intensity="severe", turbulence__seed=8)
    run = lambda e: np.array([e.sample(0.01 * i, 0.01, 50.0, 30.0, 0.3) for i in range(300)])  # noqa: E731
    ra = run(a)
    assert np.array_equal(ra, run(b))
    assert not np.allclose(ra, run(c))
    a.reset()
    assert np.array_equal(ra, run(a))


def test_seeded_plant_run_repeats_exactly(veh):
    """A plant in moderate turbulence flown twice from the same start with the same commands in
    one process gives the same trajectory to the bit (one process: the same arithmetic)."""
    tr = trim_cruise(veh, 50.0)

    def fly():
        m = TiltwingModel(veh, 0.01, env(turbulence__intensity="moderate", turbulence__seed=3))
        x = tr.state()
        m.reset(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)
        for _ in range(200):
            m.step(tr.u)
        return m.x, m.outputs().wind_n_mps

    (x1, w1), (x2, w2) = fly(), fly()
    assert np.array_equal(x1, x2) and np.array_equal(w1, w2)
    assert np.linalg.norm(w1) > 0.0


# ---- steady wind and gust --------------------------------------------------------------------------
def test_steady_wind_direction_and_one_cosine_gust():
    """Wind from 270 deg (west) moves the air east; the gust is A/2 (1 - cos(2 pi tau / d))."""
    e = env(wind__speed_mps=10.0, wind__from_deg=270.0)
    assert e.sample(0.0, 0.0, 10.0, 0.0, 0.0) == pytest.approx([0.0, 10.0, 0.0], abs=1e-12)
    g = env(gust__amplitude_n_mps=[0.0, 0.0, -4.0], gust__start_s=2.0, gust__duration_s=1.0)
    assert g.sample(1.9, 0.01, 10.0, 0.0, 0.0) == pytest.approx([0.0, 0.0, 0.0], abs=0)
    assert g.sample(2.25, 0.01, 10.0, 0.0, 0.0) == pytest.approx([0.0, 0.0, -2.0], abs=1e-12)
    assert g.sample(2.5, 0.01, 10.0, 0.0, 0.0) == pytest.approx([0.0, 0.0, -4.0], abs=1e-12)
    assert g.sample(3.0, 0.01, 10.0, 0.0, 0.0) == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)


def test_air_data_of_the_air_relative_velocity(veh):
    """At rest, heading north, in a 10 m/s wind from the north: V_TAS = 10, alpha = beta = 0 (air
    comes head on), ground speed and v^C zero; from the east: beta = +90 deg (air from the right);
    the aerodynamic loads are those of flying through still air at the air-relative velocity."""
    tr = trim_hover(veh)
    for from_deg, beta in ((0.0, 0.0), (90.0, math.pi / 2)):
        m = TiltwingModel(veh, 0.01, env(wind__speed_mps=10.0, wind__from_deg=from_deg))
        m.reset(r_n_m=(0.0, 0.0, -100.0), u=tr.u)
        y = m.outputs()
        assert y.v_tas_mps == pytest.approx(10.0, rel=1e-12)
        assert y.alpha_rad == pytest.approx(0.0, abs=1e-12)
        assert y.beta_rad == pytest.approx(beta, abs=1e-12)
        assert y.v_gnd_mps == 0.0 and np.all(y.v_c_mps == 0.0)
        assert y.v_cas_mps == pytest.approx(10.0 * math.sqrt(MK.density(force_model(veh).prm, 100.0) / 1.225), rel=2e-3)
        # the loads in wind w equal those of still air at v^B - R_BN w, gear off the ground
        fm = force_model(veh)
        x = m.x
        w = m.wind_n_mps
        xa = x.copy()
        xa[6:9] = x[6:9] - rotation_nb_matrix(x[3:6]).T @ w
        f_w, m_w, _ = fm.loads(x, tr.u, wind_n_mps=w)
        f_a, m_a, _ = fm.loads(xa, tr.u)
        assert f_w == pytest.approx(f_a, rel=1e-12, abs=1e-9) and m_w == pytest.approx(m_a, rel=1e-12, abs=1e-9)


def test_still_air_is_bit_identical(veh):
    """An environment with every part off is no environment: the same kernel inputs, the same
    loads and trajectory to the bit as the plant without one; zero wind in the kernels changes
    nothing (air_velocity_b returns v^B itself)."""
    assert environment_from_params(ENVIRONMENT_SCHEMA.defaults()) is None
    tr = trim_cruise(veh, 40.0)
    x = tr.state()
    x[7] = -0.0  # a signed zero stays what it is
    R = MK.rotation_nb(*x[3:6])
    assert MK.air_velocity_b(x, R, np.zeros(3)) == (x[6], x[7], x[8])
    fm = force_model(veh)
    assert fm.loads(x, tr.u) == fm.loads(x, tr.u, wind_n_mps=np.zeros(3))
    a, b = TiltwingModel(veh, 0.01), TiltwingModel(veh, 0.01, Environment(ENVIRONMENT_SCHEMA.defaults()))
    assert b.environment is None
    for m in (a, b):
        m.reset(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)
        for _ in range(50):
            m.step(tr.u)
    assert np.array_equal(a.x, b.x)
    assert np.array_equal(
        K.outputs_vector(a.x, a.u_actual, *a._k, np.zeros(3)), K.outputs_vector(b.x, b.u_actual, *b._k, b.wind_n_mps)
    )


def test_gust_load_factor_in_trimmed_cruise(veh):
    """A vertical 1-cosine up-gust on the aircraft trimmed at 50 m/s (actuators held): over the
    gust's first instants (the first 3 samples with the gust on, 0.03 s) the increment of -n_z per
    m/s of gust equals the quasi-steady Delta n / w_g = rho V a S / (2 m g), a the 3D lift slope
    of the strips, S the two wings' area (hand-derived: Delta alpha = w_g / V on every strip, the
    freestream dynamic pressure on the whole wing); the first instants, because the formula has the
    aircraft still where the gust found it.

    Band 8 %: what the formula leaves out, each a few per cent at this trim (4.5 deg tilt, 130 N
    per propeller): the slipstream over the immersed fraction of each strip raises its dynamic
    pressure and changes the alpha change (u_e = u_f + eta u_slip), the drag term C_D sin(alpha)
    of the strip force, the wings' tilt turns the strip normal off z^B (+3.5 % together, measured);
    and the aircraft's own plunge, which relieves the load by g (Delta n / w_g) t / 3 (up to 1.7 %
    at 0.03 s). Over the following steps the increment per m/s must fall (the plunge relief)."""
    tr = trim_cruise(veh, 50.0)
    assert tr.ok
    x0 = tr.state()
    A, start, dur = 3.0, 0.5, 2.0

    def run(e):
        m = TiltwingModel(veh, 0.01, e)
        m.reset(r_n_m=x0[:3], euler_rad=x0[3:6], v_b_mps=x0[6:9], u=tr.u)
        out = []
        while m.t_s < start + 0.3:
            y = m.outputs()
            out.append((m.t_s, -y.wind_n_mps[2], -y.n_b[2]))
            m.step(tr.u)
        return np.array(out)

    g = run(env(gust__amplitude_n_mps=[0.0, 0.0, -A], gust__start_s=start, gust__duration_s=dur))
    ref = run(None)
    first = np.flatnonzero(g[:, 1] > 0.0)[:10]  # the first 10 samples with the gust on
    assert len(first) == 10
    dn_per_w = (g[first, 2] - ref[first, 2]) / g[first, 1]
    assert np.all(np.diff(dn_per_w) < 0.0)
    prm = force_model(veh).prm
    rho = MK.density(prm, 100.0)
    S = 2.0 * veh.values["wing.span_m"] * veh.values["wing.chord_m"]
    hand = rho * 50.0 * veh.cl_alpha_per_rad * S / (2.0 * veh.mass_kg * veh.g_mps2)
    assert dn_per_w[:3] == pytest.approx(np.full(3, hand), rel=0.08)


# ---- parameters ------------------------------------------------------------------------------------
def test_shipped_environment_file_is_still_air(params_dir):
    p = load_params_file(params_dir / "environment.yaml", ENVIRONMENT_SCHEMA)
    assert p == ENVIRONMENT_SCHEMA.defaults()


def test_bad_environment_value_names_file_key_and_range(tmp_path):
    f = tmp_path / "environment.yaml"
    f.write_text("fdm:\n  ros__parameters:\n    turbulence:\n      intensity: stormy\n")
    with pytest.raises(ParamError, match=r"environment.yaml: turbulence.intensity = 'stormy'.*'off', 'light'"):
        load_params_file(f, ENVIRONMENT_SCHEMA)
    f.write_text("fdm:\n  ros__parameters:\n    wind:\n      speed_mps: 99.0\n")
    with pytest.raises(ParamError, match=r"wind.speed_mps = 99.0 is out of range; allowed: .*\[0, 60\] m/s"):
        load_params_file(f, ENVIRONMENT_SCHEMA)


def test_hover_in_steady_wind_closed_loop(veh):
    """Closed loop in process (controller + plant) holding hover (v^C = 0, level, heading north) in
    a 6 m/s wind from the north: once settled the ground speed is near zero while the airspeed
    reads the wind speed, and alpha, beta are those of the air-relative velocity.

    Settled: from the first sample after the ground speed's largest excursion at which it is below
    0.2 m/s and stays below 0.3 m/s to the end (the controller's integrators have taken up the
    drag). There V_TAS = |v - w| lies within the ground speed (plus the small vertical speed) of
    6 m/s by the triangle inequality: a tolerance of 0.35 m/s; alpha and beta are recomputed here
    from v^B - R_BN w^N (1e-9 rad: the same formula, other arithmetic order)."""
    from tiltwing_fcs.interfaces import FilterOutput
    from tiltwing_tools.sim_chain import run_closed_loop

    tr = trim_hover(veh)
    x = tr.state()
    model = TiltwingModel(veh, 0.01, env(wind__speed_mps=6.0, wind__from_deg=0.0))
    hold = lambda t, y: FilterOutput(t_s=t)  # noqa: E731 - v^C = 0, Euler angles 0
    log = run_closed_loop(hold, 40.0, model=model, reset=dict(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u))
    vg = np.hypot(log["y.v_n_mps"][:, 0], log["y.v_n_mps"][:, 1])
    peak = int(np.argmax(vg))
    assert vg[peak] > 0.05  # the wind did push the aircraft
    after = np.flatnonzero((vg < 0.2) & (np.arange(len(vg)) > peak))
    settled = next((i for i in after if np.all(vg[i:] < 0.3)), None)
    assert settled is not None, f"ground speed never settled: last {vg[-1]:.2f} m/s, peak {vg[peak]:.2f} m/s"
    sl = slice(settled, None)
    assert np.all(np.abs(log["y.v_tas_mps"][sl] - 6.0) < 0.35)
    assert np.all(np.abs(log["y.wind_n_mps"][sl] - [-6.0, 0.0, 0.0]) < 1e-12)
    for i in range(settled, len(vg), 200):
        R = rotation_nb_matrix(log["y.euler_rad"][i])
        va = log["y.v_b_mps"][i] - R.T @ log["y.wind_n_mps"][i]
        assert log["y.alpha_rad"][i] == pytest.approx(math.atan2(va[2], va[0]), abs=1e-9)
        assert log["y.beta_rad"][i] == pytest.approx(math.asin(va[1] / np.linalg.norm(va)), abs=1e-9)


# ---- the compiled filters --------------------------------------------------------------------------
def test_compiled_scales_and_filter_step_equal_the_python_formulas():
    """The kernels' Dryden scales (low, medium and high altitude) and second-order step agree with
    dryden_scales and second_order_step of the module (1e-12 relative: the same statements, the
    compiler may fuse multiply-adds; both call the same libm)."""
    from tiltwing_fdm.environment import _kernel_params, second_order_step

    for intensity in ("light", "moderate", "severe"):
        ep = _kernel_params(intensity)
        for h in (0.0, 2.0, 50.0, 200.0, 304.8, 400.0, 609.6, 1500.0, 8000.0, 30000.0):
            assert np.allclose(K.dryden_scales(h, ep), dryden_scales(h, intensity), rtol=1e-12, atol=0.0), (
                h,
                intensity,
            )
    for x in (0.0, 1e-9, 1e-4, 0.01, 0.3, 1.0, 5.0, 50.0):
        (f11, f21, f22), (l11, l21, l22) = second_order_step(x)
        assert np.allclose(K.second_order_step(x), (f11, f21, f22, l11, l21, l22), rtol=1e-12, atol=1e-300), x


def test_compiled_environment_equals_plain_python():
    """Environment.sample (steady wind, gust and severe turbulence) with the compiled kernels and
    with their plain Python (kernels.pure_python), two environments side by side: the same
    samples to round-off (1e-12 relative, as above) over 600 steps across block ends."""
    if not K._KERNELS:
        pytest.skip("NUMBA_DISABLE_JIT=1: nothing compiled to compare")
    kw = dict(
        wind__speed_mps=5.0,
        wind__from_deg=270.0,
        gust__amplitude_n_mps=[1.0, -2.0, -3.0],
        gust__start_s=1.0,
        gust__duration_s=2.0,
        turbulence__intensity="severe",
        turbulence__seed=4,
    )
    a, b = env(**kw), env(**kw)
    for i in range(600):
        args = (0.01 * i, 0.01 if i else 0.0, 20.0 + i, 3.0 + 0.1 * i, 0.01 * i)
        wa = a.sample(*args)
        with K.pure_python():
            wb = b.sample(*args)
        assert np.allclose(wa, wb, rtol=1e-12, atol=1e-12), i


def test_plant_samples_the_air_as_environment_sample(veh):
    """The plant's air (sampled within its step's kernel) is Environment.sample at the plant's
    time, altitude, true airspeed and heading, step after step across the turbulence's noise
    blocks (Dryden.BLOCK steps each). Tolerance 1e-9 relative: the same statements compiled in
    another kernel (round-off of one evaluation; a draw out of order differs by O(1))."""
    kw = dict(wind__speed_mps=3.0, wind__from_deg=90.0, turbulence__intensity="severe", turbulence__seed=2)
    m, ref = TiltwingModel(veh, 0.01, env(**kw)), env(**kw)
    tr = trim_cruise(veh, 40.0)
    x = tr.state()
    m.reset(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)
    w = ref.sample(0.0, 0.0, -x[2], K.true_airspeed(x, np.zeros(3)), x[5])
    assert np.allclose(m.wind_n_mps, w, rtol=1e-9, atol=1e-12)
    for _ in range(2 * Dryden.BLOCK + 10):
        m.step(tr.u)
        x = m.x
        w = ref.sample(m.t_s, 0.01, -x[2], K.true_airspeed(x, w), x[5])
        assert np.allclose(m.wind_n_mps, w, rtol=1e-9, atol=1e-12), m.seq
        assert np.allclose(m.outputs().wind_n_mps, w, rtol=1e-9, atol=1e-12)
