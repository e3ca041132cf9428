"""state_cdr_to_outputs (the nodes' raw /fdm/state decoding, on the AircraftState codec of
tiltwing_common.cdr) gives exactly what rclpy's deserialisation followed by state_msg_to_outputs
gives, for any frame ids and values, and fails clearly on a short buffer."""

import numpy as np
import pytest


@pytest.mark.parametrize("frame_id", ["", "n", "ned", "abcdefg", "x" * 13])
def test_raw_state_decodes_like_the_message(frame_id):
    from rclpy.serialization import deserialize_message, serialize_message

    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.state_convert import outputs_to_state_msg, state_cdr_to_outputs, state_msg_to_outputs
    from tiltwing_msgs.msg import AircraftState

    rng = np.random.default_rng(len(frame_id))
    o = AircraftOutputs(t_s=12.345, seq=int(rng.integers(1, 2**40)))
    for name in ("r_n_m", "euler_rad", "v_b_mps", "omega_b_radps", "v_c_mps", "v_n_mps", "n_b"):
        setattr(o, name, rng.normal(size=3))
    for name in (
        "v_cas_mps",
        "v_tas_mps",
        "v_gnd_mps",
        "gamma_rad",
        "chi_rad",
        "alpha_rad",
        "beta_rad",
        "altitude_m",
        "h_hat_m",
        "power_kw",
        "energy_kwh",
    ):
        setattr(o, name, float(rng.normal()))
    o.on_ground, o.phase, o.actuators = True, 2, rng.normal(size=15)
    msg = outputs_to_state_msg(o, 12.345)
    msg.header.frame_id, msg.actuators.header.frame_id = frame_id, frame_id[::-1] + "q"
    data = serialize_message(msg)
    want = state_msg_to_outputs(deserialize_message(data, AircraftState))
    sec, nanosec, got = state_cdr_to_outputs(data)
    assert (sec, nanosec) == (12, 345_000_000)
    for key in want.__dataclass_fields__:
        assert np.array_equal(np.asarray(getattr(got, key)), np.asarray(getattr(want, key))), key
    assert got.seq == o.seq and got.on_ground and got.phase == 2


def test_truncated_state_is_a_clear_error():
    """Every cut of a serialized state fails with CdrError (nothing decoded from a short buffer)."""
    from rclpy.serialization import serialize_message

    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.cdr import CdrError
    from tiltwing_common.state_convert import outputs_to_state_msg, state_cdr_to_outputs

    data = serialize_message(outputs_to_state_msg(AircraftOutputs(t_s=1.0), 1.0))
    for cut in range(len(data)):
        with pytest.raises(CdrError, match="AircraftState"):
            state_cdr_to_outputs(data[:cut])
