"""The serialized conversions of the lockstep chain (``*_cdr``) against the message-object ones.

Each node on the chain publishes bytes built by a ``*_cdr`` function and takes bytes decoded by
one. Both must carry exactly what the object path carries: rclpy deserializes the bytes to the
message the object converter builds, and a decoder returns what the object converter returns
from rclpy's own serialization (random values, nonzero stamps, non-empty frame ids on input).
"""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from tiltwing_common.cdr import CdrError
from tiltwing_msgs.msg import (
    ActuatorCommand,
    AircraftState,
    ControllerStatus,
    FcsCommand,
    ForceFeedbackCue,
    Inceptor,
    PilotHand,
)

SEC, NSEC = 73, 250_000_000


def _rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def _time():
    from builtin_interfaces.msg import Time

    return Time(sec=SEC, nanosec=NSEC)


@pytest.mark.parametrize("seed", range(5))
def test_state_bytes_are_the_state_message(seed):
    from tiltwing_common.aircraft_state import AircraftOutputs
    from tiltwing_common.state_convert import outputs_to_state_cdr, outputs_to_state_msg

    rng = _rng(seed)
    o = AircraftOutputs(t_s=SEC + NSEC * 1e-9, seq=int(rng.integers(0, 2**62)))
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
    o.on_ground, o.phase, o.actuators = bool(seed % 2), seed % 3, rng.normal(size=15)
    got = deserialize_message(outputs_to_state_cdr(o, SEC, NSEC), AircraftState)
    assert got == outputs_to_state_msg(o, _time())


def test_clock_bytes():
    from rosgraph_msgs.msg import Clock

    from tiltwing_common.state_convert import clock_cdr, stamp_parts

    assert stamp_parts(SEC + NSEC * 1e-9) == (SEC, NSEC)
    assert deserialize_message(clock_cdr(SEC, NSEC), Clock) == Clock(clock=_time())


@pytest.mark.parametrize("seed", range(5))
def test_actuator_command_both_ways(seed):
    from tiltwing_common.state_convert import actuator_cdr_to_u, actuator_msg_to_u, u_to_actuator_cdr, u_to_actuator_msg

    u, seq = _rng(seed).normal(size=15), 10**seed
    data = u_to_actuator_cdr(u, SEC, NSEC, seq)
    assert deserialize_message(data, ActuatorCommand) == u_to_actuator_msg(u, _time(), seq)
    msg = u_to_actuator_msg(u, _time(), seq)
    msg.header.frame_id = "x" * seed  # shifts the alignment of everything after it
    sec, nsec, got, got_seq = actuator_cdr_to_u(serialize_message(msg))
    assert (sec, nsec, got_seq) == (SEC, NSEC, seq)
    assert np.array_equal(got, actuator_msg_to_u(msg))
    with pytest.raises(ValueError, match="15 entries"):
        u_to_actuator_cdr(u[:14], SEC, NSEC, seq)
    with pytest.raises(CdrError):
        actuator_cdr_to_u(data[:40])


def _filter_output(seed: int):
    from tiltwing_fcs.interfaces import FilterOutput

    rng = _rng(seed)
    return FilterOutput(
        t_s=SEC + NSEC * 1e-9,
        v_c_d_mps=rng.normal(size=3),
        v_c_dot_d_mps2=rng.normal(size=3),
        euler_d_rad=rng.normal(size=3),
        euler_dot_d_radps=rng.normal(size=3),
        channel_mode=[int(v) for v in rng.integers(0, 4, size=6)],
        h_com_m=float(rng.normal()),
        h_dot_com_mps=float(rng.normal()),
        psi_dot_c_radps=float(rng.normal()),
        phase=seed % 3,
        hat_funnel_eta=float(rng.uniform()),
        stick_conditioned=rng.uniform(-1, 1, size=4),
        stick_released=bool(seed % 2),
    )


@pytest.mark.parametrize("seed", range(5))
def test_fcs_command_both_ways(seed):
    from tiltwing_fcs.command_filter.convert import (
        filter_output_from_cdr,
        filter_output_to_cdr,
        filter_output_to_msg,
        msg_to_filter_output,
    )

    out = _filter_output(seed)
    want = filter_output_to_msg(out)
    want.header.stamp = _time()
    assert deserialize_message(filter_output_to_cdr(out, SEC, NSEC), FcsCommand) == want
    want.header.frame_id = "ab" * seed
    sec, nsec, got = filter_output_from_cdr(serialize_message(want))
    ref = msg_to_filter_output(want)
    assert (sec, nsec) == (SEC, NSEC)
    for key in ref.__dataclass_fields__:
        assert np.array_equal(np.asarray(getattr(got, key)), np.asarray(getattr(ref, key))), key


@pytest.mark.parametrize("seed", range(4))
def test_controller_status_bytes(seed):
    from tiltwing_fcs.controller import ControllerStatusData
    from tiltwing_fcs.controller_convert import status_to_cdr, status_to_msg

    rng = _rng(seed)
    st = ControllerStatusData(
        state_seq=seed * 1000,
        nu_desired=rng.normal(size=5),
        nu_achieved=rng.normal(size=5),
        residual_norm=float(rng.uniform()),
        solver_status=seed % 3,
        solver_status_text="solved"[: seed * 2],
        iterations=seed * 7,
        solve_time_s=float(rng.uniform()),
        hedge=rng.normal(size=6),
        tilt_desired_rad=float(rng.normal()),
        pitch_support_rad=float(rng.normal()),
        saturated=[f"thrust_{i}" for i in range(seed)],
    )
    got = deserialize_message(status_to_cdr(st, SEC, NSEC), ControllerStatus)
    assert got == status_to_msg(st, _time())


@pytest.mark.parametrize("seed", range(4))
def test_stick_messages_both_ways(seed):
    from force_feedback.hand import HandInput
    from force_feedback.messages import (
        cue_cdr,
        cue_msg,
        forward_accel_from_cdr,
        hand_from_cdr,
        hand_from_msg,
        inceptor_cdr,
        inceptor_msg,
    )
    from pilot_interface.messages import hand_to_cdr, hand_to_msg

    rng = _rng(seed)
    d, dh = rng.uniform(-1, 1, size=3), float(rng.choice([-1.0, 0.0, 1.0]))
    assert deserialize_message(inceptor_cdr(d, dh, seed % 2 == 1, SEC, NSEC), Inceptor) == inceptor_msg(
        d, dh, seed % 2 == 1, _time()
    )
    z, r, b = rng.uniform(-1, 1, size=3), rng.uniform(0, 1, size=3), float(rng.uniform())
    assert deserialize_message(cue_cdr(z, r, b, SEC, NSEC), ForceFeedbackCue) == cue_msg(z, r, b, _time())
    hand = HandInput(
        hand_on=seed != 0,
        mode=[int(m) for m in rng.integers(0, 2, size=3)],
        force_n=list(rng.normal(size=3)),
        position=list(rng.uniform(-1, 1, size=3)),
        dh=dh,
    )
    data = hand_to_cdr(hand, SEC, NSEC)
    assert deserialize_message(data, PilotHand) == hand_to_msg(hand, _time())
    msg = hand_to_msg(hand, _time())
    msg.header.frame_id = "hand"[:seed]
    assert hand_from_cdr(serialize_message(msg)) == hand_from_msg(msg) == hand
    cmd = FcsCommand()
    cmd.header.frame_id = "c" * seed
    cmd.v_c_dot_d_mps2.x, cmd.v_c_dot_d_mps2.y = float(rng.normal()), 9.0
    assert forward_accel_from_cdr(serialize_message(cmd)) == cmd.v_c_dot_d_mps2.x


def test_inceptor_bytes_decode_for_the_command_filter():
    from tiltwing_fcs.command_filter.convert import inceptor_from_cdr

    msg = Inceptor(dx=0.5, dy=-0.25, dz=1.0, dh=-1.0, hand_on=True)
    msg.header.stamp, msg.header.frame_id = _time(), "stick"
    assert inceptor_from_cdr(serialize_message(msg)) == (SEC, NSEC, (0.5, -0.25, 1.0, -1.0), True)
    with pytest.raises(CdrError, match="Inceptor"):
        inceptor_from_cdr(serialize_message(msg)[:30])
