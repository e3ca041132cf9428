"""Bands for comparing a graph flight with in-process flights of the same pilot, derived from
perturbation studies run in the test (the graph tests and the refly test use them).

A lockstep graph flight of a pilot on simulation time steps as the in-process chain does: the
stick steps on state k with the hand of state k (tiltwing_common.lockstep, rule 7), the filter
with the stick sample of state k. What the graph adds: rounding on another CPU, OSQP's warm-start
history, and a wait that fell back under load (a hand or stick sample then one step late, with a
warning from the node). The band of a quantity is a factor times the largest deviation, from the
nominal in-process flight, of in-process variants that carry those effects (graph_band), and at
least a floor no instrument of the test could call wrong (FLOORS).
"""

from __future__ import annotations

import numpy as np

COMPARED = ("h", "v_c_x", "v_c_y", "v_c_z", "phi", "theta", "psi")
FLOORS = {
    "h": 1e-3,
    "v_c_x": 1e-3,
    "v_c_y": 1e-3,
    "v_c_z": 1e-3,  # m, m/s: 1 mm, 1 mm/s
    "phi": 1e-5,
    "theta": 1e-5,
    "psi": 1e-5,
}  # rad


def deviation(a: dict, b: dict, t_cmp: np.ndarray) -> dict:
    """Largest difference per COMPARED quantity between two series (tiltwing_eval.mission_series)
    at the instants t_cmp (s; first sample of each state time where a series holds repeats)."""
    out = {}
    for key in COMPARED:
        va = []
        for s in (a, b):
            _, first = np.unique(s["state.t_s"], return_index=True)
            va.append(np.interp(t_cmp, s["state.t_s"][first], s[f"state.{key}"][first]))
        out[key] = float(np.max(np.abs(va[0] - va[1])))
    return out


def bands(nominal: dict, variants: list, factor: float, t_cmp: np.ndarray, floors: dict = FLOORS) -> dict:
    """factor x the largest deviation of the variants from the nominal flight, at least the floor."""
    devs = [deviation(nominal, v, t_cmp) for v in variants]
    return {k: max(factor * max(d[k] for d in devs), floors[k]) for k in COMPARED}


def assert_within(g: dict, r: dict, band: dict, t_cmp: np.ndarray, what: str = "graph and runner") -> dict:
    """Assert every COMPARED deviation of g from r is inside its band; returns the deviations."""
    worst = deviation(g, r, t_cmp)
    bad = {k: v for k, v in worst.items() if v > band[k]}
    assert not bad, f"{what} differ: {bad} (all: {worst}; bands {band})"
    return worst


class LatePilot:
    """The pilot's hand reaching the stick ``late_steps`` steps after the pilot made it."""

    def __init__(self, pilot, late_steps: int):
        self.pilot, self.queue = pilot, []
        self.late_steps = late_steps

    def step(self, t_s, y):
        self.queue.append(self.pilot.step(t_s, y))
        return self.queue.pop(0) if len(self.queue) > self.late_steps else self.queue[0]


def hand_lag_steps(bag, t_until_s: float, dt_s: float = 0.01) -> int:
    """The largest number of steps by which the stick's step ran ahead of the newest pilot hand
    that had reached the recorder before it: for each /pilot/stick sample (stamped with its state's
    time) up to t_until_s the newest /pilot/hand logged before the sample, and the difference of
    their stamps (up to t_until_s: at the end of the run the pilot may stop before the stick's
    last steps)."""
    from mcap_ros2.reader import read_ros2_messages

    def rows(topic):
        return sorted(
            (m.log_time_ns, m.ros_msg.header.stamp.sec + 1e-9 * m.ros_msg.header.stamp.nanosec)
            for m in read_ros2_messages(str(bag), topics=[topic])
        )

    hands, sticks = np.array(rows("/pilot/hand")), np.array(rows("/pilot/stick"))
    k = np.searchsorted(hands[:, 0], sticks[:, 0]) - 1
    ok = (k >= 0) & (sticks[:, 1] <= t_until_s)
    lag_s = sticks[ok, 1] - hands[k[ok], 1]
    return int(np.ceil(max(float(np.max(lag_s)), 0.0) / dt_s - 1e-6))


GRAPH_BAND_FACTOR = 4.0  # x the variants' largest deviation: their effects may add up in one run


def graph_band(fly, lag_steps: int, t_cmp: np.ndarray, factor: float = GRAPH_BAND_FACTOR):
    """(nominal, band, machine band) for a lockstep graph flight of the pilot that ``fly`` flies in
    process: ``fly(late_steps=0, eps=0.0, cold_every=0)`` gives the series of the in-process chain
    with the hand ``late_steps`` steps late, started ``eps`` m and m/s off, OSQP cold-started every
    ``cold_every`` steps. band: factor x the largest deviation from the nominal of flights (a)
    started 1e-9 off, (b) cold-started every 7 steps, (c) with the hand ``max(1, lag_steps)`` steps
    late at every step: a wait that falls back leaves the hand one step late at the step it hits
    (more than one only where they run on), and lag_steps, measured from the bag
    (hand_lag_steps), exceeds 1 only there. machine band: (a) and (b) alone, what does not depend
    on the machine's load."""
    nominal = fly()
    machine = bands(nominal, [fly(eps=1e-9), fly(cold_every=7)], factor, t_cmp)
    late = bands(nominal, [fly(late_steps=max(1, int(lag_steps)))], factor, t_cmp)
    return nominal, {k: max(late[k], machine[k]) for k in COMPARED}, machine
