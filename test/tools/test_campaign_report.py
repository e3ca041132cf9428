"""The campaign report (tiltwing campaign-report) on a hand-made table whose answers are known:
counts inside the envelope and complete, the worst margin and its run, mission time and energy
statistics, and the inputs that separate failing from ok runs, best separator first."""

import csv
import json
import math

import pytest

from tiltwing_tools.campaign_report import factor_separation, main, report, sensitivity, separation, spearman, stats
from tiltwing_tools.campaign_run import RESULT_COLUMNS

COLS = ["run_id", "seed", "in.plant.aero.cd0", "in.plant.mass_kg", *RESULT_COLUMNS, "energy_kwh"]
# mass separates exactly (every failing run heavier than every ok run: A = 1); cd0 not at all
# (A = 4.5 / 9 = 0.5, counted by hand: 2 + 1 + 1.5 pairs)
ROWS = [
    # run, mass, cd0, status, violations, theta margin, sink margin, missing, mission time, energy
    ("r0", 0.85, 1.00, "ok", 0, 5.0, 1.0, "", 230.0, 5.0),
    ("r1", 0.95, 1.10, "ok", 0, 4.0, 1.2, "", 232.0, 5.2),
    ("r2", 1.05, 0.90, "ok", 0, 3.0, 0.8, "", 234.0, 5.4),
    ("r3", 1.15, 1.05, "envelope", 1, -2.5, 0.6, "", 236.0, 5.6),
    ("r4", 1.19, 0.95, "incomplete", 0, 1.0, 0.4, "land", "", 6.0),
    ("r5", 1.25, 1.00, "error", "", "", "", "", "", ""),
]


def _row(run, mass, cd0, status, viol, theta, sink, missing, t_mission, energy):
    r = {c: "" for c in COLS}
    flown = status != "error"
    r.update(
        {
            "run_id": run,
            "seed": 1,
            "in.plant.mass_kg": mass,
            "in.plant.aero.cd0": cd0,
            "status": status,
            "violations": viol,
            "margin_phi_deg": 10.0 if flown else "",
            "margin_theta_deg": theta,
            "margin_v_max_mps": 3.0 if flown else "",
            "margin_v_min_mps": 2.0 if flown else "",
            "margin_sink_mps": sink,
            "segments_missing": missing,
            "mission_time_s": t_mission,
            "energy_kwh": energy,
            "first_violation": "max abs theta 32.5 deg > 30 deg at t 120.00 s" if viol else "",
            "error": "ParamError: mass_kg out of range" if status == "error" else "",
            "wall_s": 16.0,
        }
    )
    return {k: str(v) for k, v in r.items()}  # as csv.DictReader gives them


@pytest.fixture
def rows():
    return [_row(*r) for r in ROWS]


def test_separation_is_the_share_of_pairs_ordered_ties_half():
    assert separation([3.0, 4.0], [1.0, 2.0]) == 1.0
    assert separation([1.0], [2.0]) == 0.0
    assert separation([1.05, 0.95, 1.0], [1.0, 1.1, 0.9]) == pytest.approx(4.5 / 9, abs=1e-15)  # by hand


def test_failing_inputs_sorted_by_separation(rows):
    sep = factor_separation(rows)
    assert [d["factor"] for d in sep] == ["plant.mass_kg", "plant.aero.cd0"]
    mass = sep[0]
    assert mass["A"] == 1.0
    assert (mass["fail_min"], mass["fail_max"], mass["ok_min"], mass["ok_max"]) == (1.15, 1.25, 0.85, 1.05)
    assert sep[1]["A"] == pytest.approx(0.5, abs=1e-15)  # 4.5 / 9 pairs, exact in binary


def test_rank_correlation_of_known_series(rows):
    assert spearman([1, 2, 3, 4], [10, 20, 25, 100]) == pytest.approx(1.0, abs=1e-12)  # monotone
    assert spearman([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0, abs=1e-12)
    # ties: ranks (1.5, 1.5, 3) against (1, 2, 3): covariance 1/2, variances 1/2 and 2/3, so by
    # hand rho = 0.5 / sqrt(1/3) = sqrt(3) / 2
    assert spearman([5, 5, 7], [1, 2, 3]) == pytest.approx(math.sqrt(3.0) / 2.0, rel=1e-12)
    assert math.isnan(spearman([1, 1, 1], [1, 2, 3]))
    # the table's theta margin falls as the mass rises (5, 4, 3, -2.5, 1 over masses in order
    # 0.85..1.19): ranks (5, 4, 3, 1, 2) against (1..5), 1 - 6 * 38 / (5 * 24) = -0.9 by hand
    top = sensitivity(rows)["margin_theta_deg"]
    assert top[0][0] == "plant.mass_kg" and top[0][1] == pytest.approx(-0.9, abs=1e-12)


def test_stats_of_known_values():
    s = stats([230.0, 232.0, 234.0, 236.0])
    assert (s["n"], s["mean"], s["min"], s["median"], s["max"]) == (4, 233.0, 230.0, 233.0, 236.0)
    assert s["sd"] == pytest.approx(2.581988897, rel=1e-9)  # sqrt(20 / 3), sample sd


def test_report_counts_worst_margin_time_energy_and_failures(rows):
    text = report(rows, {"name": "t", "source": "spec.yaml", "digest": "abc"}, "tiltwing campaign spec.yaml")
    # 6 runs, 5 flown; inside the envelope r0 r1 r2 r4; every segment r0-r3; ok r0-r2
    assert "| 6 | 5 | 4 (67 %) | 4 (67 %) | 3 (50 %) |" in text
    assert "By status: envelope 1, error 1, incomplete 1, ok 3." in text
    assert "| max abs theta | deg | -2.500 |" in text and "max abs theta -2.500 deg, r3 (envelope)" in text
    assert "plant.mass_kg 1.150" in text  # the worst run's inputs
    # completed runs r0-r3: time mean 233 s, energy mean 5.3 kWh (r4's energy is not a mission's)
    assert "| mission time (s) | 4 | 233.0 | 2.6 | 230.0 | 233.0 | 236.0 |" in text
    assert "| mission energy (kWh) | 4 | 5.300 |" in text
    assert "3 of 6 runs failed." in text and "| r5 | error | ParamError: mass_kg out of range |" in text
    assert "| r4 | incomplete |  | land |" in text
    sep_lines = [ln for ln in text.splitlines() if ln.startswith("| `plant.")]
    assert sep_lines[-2].startswith("| `plant.mass_kg` | 1.15 / 1.197 / 1.25 | 0.85 / 0.95 / 1.05 | 1.00 |")
    assert sep_lines[-1].startswith("| `plant.aero.cd0` |") and sep_lines[-1].endswith("| 0.50 |")
    assert "No turbulence input" in text
    assert "```\ntiltwing campaign spec.yaml\n```" in text


def test_no_energy_column_and_turbulence_inputs_are_said(rows):
    for r in rows:
        del r["energy_kwh"]
        r["in.param.environment.turbulence.seed"] = "3"
    text = report(rows)
    assert "No energy in the table" in text
    assert "Turbulence was varied: `param.environment.turbulence.seed`." in text


def test_command_line_reads_a_campaign_folder(tmp_path, rows, capsys):
    with open(tmp_path / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLS)
        w.writeheader()
        w.writerows(rows)
    (tmp_path / "spec.json").write_text(json.dumps({"name": "t", "source": "s.yaml", "digest": "d"}))
    out = tmp_path / "report.md"
    assert main([str(tmp_path), "-o", str(out)]) == 0
    assert out.read_text().startswith("Campaign `t` (spec `s.yaml`, digest d)")
    assert main([str(tmp_path / "nothing")]) == 2
    assert "no such file" in capsys.readouterr().err
