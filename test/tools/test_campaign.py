"""Clearance campaigns (tiltwing campaign): spec checks, cases fixed by their seeds, a failing run
kept with its inputs and its error, mismatch factors reaching the plant only, the same rows from
one worker, two local workers and a Dask LocalCluster, and an interrupted campaign resumed
without flying a finished run again."""

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tiltwing_tools.campaign import read_rows, run_campaign
from tiltwing_tools.campaign_run import chain_params, run_case
from tiltwing_tools.campaign_spec import SpecError, cases, load_spec

ROOT = Path(__file__).resolve().parents[2]
SHORT = ROOT / "test" / "graph" / "short_mission.yaml"
# short runs: 8 s of the short mission (lift-off and climb); each flies in about a second
SPEC = f"""name: t
seed: 11
pilot: mission
mission: {SHORT}
t_max_s: 8
random:
  n: {{n}}
  factors:
    plant.mass_kg: {{{{uniform: [0.9, 1.1]}}}}
    param.command_filter.altitude.k_h: {{{{uniform: [0.3, 0.7]}}}}
"""
# the same code on the same machine flies a case identically wherever it runs: each run builds
# its own chain (no solver history crosses runs); 1e-6 is the rounding of the written margins
SAME = 1e-6


def _spec(tmp_path, n=3, text=None):
    p = tmp_path / f"spec{n}.yaml"
    p.write_text(text or SPEC.format(n=n))
    return load_spec(p)


@pytest.mark.parametrize(
    "text, message",
    [
        ("seed: 1\n", "'name' is missing"),
        ("name: a\nseed: -1\n", "seed = -1"),
        ("name: a\nseed: 1\nwind: 3\n", "unknown key 'wind'"),
        ("name: a\nseed: 1\ngrid:\n  plant: [1]\n", "unknown factor 'plant'"),
        ("name: a\nseed: 1\ngrid:\n  param.nofile.k: [1]\n", "param.<file>.<key>"),
        (
            "name: a\nseed: 1\nrandom:\n  n: 2\n  factors:\n    plant.mass_kg: {gauss: [1, 2]}\n",
            "plant.mass_kg must be one of",
        ),
        ("name: a\nseed: 1\npilot: autopilot\n", "pilot = 'autopilot'"),
        (
            "name: a\nseed: 1\nrandom:\n  n: 2\n  factors:\n    param.controller.k: {integer: [0.5, 3]}\n",
            "integer needs two whole numbers",
        ),
    ],
)
def test_a_spec_that_cannot_run_is_refused_naming_file_and_key(tmp_path, text, message):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(SpecError, match=message) as err:
        load_spec(p)
    assert "bad.yaml" in str(err.value)


def test_cases_are_fixed_by_their_seeds(tmp_path):
    """Two loads draw the same cases; more random draws leave the first ones as they were; grid
    points combine in order, n draws each."""
    a, b, more = cases(_spec(tmp_path)), cases(_spec(tmp_path)), cases(_spec(tmp_path, n=5))
    assert a == b and more[:3] == a and len({c["seed"] for c in more}) == 5
    for c in a:
        assert 0.9 <= c["inputs"]["plant.mass_kg"] <= 1.1
    g = cases(
        _spec(
            tmp_path,
            text="name: g\nseed: 1\ngrid:\n  release.at_v_c_x_mps: [10, 20]\n"
            "  release.direction: [accelerating, decelerating]\n",
        )
    )
    assert [(c["inputs"]["release.at_v_c_x_mps"], c["inputs"]["release.direction"]) for c in g] == [
        (10, "accelerating"),
        (10, "decelerating"),
        (20, "accelerating"),
        (20, "decelerating"),
    ]


def test_integer_factor_draws_whole_numbers_both_ends_included(tmp_path):
    """{integer: [0, 3]}: a seed of the run's own; 60 draws of 4 values see both ends (the chance
    that one of them is missing is 2 (3/4)^60 < 1e-7)."""
    spec = _spec(tmp_path, text="name: i\nseed: 3\nrandom:\n  n: 60\n  factors:\n    sticks.seed: {integer: [0, 3]}\n")
    drawn = [c["inputs"]["sticks.seed"] for c in cases(spec)]
    assert all(isinstance(v, int) and 0 <= v <= 3 for v in drawn)
    assert {0, 3} <= set(drawn)


def test_robustness_spec_reaches_the_plant_only_at_its_extreme_factors():
    """campaigns/robustness.yaml: at least 200 runs of the paper mission; every plant.* factor
    at 0.8 and at 1.2 is inside the vehicle schema and changes the plant, never the onboard model."""
    spec = load_spec(ROOT / "campaigns" / "robustness.yaml")
    all_cases = cases(spec)
    assert len(all_cases) >= 200 and spec.pilot == "mission"
    factors = [k for k in spec.random if k.startswith("plant.")]
    assert {"plant.mass_kg", "plant.inertia.jxx_kgm2", "plant.aero.cl_alpha_2d_per_rad"} <= set(factors)
    for key in factors:
        assert spec.random[key] == ("uniform", [0.8, 1.2])
    base, base_plant = chain_params({}, None)
    for f in (0.8, 1.2):
        P, plant = chain_params({k: f for k in factors}, None)
        assert P.onboard.vehicle.values == base.onboard.vehicle.values
        for key in factors:
            k = key[len("plant.") :]
            assert plant.values[k] == pytest.approx(f * base_plant.values[k], rel=1e-12), key


def test_mismatch_factor_reaches_the_plant_and_not_the_controller():
    """plant.mass_kg x1.1: the flown aircraft is 10 % heavier, the controller's onboard model is
    not; param.aircraft.* changes both (a changed design)."""
    P, plant = chain_params({"plant.mass_kg": 1.1, "plant.inertia.jyy_kgm2": 0.8}, None)
    base, _ = chain_params({}, None)
    assert plant.values["mass_kg"] == pytest.approx(1.1 * base.vehicle.values["mass_kg"], rel=1e-12)
    assert plant.values["inertia.jyy_kgm2"] == pytest.approx(0.8 * base.vehicle.values["inertia.jyy_kgm2"], rel=1e-12)
    assert P.onboard.mass_kg == base.onboard.mass_kg == base.vehicle.values["mass_kg"]
    P2, plant2 = chain_params({"param.aircraft.mass_kg": 800.0}, None)
    assert P2.onboard.mass_kg == plant2.values["mass_kg"] == 800.0


def test_sensor_keys_reach_the_chain_sensors_and_are_checked():
    from tiltwing_common.params import ParamError

    P, _ = chain_params({"param.sensors.enabled": True, "param.sensors.seed": 5}, None)
    assert P.sensors["sensors.enabled"] is True and P.sensors["sensors.seed"] == 5
    assert chain_params({}, None)[0].sensors["sensors.enabled"] is False  # off as shipped
    with pytest.raises(ParamError, match=r"param\.sensors\.velocity\.delay_s.*\[0, 1\] s"):
        chain_params({"param.sensors.velocity.delay_s": 3.0}, None)


def test_environment_keys_reach_the_plant(tmp_path):
    """param.environment.* sets the plant's air (the chain builds its Environment from it); the
    controller's parameters do not change; an out-of-range value fails naming the key."""
    from tiltwing_common.params import ParamError
    from tiltwing_tools.sim_chain import build_chain

    P, _ = chain_params({"param.environment.turbulence.seed": 12, "param.environment.wind.speed_mps": 4.0}, None)
    base, _ = chain_params({}, None)
    assert P.environment["turbulence.seed"] == 12 and P.environment["wind.speed_mps"] == 4.0
    assert base.environment["wind.speed_mps"] == 0.0 and P.controller == base.controller
    _, _, model = build_chain(None, P)
    assert model.wind_n_mps == pytest.approx([-4.0, 0.0, 0.0], abs=1e-12)  # from the north (0 deg)
    assert build_chain(None, base)[2].environment is None
    with pytest.raises(ParamError, match="wind.speed_mps"):
        chain_params({"param.environment.wind.speed_mps": 100.0}, None)
    spec = _spec(tmp_path, text="name: a\nseed: 1\ngrid:\n  param.environment.turbulence.seed: [1, 2]\n")
    assert [c["inputs"]["param.environment.turbulence.seed"] for c in cases(spec)] == [1, 2]


def test_a_failing_run_keeps_its_inputs_and_its_error(tmp_path):
    spec = _spec(tmp_path)
    case = {"run_id": "r9", "seed": 5, "inputs": {"plant.mass_kg": 50.0}}  # 37 t: outside the schema
    row = run_case(spec, case)
    assert row["status"] == "error" and row["in.plant.mass_kg"] == 50.0
    assert "mass_kg" in row["error"] and "out of range" in row["error"]
    row = run_case(spec, {"run_id": "r8", "seed": 5, "inputs": {"param.controller.no_such_gain": 1.0}})
    assert row["status"] == "error" and "no_such_gain" in row["error"]


def _comparable(rows):
    return {r["run_id"]: {k: v for k, v in r.items() if k != "wall_s"} for r in rows}


def _assert_same(a, b):
    assert a.keys() == b.keys()
    for rid in a:
        for k, v in a[rid].items():
            if k.startswith("margin_") or k in ("t_end_s", "energy_kwh"):
                assert abs(float(v) - float(b[rid][k])) <= SAME, (rid, k, v, b[rid][k])
            else:
                assert v == b[rid][k], (rid, k, v, b[rid][k])


def test_one_worker_two_workers_and_a_dask_cluster_give_the_same_rows(tmp_path):
    """The same rows on every engine; the cluster's workers started with the campaign preload, as
    docs/campaigns.md starts them: warmed up (the run module imported) and the profiler off."""
    from distributed import Client, LocalCluster

    from tiltwing_tools.campaign_preload import PROFILER_CALLBACKS

    def worker_state(dask_worker):  # nested: sent by value, the workers cannot import this module
        """The worker's periodic callbacks, and whether the campaign's run module was imported
        before any task came."""
        import sys

        return sorted(dask_worker.periodic_callbacks), "tiltwing_tools.campaign_run" in sys.modules

    spec = _spec(tmp_path)
    one = run_campaign(spec, tmp_path / "one", workers=1, progress=lambda s: None)
    two = run_campaign(spec, tmp_path / "two", workers=2, progress=lambda s: None)
    assert len(one) == 3 and all(r["status"] in ("ok", "incomplete") for r in one), one
    _assert_same(_comparable(one), _comparable(two))
    # loopback only, no dashboard: the cluster's traffic stays on this machine
    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        preload=["tiltwing_tools.campaign_preload"],
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        with Client(cluster) as client:
            states = client.run(worker_state)
        assert len(states) == 2
        for callbacks, warmed in states.values():
            assert warmed and not set(PROFILER_CALLBACKS) & set(callbacks), (callbacks, warmed)
        dask_rows = run_campaign(spec, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=lambda s: None)
    _assert_same(_comparable(one), _comparable(dask_rows))


def test_an_interrupted_campaign_resumes_without_flying_a_finished_run_again(tmp_path):
    """Ctrl-C after two of six runs: the run in flight finishes and writes its row, no more start
    (exit status 130); the same command again flies only the rest, and refuses a changed spec."""
    spec_path = tmp_path / "spec.yaml"
    spec_path.write_text(SPEC.format(n=6))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tiltwing_tools.cli", "campaign", str(spec_path), "--out", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    end = time.monotonic() + 300
    while time.monotonic() < end and len(read_rows(out / "results.csv")) < 2:
        assert proc.poll() is None, proc.stdout.read().decode()
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGINT)
    assert proc.wait(timeout=120) == 130, proc.stdout.read().decode()
    first = read_rows(out / "results.csv")
    assert 2 <= len(first) < 6  # stopped early: runs were left to fly
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode in (0, 1), done.stdout + done.stderr
    assert f"{len(first)} already in" in done.stdout
    rows = read_rows(out / "results.csv")
    assert sorted(r["run_id"] for r in rows) == [f"r{i:05d}" for i in range(6)]
    assert rows[: len(first)] == first  # the finished rows are left as they were
    with open(out / "results.csv", newline="") as f:
        assert len(list(csv.reader(f))) == 7  # header + 6 rows, none twice
    assert (out / "summary.png").stat().st_size > 5000
    spec_path.write_text(SPEC.format(n=6).replace("seed: 11", "seed: 12"))
    refused = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert refused.returncode == 2 and "another spec" in refused.stderr


def test_a_stop_request_keeps_the_row_of_every_run_in_flight(tmp_path):
    """Two pool workers hold four runs in flight (two running, one queued each). A stop requested
    when the first row arrives: nothing more is submitted, the three others finish and all four
    rows are written, then KeyboardInterrupt; the resumed campaign flies only the other four."""
    from tiltwing_tools.campaign import StopRequest

    spec = _spec(tmp_path, n=8)
    stop = StopRequest()

    def progress(line):
        if "/8 " in line:
            stop.requested = True

    with pytest.raises(KeyboardInterrupt):
        run_campaign(spec, tmp_path / "out", workers=2, progress=progress, stop=stop)
    first = read_rows(tmp_path / "out" / "results.csv")
    assert sorted(r["run_id"] for r in first) == [f"r{i:05d}" for i in range(4)]
    rest = run_campaign(spec, tmp_path / "out", workers=2, progress=lambda s: None)
    assert sorted(r["run_id"] for r in rest) == [f"r{i:05d}" for i in range(8)]


def test_summary_gives_the_energy_of_the_runs_flown():
    """min, median and max of energy_kwh over the runs that flew (an error row has none)."""
    from tiltwing_tools.campaign import summary_lines

    base = {m: "1.0" for m in ("margin_phi_deg", "margin_theta_deg", "margin_v_max_mps")}
    base.update(margin_v_min_mps="1.0", margin_sink_mps="1.0", error="")
    rows = [
        {**base, "run_id": "a", "status": "ok", "energy_kwh": "9.5"},
        {**base, "run_id": "b", "status": "envelope", "energy_kwh": "11.0"},
        {**base, "run_id": "c", "status": "ok", "energy_kwh": "10.25"},
        {**base, "run_id": "d", "status": "error", "energy_kwh": "", "error": "x"},
    ]
    assert "energy_kwh over 3 runs: min 9.500, median 10.250, max 11.000 kWh" in summary_lines(rows)
