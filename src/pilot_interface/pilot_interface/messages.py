"""Message conversions of the pilot nodes: HandInput -> tiltwing_msgs/PilotHand and
tiltwing_msgs/AircraftState -> tiltwing_fdm.outputs.AircraftOutputs (fields and units as in the
.msg files; the fdm's own converter is used when it is installed)."""
from __future__ import annotations

import numpy as np
from tiltwing_fdm.outputs import AircraftOutputs
from tiltwing_msgs.msg import PilotHand

__all__ = ["hand_to_msg", "hand_to_cdr", "outputs_from_state"]


def hand_to_msg(hand, stamp) -> PilotHand:
    m = PilotHand()
    m.header.stamp = stamp
    m.hand_on = bool(hand.hand_on)
    m.mode = [int(v) for v in hand.mode]
    m.force_n = [float(v) for v in hand.force_n]
    m.position = [float(v) for v in hand.position]
    m.dh = float(hand.dh)
    return m


def hand_to_cdr(hand, sec: int, nanosec: int) -> bytes:
    """Serialized tiltwing_msgs/PilotHand (as hand_to_msg), stamped (sec, nanosec); the scripted
    pilot publishes bytes on the lockstep chain (tiltwing_common.cdr says why)."""
    from tiltwing_common.cdr import codec

    return codec(PilotHand).encode((sec, nanosec, "", bool(hand.hand_on), *(int(v) for v in hand.mode),
                                    *(float(v) for v in hand.force_n), *(float(v) for v in hand.position),
                                    float(hand.dh)))


def _v3(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z], dtype=float)


def outputs_from_state(msg) -> AircraftOutputs:
    """AircraftOutputs from a tiltwing_msgs/AircraftState."""
    try:
        from tiltwing_fdm.convert import state_msg_to_outputs
    except ImportError:
        pass
    else:
        return state_msg_to_outputs(msg)
    return AircraftOutputs(
        t_s=msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, seq=int(msg.seq),
        r_n_m=np.array([msg.r_n_m.x, msg.r_n_m.y, msg.r_n_m.z]), euler_rad=_v3(msg.euler_rad),
        v_b_mps=_v3(msg.v_b_mps), omega_b_radps=_v3(msg.omega_b_radps), v_c_mps=_v3(msg.v_c_mps),
        v_n_mps=_v3(msg.v_n_mps), n_b=_v3(msg.n_b), v_cas_mps=msg.v_cas_mps, v_tas_mps=msg.v_tas_mps,
        v_gnd_mps=msg.v_gnd_mps, gamma_rad=msg.gamma_rad, chi_rad=msg.chi_rad, alpha_rad=msg.alpha_rad,
        beta_rad=msg.beta_rad, altitude_m=msg.altitude_m, h_hat_m=msg.h_hat_m,
        on_ground=bool(msg.on_ground), phase=int(msg.phase))
