"""The PFD frame (tiltwing_station.pfd_view) from serialized messages: each display quantity is
the state field it names, with the display's sign conventions (vertical speed + up = -v^N_z), and
the speed tape's marks are the command filter's phase speeds."""

import pytest
from rclpy.serialization import serialize_message
from tiltwing_station.pfd_view import PfdView, pfd_config

from tiltwing_msgs.msg import AircraftState, ForceFeedbackCue, Inceptor


def _state() -> bytes:
    m = AircraftState()
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 500_000_000
    m.seq = 1250
    m.euler_rad.x, m.euler_rad.y, m.euler_rad.z = 0.1, -0.05, 1.5
    m.v_c_mps.x = 23.0
    m.v_n_mps.z = -2.0  # NED: climbing at 2 m/s
    m.n_b.z = -1.2
    m.v_cas_mps = 22.5
    m.altitude_m = 40.0
    m.phase = AircraftState.PHASE_TRANSITION
    m.actuators.tilt_rad = [0.8, 0.7]
    return bytes(serialize_message(m))


def test_frame_names_the_state_fields():
    cue = ForceFeedbackCue(zero_point=[0.2, 0.0, 0.0], resistance=[0.5, 0.1, 0.0], base_resistance=0.25)
    stick = Inceptor(dx=0.3, dy=-0.1, dz=0.0, dh=1.0, hand_on=True)
    f = PfdView().frame(_state(), bytes(serialize_message(cue)), bytes(serialize_message(stick)), 99)
    assert f["t_s"] == pytest.approx(12.5) and f["seq"] == 1250 and f["wall_ns"] == 99
    assert (f["phi_rad"], f["theta_rad"], f["psi_rad"]) == (0.1, -0.05, 1.5)
    assert f["v_cx_mps"] == 23.0 and f["h_m"] == 40.0 and f["v_cas_mps"] == 22.5
    assert f["vs_mps"] == 2.0  # climbing: + up on the display
    assert f["n_z_g"] == -1.2 and f["phase_name"] == "TRANSITION" and f["tilt_rad"] == [0.8, 0.7]
    assert f["cue"] == {"zero_point": [0.2, 0.0, 0.0], "resistance": [0.5, 0.1, 0.0], "base_resistance": 0.25}
    assert f["stick"] == {"dx": 0.3, "dy": -0.1, "dz": 0.0, "dh": 1.0, "hand_on": True}


def test_frame_before_the_stick_and_cue_exist():
    f = PfdView().frame(_state(), None, None, 0)
    assert f["stick"] is None and f["cue"] is None


def test_speed_marks_are_the_command_filters_phase_speeds(params_dir):
    import yaml

    phase = yaml.safe_load((params_dir / "command_filter.yaml").read_text())["command_filter"]["ros__parameters"][
        "phase"
    ]
    cfg = pfd_config(params_dir / "command_filter.yaml", ws_port=1)
    assert cfg["speeds"] == {k: phase[k] for k in ("v_min_mps", "v_ht_mps", "v_tc_mps", "v_max_mps")}
    assert (
        cfg["speeds"]["v_min_mps"]
        < 0
        < cfg["speeds"]["v_ht_mps"]
        < cfg["speeds"]["v_tc_mps"]
        < cfg["speeds"]["v_max_mps"]
    )
