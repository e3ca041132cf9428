"""Time series of a flown mission, from an MCAP bag, and the mission summary computed from them.

The series are what fig:results_sim plots: forward velocity v^C_x, altitude h, roll phi, heading
psi, load factor n^B (AircraftState.n_b: eq:loadfactor as the specific force, so n^B_y = 0 in a
coordinated turn; tiltwing_common.load_factor) and the inceptors, each actual (from /fdm/state, /pilot/stick) and commanded
(from /fcs/command), and the motors' electrical power (kW) and energy used (kWh), from which the
summary gives the energy per segment. Times are simulation seconds (message header stamps), SI
units, radians.
The bag is decoded with mcap-ros2-support from the schemas it carries, so no message package has
to be importable. A namespaced graph's bag (``tiltwing launch --namespace a1``) holds the same
topics under ``/a1`` (``/a1/fdm/state``); :func:`bag_namespace` finds it from the bag's channels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

PHASE_NAMES = {0: "hover", 1: "transition", 2: "cruise"}


def _stamp(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


STATE_TOPIC = "/fdm/state"


def bag_namespace(path: str | Path, namespace: str | None = None) -> str:
    """The namespace prefix of the graph a bag recorded: ``""`` for ``/fdm/state``, ``"/a1"`` for
    ``/a1/fdm/state`` (the bag's channels, from its summary). ``namespace`` given (``a1``,
    ``/a1``, ``""``) is taken as it is. Raises ValueError where the bag holds the states of
    several namespaces (a root-namespace recorder beside namespaced graphs) and none is named;
    a bag without a summary (truncated) is read as the root namespace's."""
    if namespace is not None:
        ns = namespace.strip("/")
        return "/" + ns if ns else ""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None:
        return ""
    found = sorted({c.topic[: -len(STATE_TOPIC)] for c in summary.channels.values() if c.topic.endswith(STATE_TOPIC)})
    if len(found) > 1:
        raise ValueError(
            f"{path}: states of several namespaces ({', '.join(n or '/' for n in found)}): name one (--namespace)"
        )
    return found[0] if found else ""


def series_from_bag(path: str | Path, namespace: str | None = None) -> dict[str, np.ndarray]:
    """Arrays keyed 'state.<signal>', 'cmd.<signal>', 'stick.<signal>' (each with its own '.t_s'),
    from the topics of the graph in ``namespace`` (default: :func:`bag_namespace`)."""
    from mcap_ros2.reader import read_ros2_messages

    ns = bag_namespace(path, namespace)
    rows: dict[str, list] = {"state": [], "cmd": [], "stick": []}
    for m in read_ros2_messages(str(path), topics=[ns + t for t in (STATE_TOPIC, "/fcs/command", "/pilot/stick")]):
        msg = m.ros_msg
        topic = m.channel.topic[len(ns) :]
        if topic == STATE_TOPIC:
            rows["state"].append(
                (
                    _stamp(msg),
                    msg.v_c_mps.x,
                    msg.v_c_mps.y,
                    msg.v_c_mps.z,
                    msg.altitude_m,
                    msg.euler_rad.x,
                    msg.euler_rad.y,
                    msg.euler_rad.z,
                    msg.n_b.x,
                    msg.n_b.y,
                    msg.n_b.z,
                    msg.v_n_mps.z,
                    msg.v_gnd_mps,
                    float(msg.on_ground),
                    float(msg.phase),
                    msg.beta_rad,
                    msg.h_hat_m,
                    float(msg.seq),
                    msg.r_n_m.x,
                    msg.r_n_m.y,
                    getattr(msg, "power_kw", math.nan),  # a bag recorded before the field existed: nan
                    getattr(msg, "energy_kwh", math.nan),
                )
            )
        elif topic == "/fcs/command":
            rows["cmd"].append(
                (
                    _stamp(msg),
                    msg.v_c_d_mps.x,
                    msg.h_com_m,
                    msg.euler_d_rad.x,
                    msg.euler_d_rad.z,
                    msg.v_c_d_mps.z,
                    float(msg.phase),
                    msg.psi_dot_c_radps,
                )
            )
        else:
            rows["stick"].append((_stamp(msg), msg.dx, msg.dy, msg.dz, msg.dh))
    names = {
        "state": [
            "t_s",
            "v_c_x",
            "v_c_y",
            "v_c_z",
            "h",
            "phi",
            "theta",
            "psi",
            "n_x",
            "n_y",
            "n_z",
            "v_n_z",
            "v_gnd",
            "on_ground",
            "phase",
            "beta",
            "h_hat",
            "seq",
            "x_n",
            "y_n",
            "power_kw",
            "energy_kwh",
        ],
        "cmd": ["t_s", "v_c_x", "h", "phi", "psi_d", "v_c_z", "phase", "psi_dot_c"],
        "stick": ["t_s", "dx", "dy", "dz", "dh"],
    }
    out: dict[str, np.ndarray] = {}
    for group, cols in names.items():
        data = np.array(sorted(rows[group]), dtype=float).reshape(-1, len(cols))
        for i, col in enumerate(cols):
            out[f"{group}.{col}"] = data[:, i]
    out["cmd.psi"] = commanded_heading(out["cmd.t_s"], out["cmd.psi_d"], out["cmd.psi_dot_c"])
    return out


RESET_JUMP_RAD = 0.0175  # 1 deg in one sample: far beyond the yaw filter's 15 deg/s at any step rate


def commanded_heading(t_s: np.ndarray, psi_d_rad: np.ndarray, psi_dot_c_radps: np.ndarray) -> np.ndarray:
    """The heading the pilot commands, rad: the filter's psi_d plus the integral of the turn rate
    command of eq:phi_dot_turn, which the controller's turn coordination adds (sec:refmodel); the
    filter leaves it out of psi_d so that it is not counted twice. Where psi_d jumps (the filter
    re-initialised to the measured heading, e.g. on the ground after a touchdown: that heading
    contains every turn flown so far) the integral starts again from there."""
    if t_s.size == 0:
        return psi_d_rad
    psi = np.unwrap(psi_d_rad)
    turned = np.concatenate([[0.0], np.cumsum(np.diff(t_s) * psi_dot_c_radps[1:])])
    resets = np.concatenate([[0], np.nonzero(np.abs(np.diff(psi)) > RESET_JUMP_RAD)[0] + 1])
    since = np.searchsorted(resets, np.arange(t_s.size), side="right") - 1
    return psi + turned - turned[resets[since]]


@dataclass
class MissionSummary:
    """Figures of one flown mission (SI units; angles in degrees only in ``lines()``)."""

    duration_s: float = 0.0
    phase_time_s: dict = field(default_factory=dict)
    max_abs_phi_rad: float = 0.0
    max_abs_theta_rad: float = 0.0
    max_abs_n_z: float = 0.0
    max_abs_n_y_air: float = 0.0  # airborne: lateral specific force (0 when coordinated), g
    max_abs_beta_rad: float = 0.0
    max_altitude_m: float = 0.0
    heading_change_rad: float = 0.0
    liftoff_t_s: float | None = None
    touchdown_t_s: float | None = None
    touchdown_v_down_mps: float | None = None
    touchdown_v_gnd_mps: float | None = None
    ground_after_touchdown_s: float = 0.0  # time on the ground from the touchdown to the end, s
    ground_max_v_gnd_mps: float = 0.0  # largest ground speed over that time, m/s
    ground_drift_m: float = 0.0  # largest horizontal distance from the touchdown point, m
    segments: list = field(default_factory=list)  # (name, reached: bool, t_s or None)
    energy_kwh: float | None = None  # electrical energy drawn over the series, kWh (None: not recorded)
    max_power_kw: float | None = None  # largest electrical power, kW
    segment_energy_kwh: list = field(default_factory=list)  # per reached segment, from the previous one's end, kWh

    def lines(self) -> list[str]:
        out = [f"simulated time        {self.duration_s:8.1f} s"]
        out += [f"  in {name:18s}{t:8.1f} s" for name, t in self.phase_time_s.items()]
        out += [
            f"max altitude          {self.max_altitude_m:8.1f} m",
            f"max |phi|             {math.degrees(self.max_abs_phi_rad):8.1f} deg",
            f"max |theta|           {math.degrees(self.max_abs_theta_rad):8.1f} deg",
            f"max |n_z|             {self.max_abs_n_z:8.2f} g",
            f"max |n_y| airborne    {self.max_abs_n_y_air:8.3f} g",
            f"max |beta| airborne   {math.degrees(self.max_abs_beta_rad):8.1f} deg",
            f"heading change        {math.degrees(self.heading_change_rad):8.1f} deg",
        ]
        if self.liftoff_t_s is not None:
            out.append(f"lift-off at           {self.liftoff_t_s:8.1f} s")
        if self.touchdown_t_s is not None:
            out += [
                f"touchdown at          {self.touchdown_t_s:8.1f} s",
                f"touchdown sink rate   {self.touchdown_v_down_mps:8.2f} m/s",
                f"touchdown ground spd  {self.touchdown_v_gnd_mps:8.2f} m/s",
                f"on ground after it    {self.ground_after_touchdown_s:8.1f} s: max ground speed "
                f"{self.ground_max_v_gnd_mps:.2f} m/s, drift {self.ground_drift_m:.2f} m",
            ]
        else:
            out.append("touchdown             not reached")
        if self.energy_kwh is not None:
            out.append(f"energy used           {self.energy_kwh:8.3f} kWh (max power {self.max_power_kw:.1f} kW)")
        energy = dict(enumerate(self.segment_energy_kwh))
        for k, (name, reached, t) in enumerate(self.segments):
            e = f", {energy[k]:7.3f} kWh" if reached and energy.get(k) is not None else ""
            out.append(f"segment {name:24s} " + (f"reached at {t:7.1f} s{e}" if reached else "NOT reached"))
        return out


def summarize(s: dict[str, np.ndarray], segments=()) -> MissionSummary:
    """Mission figures from the series of :func:`series_from_bag`."""
    t = s["state.t_s"]
    out = MissionSummary(segments=list(segments))
    if t.size < 2:
        return out
    energy = s.get("state.energy_kwh")
    if energy is not None and energy.size == t.size and np.all(np.isfinite(energy)):
        out.energy_kwh = float(energy[-1] - energy[0])
        out.max_power_kw = float(np.max(s["state.power_kw"]))
        out.segment_energy_kwh = segment_energy(t, energy, out.segments)
    dt = np.diff(t, append=t[-1])
    out.duration_s = float(t[-1] - t[0])
    out.phase_time_s = {PHASE_NAMES[p]: float(dt[s["state.phase"] == p].sum()) for p in PHASE_NAMES}
    out.max_abs_phi_rad = float(np.max(np.abs(s["state.phi"])))
    out.max_abs_theta_rad = float(np.max(np.abs(s["state.theta"])))
    out.max_abs_n_z = float(np.max(np.abs(s["state.n_z"])))
    out.max_altitude_m = float(np.max(s["state.h"]))
    psi = np.unwrap(s["state.psi"])
    out.heading_change_rad = float(psi[-1] - psi[0])
    on = s["state.on_ground"] > 0.5
    airborne = ~on & (s["state.h_hat"] > 0.5)
    if airborne.any():
        fast = airborne & (s["state.v_c_x"] > 20.0)
        out.max_abs_beta_rad = float(np.max(np.abs(s["state.beta"][fast]), initial=0.0))
        if "state.n_y" in s:
            out.max_abs_n_y_air = float(np.max(np.abs(s["state.n_y"][airborne])))
        first_air = int(np.argmax(~on))
        out.liftoff_t_s = float(t[first_air])
        later = np.nonzero(on[first_air:])[0]
        if later.size:
            k = first_air + int(later[0])
            out.touchdown_t_s = float(t[k])
            out.touchdown_v_down_mps = float(s["state.v_n_z"][max(k - 1, 0)])
            out.touchdown_v_gnd_mps = float(s["state.v_gnd"][max(k - 1, 0)])
            after = slice(k, None)
            out.ground_after_touchdown_s = float(dt[after][on[after]].sum())
            out.ground_max_v_gnd_mps = float(np.max(s["state.v_gnd"][after]))
            if "state.x_n" in s:
                d = np.hypot(s["state.x_n"][after] - s["state.x_n"][k], s["state.y_n"][after] - s["state.y_n"][k])
                out.ground_drift_m = float(np.max(d))
    return out


def segment_energy(t_s: np.ndarray, energy_kwh: np.ndarray, segments) -> list:
    """Energy (kWh) drawn in each segment (name, reached, t_end_s): from the end of the previous
    reached segment (the series' start for the first) to its own end, the energy series read
    linearly between samples; None for a segment not reached."""
    out, e_prev = [], float(energy_kwh[0])
    for _, reached, t_end in segments:
        if not reached or t_end is None:
            out.append(None)
            continue
        e = float(np.interp(t_end, t_s, energy_kwh))
        out.append(e - e_prev)
        e_prev = e
    return out


def series_from_trajectory(traj: dict) -> dict[str, np.ndarray]:
    """The same series as :func:`series_from_bag`, from an in-process runner trajectory
    (tiltwing_tools.sim_chain / tiltwing_tools.sim_chain), so plots and summaries treat both alike."""
    t = np.asarray(traj["t"], dtype=float)
    v, e, n = traj["y.v_c_mps"], traj["y.euler_rad"], traj["y.n_b"]
    s = {
        "state.t_s": t,
        "state.v_c_x": v[:, 0],
        "state.v_c_y": v[:, 1],
        "state.v_c_z": v[:, 2],
        "state.h": traj["y.altitude_m"],
        "state.phi": e[:, 0],
        "state.theta": e[:, 1],
        "state.psi": e[:, 2],
        "state.n_x": n[:, 0],
        "state.n_y": n[:, 1],
        "state.n_z": n[:, 2],
        "state.v_n_z": traj["y.v_n_mps"][:, 2],
        "state.v_gnd": traj["y.v_gnd_mps"],
        "state.on_ground": traj["y.on_ground"].astype(float),
        "state.phase": traj["y.phase"].astype(float),
        "state.beta": traj["y.beta_rad"],
        "state.h_hat": traj["y.h_hat_m"],
        "state.seq": traj["y.seq"].astype(float),
        "state.x_n": traj["y.r_n_m"][:, 0],
        "state.y_n": traj["y.r_n_m"][:, 1],
        "state.power_kw": traj.get("y.power_kw", np.full(t.size, np.nan)),
        "state.energy_kwh": traj.get("y.energy_kwh", np.full(t.size, np.nan)),
        "cmd.t_s": t,
        "cmd.v_c_x": traj["cmd.v_c_d_mps"][:, 0],
        "cmd.h": traj["cmd.h_com_m"],
        "cmd.phi": traj["cmd.euler_d_rad"][:, 0],
        "cmd.psi_d": traj["cmd.euler_d_rad"][:, 2],
        "cmd.psi_dot_c": traj["cmd.psi_dot_c_radps"],
        "cmd.psi": commanded_heading(t, traj["cmd.euler_d_rad"][:, 2], traj["cmd.psi_dot_c_radps"]),
        "cmd.v_c_z": traj["cmd.v_c_d_mps"][:, 2],
        "cmd.phase": traj["cmd.phase"].astype(float),
    }
    stick = traj.get("stick.stick")
    if stick is not None and len(stick):
        ts = np.asarray(traj["stick.t"], dtype=float)
        s.update(
            {
                "stick.t_s": ts,
                "stick.dx": stick[:, 0],
                "stick.dy": stick[:, 1],
                "stick.dz": stick[:, 2],
                "stick.dh": stick[:, 3],
            }
        )
    else:
        s.update({k: np.zeros(0) for k in ("stick.t_s", "stick.dx", "stick.dy", "stick.dz", "stick.dh")})
    return {k: np.asarray(val, dtype=float) for k, val in s.items()}
