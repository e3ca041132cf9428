"""The primary flight display's view of the graph: one JSON frame per drawn picture.

The bridge derives the frame from the serialized /fdm/state, /force_feedback/cue and
/pilot/stick (tiltwing_common.cdr codecs, no rclpy) and serves it on the JSON channel
``/station/pfd`` of the same Foxglove WebSocket that carries the raw topics. So the page needs
one connection and one protocol, Foxglove sees the same frames, and the browser needs no CDR
decoder: the page is a small Foxglove-protocol client (web/foxglove_client.js).

SI units and radians in the frame (the page converts to knots-free m/s, feet-free m and degrees
at its edge):

* attitude ``phi_rad``, ``theta_rad``, ``psi_rad`` (N to B), heading ``psi_rad``;
* ``v_cx_mps``: v^C_x (eq:vc), the speed the phases and the speed tape use (sec:config);
  ``v_cas_mps`` calibrated airspeed;
* ``h_m`` altitude (-r^N_z), ``vs_mps`` vertical speed (-v^N_z), ``n_z_g`` load factor n^B_z;
* ``phase`` (0 hover, 1 transition, 2 cruise), ``on_ground``, ``tilt_rad`` (front, rear wing);
* ``stick``: deflections dx, dy, dz in [-1, 1], heave switch dh, hand_on (/pilot/stick);
* ``cue``: zero point delta_0 and resistance R per axis x, y, z and the base resistance
  (tab:ffb, /force_feedback/cue);
* ``wall_ns``: wall time (ns, the machine's clock) at which the bridge received the state, for
  the page's state-to-screen latency.

:func:`pfd_config` reads the phase speeds V_min, V_h/t, V_t/c, V_max (sec:config) from the
command filter's parameter file for the speed tape's marks.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["PfdView", "pfd_config", "PHASE_NAMES"]

PHASE_NAMES = {0: "HOVER", 1: "TRANSITION", 2: "CRUISE"}
SPEED_KEYS = ("v_min_mps", "v_ht_mps", "v_tc_mps", "v_max_mps")


class PfdView:
    """Decodes the latest serialized messages into a PFD frame (module docstring)."""

    def __init__(self):
        from tiltwing_common.cdr import codec
        from tiltwing_msgs.msg import AircraftState, ForceFeedbackCue, Inceptor

        self.state, self.cue, self.stick = codec(AircraftState), codec(ForceFeedbackCue), codec(Inceptor)
        s = self.state
        self._i = {
            k: s.index(k)
            for k in (
                "header.stamp.sec",
                "seq",
                "euler_rad.x",
                "euler_rad.y",
                "euler_rad.z",
                "v_c_mps.x",
                "v_n_mps.z",
                "n_b.z",
                "v_cas_mps",
                "altitude_m",
                "on_ground",
                "phase",
                "actuators.tilt_rad",
            )
        }
        self._cue = {k: self.cue.index(k) for k in ("zero_point", "resistance", "base_resistance")}
        self._stick = {k: self.stick.index(k) for k in ("dx", "dy", "dz", "dh", "hand_on")}

    def frame(self, state: bytes, cue: bytes | None, stick: bytes | None, wall_ns: int) -> dict:
        v, i = self.state.decode(state), self._i
        t = v[i["header.stamp.sec"]] + 1e-9 * v[i["header.stamp.sec"] + 1]
        out = {
            "t_s": t,
            "seq": v[i["seq"]],
            "wall_ns": wall_ns,
            "phi_rad": v[i["euler_rad.x"]],
            "theta_rad": v[i["euler_rad.y"]],
            "psi_rad": v[i["euler_rad.z"]],
            "v_cx_mps": v[i["v_c_mps.x"]],
            "v_cas_mps": v[i["v_cas_mps"]],
            "h_m": v[i["altitude_m"]],
            "vs_mps": -v[i["v_n_mps.z"]],
            "n_z_g": v[i["n_b.z"]],
            "on_ground": bool(v[i["on_ground"]]),
            "phase": int(v[i["phase"]]),
            "phase_name": PHASE_NAMES.get(int(v[i["phase"]]), "?"),
            "tilt_rad": [v[i["actuators.tilt_rad"]], v[i["actuators.tilt_rad"] + 1]],
            "stick": None,
            "cue": None,
        }
        if stick is not None:
            s, j = self.stick.decode(stick), self._stick
            out["stick"] = {k: (bool(s[j[k]]) if k == "hand_on" else s[j[k]]) for k in j}
        if cue is not None:
            c, j = self.cue.decode(cue), self._cue
            out["cue"] = {
                "zero_point": list(c[j["zero_point"] : j["zero_point"] + 3]),
                "resistance": list(c[j["resistance"] : j["resistance"] + 3]),
                "base_resistance": c[j["base_resistance"]],
            }
        return out


def pfd_config(speeds_file: str | Path, **extra) -> dict:
    """{'speeds': {v_min_mps, v_ht_mps, v_tc_mps, v_max_mps}, **extra} from the command filter's
    parameter file (section command_filter, keys phase.*; m/s, sec:config)."""
    from tiltwing_common.params import flatten, read_params_section

    section = flatten(read_params_section(speeds_file, "command_filter"))
    speeds = {k: float(section[f"phase.{k}"]) for k in SPEED_KEYS}
    return {"speeds": speeds, **extra}


PFD_JSON_SCHEMA = {
    "type": "object",
    "title": "tiltwing_station/PfdFrame",
    "properties": {
        k: {"type": "number"}
        for k in (
            "t_s",
            "seq",
            "wall_ns",
            "phi_rad",
            "theta_rad",
            "psi_rad",
            "v_cx_mps",
            "v_cas_mps",
            "h_m",
            "vs_mps",
            "n_z_g",
            "phase",
        )
    }
    | {"on_ground": {"type": "boolean"}, "phase_name": {"type": "string"}},
}
