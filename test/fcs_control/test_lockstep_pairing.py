"""Pairing of states and FcsCommands in the controller node (lockstep.py), without ROS."""

import numpy as np

from tiltwing_common.aircraft_state import AircraftOutputs
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fcs.lockstep import HOLD, LATEST, MATCHED, LockstepPairing


def state(seq, v=(3.0, 0.0, 0.0), psi=0.4):
    return AircraftOutputs(t_s=seq * 0.01, seq=seq, v_c_mps=np.array(v), euler_rad=np.array([0.1, 0.0, psi]))


def test_matched_command_is_used_in_either_arrival_order():
    p = LockstepPairing(0.2)
    c0, c1 = FilterOutput(t_s=0.0), FilterOutput(t_s=0.01)
    p.on_state(0, state(0), 0.0)
    assert p.ready(0.05) is None  # waits for the command of state 0
    p.on_command(0, c0)
    out, cmd, how = p.ready(0.06)
    assert out.seq == 0 and cmd is c0 and how == MATCHED
    p.on_command(10_000_000, c1)  # command before its state
    p.on_state(10_000_000, state(1), 0.1)
    assert p.ready(0.1)[1:] == (c1, MATCHED)
    assert p.ready(0.2) is None  # answered once


def test_timeout_uses_latest_then_hold_when_none_ever_arrived():
    p = LockstepPairing(0.2)
    p.on_state(0, state(0, v=(3.0, 0.5, -1.0), psi=0.4), 0.0)
    assert p.ready(0.19) is None
    out, cmd, how = p.ready(0.21)
    assert how == HOLD
    np.testing.assert_allclose(cmd.v_c_d_mps, [3.0, 0.5, -1.0])
    np.testing.assert_allclose(cmd.euler_d_rad, [0.0, 0.0, 0.4])  # wings level, heading kept
    # the hold command is kept (not re-derived from a drifting state)
    p.on_state(1, state(1, v=(2.0, 0.0, 0.0)), 1.0)
    assert p.ready(1.3)[1] is cmd
    c = FilterOutput(t_s=0.5)
    p.on_command(123, c)
    p.on_state(2, state(2), 2.0)
    assert p.ready(2.3)[1:] == (c, LATEST)


def test_repeated_state_is_not_answered_twice():
    p = LockstepPairing(0.2)
    p.on_command(0, FilterOutput())
    assert p.on_state(0, state(0), 0.0)
    assert p.ready(0.0) is not None
    assert not p.on_state(0, state(0), 0.5)  # republished state 0: cached answer
    assert p.ready(1.0) is None
