"""Mission summary and plot inputs: figures worked out by hand from a synthetic flight, the
commanded heading's turn integral, the pilot-log parser, and the plot command on a real bag."""

import math
import subprocess
import sys

import numpy as np
import pytest

from tiltwing_eval.mission_series import commanded_heading, summarize
from tiltwing_tools.mission import segments_from_log


def synthetic_flight():
    """0..10 s at 10 Hz: on the ground until 2 s, airborne 2..8 s (hover 2..4, transition 4..6,
    cruise 6..8), touching down at 8.0 s with 0.5 m/s sink and 0.2 m/s ground speed; lateral
    load factor 0.3 g on the ground, -0.04 g once in the air (5.2 s); after the touchdown it
    creeps 0.05 m north per sample (0.95 m by 9.9 s) and once rolls at 0.5 m/s (8.5 s)."""
    t = np.round(np.arange(0.0, 10.0, 0.1), 6)
    on = ((t < 2.0) | (t >= 8.0)).astype(float)
    phase = np.where((t >= 4.0) & (t < 6.0), 1.0, np.where((t >= 6.0) & (t < 8.0), 2.0, 0.0))
    h = np.where(on > 0, 0.0, 5.0)
    phi = np.where((t > 5.0) & (t < 5.5), math.radians(-20.0), 0.0)
    psi = np.linspace(0.0, math.radians(350.0), t.size)  # crosses +-180 deg via unwrap
    psi = (psi + math.pi) % (2 * math.pi) - math.pi
    v_n_z = np.where(np.isclose(t, 7.9), 0.5, 0.0)
    v_gnd = np.where(np.isclose(t, 7.9), 0.2, np.where(np.isclose(t, 8.5), 0.5, 0.0))
    x_n = np.where(t >= 8.0, np.round((t - 8.0) / 0.1) * 0.05, 0.0) + 100.0
    z = np.zeros_like(t)
    return {
        "state.t_s": t,
        "state.on_ground": on,
        "state.phase": phase,
        "state.h": h,
        "state.h_hat": h,
        "state.phi": phi,
        "state.theta": z,
        "state.psi": psi,
        "state.n_z": -1.0 + z,
        "state.beta": z,
        "state.n_y": np.where(t < 2.0, 0.3, np.where(np.isclose(t, 5.2), -0.04, 0.0)),
        "state.v_c_x": 30.0 + z,
        "state.v_n_z": v_n_z,
        "state.v_gnd": v_gnd,
        "state.x_n": x_n,
        "state.y_n": z,
    }


def test_summary_figures_match_the_hand_values():
    s = summarize(synthetic_flight(), [("climb", True, 3.0)])
    assert s.duration_s == pytest.approx(9.9)
    assert s.phase_time_s == pytest.approx({"hover": 5.9, "transition": 2.0, "cruise": 2.0})
    assert math.degrees(s.max_abs_phi_rad) == pytest.approx(20.0)
    assert math.degrees(s.heading_change_rad) == pytest.approx(350.0)
    assert s.liftoff_t_s == pytest.approx(2.0) and s.touchdown_t_s == pytest.approx(8.0)
    assert s.touchdown_v_down_mps == pytest.approx(0.5) and s.touchdown_v_gnd_mps == pytest.approx(0.2)
    assert s.max_abs_n_y_air == pytest.approx(0.04)  # the 0.3 g on the ground does not count
    assert s.ground_after_touchdown_s == pytest.approx(1.9)  # 8.0 .. 9.9 s
    assert s.ground_max_v_gnd_mps == pytest.approx(0.5) and s.ground_drift_m == pytest.approx(0.95)
    text = "\n".join(s.lines())
    assert "touchdown sink rate       0.50 m/s" in text and "segment climb" in text
    assert "on ground after it         1.9 s: max ground speed 0.50 m/s, drift 0.95 m" in text


def test_energy_per_segment_is_read_from_the_energy_series():
    """Power 100 kW on the ground up to 2 s, 200 kW after, so the energy series is its integral:
    E(t) = 100 t / 3600 kWh to 2 s, then 200/3600 (t - 2) kWh more. Segments ending at 3.0 s and
    8.05 s (between samples: read linearly) and one not reached: 0.1111 kWh (0..3 s: 2 s at 100 kW
    and 1 s at 200 kW), 0.28056 kWh (3..8.05 s at 200 kW); the total over the series to 9.9 s is
    0.49444 kWh. Tolerance 1e-12 kWh: the series is exact at the samples and linear between."""
    f = synthetic_flight()
    t = f["state.t_s"]
    f["state.power_kw"] = np.where(t < 2.0, 100.0, 200.0)
    f["state.energy_kwh"] = np.where(t < 2.0, 100.0 * t, 200.0 + 200.0 * (t - 2.0)) / 3600.0
    s = summarize(f, [("climb", True, 3.0), ("cruise", True, 8.05), ("land", False, None)])
    assert s.segment_energy_kwh[0] == pytest.approx(400.0 / 3600.0, abs=1e-12)
    assert s.segment_energy_kwh[1] == pytest.approx(200.0 * 5.05 / 3600.0, abs=1e-12)
    assert s.segment_energy_kwh[2] is None
    assert s.energy_kwh == pytest.approx((200.0 + 200.0 * 7.9) / 3600.0, abs=1e-12)
    text = "\n".join(s.lines())
    assert "energy used              0.494 kWh (max power 200.0 kW)" in text
    assert "reached at     3.0 s,   0.111 kWh" in text and "land" in text and "NOT reached" in text


def test_no_touchdown_is_said():
    f = synthetic_flight()
    f["state.on_ground"][f["state.t_s"] >= 8.0] = 0.0
    s = summarize(f)
    assert s.touchdown_t_s is None and "not reached" in "\n".join(s.lines())


def test_commanded_heading_adds_the_turn_rate_integral():
    t = np.linspace(0.0, 10.0, 1001)
    rate = np.where(t < 5.0, math.radians(18.0), 0.0)  # 18 deg/s for 5 s = 90 deg
    psi = commanded_heading(t, np.full_like(t, math.radians(10.0)), rate)
    assert math.degrees(psi[-1]) == pytest.approx(100.0, abs=0.2)
    assert math.degrees(psi[0]) == pytest.approx(10.0)


def test_commanded_heading_restarts_the_integral_where_the_filter_was_reset():
    """A turn of 90 deg (18 deg/s for 5 s), then at 8 s the filter re-initialised to the measured
    heading 100 deg (which holds the turn): the commanded heading stays 100 deg, not 190."""
    t = np.linspace(0.0, 10.0, 1001)
    rate = np.where(t < 5.0, math.radians(18.0), 0.0)
    psi_d = np.where(t < 8.0, math.radians(10.0), math.radians(100.0))
    psi = commanded_heading(t, psi_d, rate)
    assert math.degrees(psi[-1]) == pytest.approx(100.0, abs=0.2)
    assert math.degrees(psi[700]) == pytest.approx(100.0, abs=0.2)


def test_segments_from_the_pilot_log(tmp_path):
    log = tmp_path / "scripted_pilot.log"
    log.write_text(
        "[INFO] [1.0] [scripted_pilot]: segment 1 'ground' started at t=0.02 s (1 of 3)\n"
        "[INFO] [2.0] [scripted_pilot]: segment 1 'ground' reached at t=3.02 s\n"
        "[INFO] [2.0] [scripted_pilot]: segment 2 'climb' started at t=3.02 s (2 of 3)\n"
        "[WARN] [9.0] [scripted_pilot]: segment 2 'climb' timed out at t=63.02 s after 60 s: x\n"
        "[INFO] [9.0] [scripted_pilot]: segment 3 'land' started at t=63.02 s (3 of 3)\n"
    )
    assert segments_from_log(log) == [("ground", True, 3.02), ("climb", False, 63.02), ("land", False, None)]
    assert segments_from_log(tmp_path / "missing.log") == []


def test_plot_command_rejects_a_broken_bag_in_one_line(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"\x00" * 40)
    res = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "plot", str(bad)], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 2 and "error:" in res.stderr and "Traceback" not in res.stderr
