"""The re-flight of an optimum in the simulation (tiltwing_ocp.refly) tells a reproduced
trajectory from one the simulation does not follow.

A hover "optimum" held at the simulation's own hover trim must be reproduced (the simulation
stays within the tolerances of x_1..x_3 over 3 s); the same with 20 % less thrust must be
flagged (it sinks at about 0.2 g: some 9 m in 3 s, beyond the 5 m height tolerance).
"""

from __future__ import annotations

import numpy as np
from tiltwing_ocp.collocation import Solution
from tiltwing_ocp.refly import refly

from tiltwing_ocp import sim


def _hover_solution(thrust_factor: float) -> tuple[Solution, list]:
    vehicle = sim.load_vehicle()
    trim = [t for t in sim.trim_corridor(vehicle, 1.0) if t.ok][0]
    u15 = trim.u.copy()
    u15[:8] *= thrust_factor
    n = 4  # nodes per phase, three phases of 1 s
    t = np.concatenate([p + np.linspace(0.0, 1.0, n) for p in range(3)])
    x = np.zeros((3 * n, 12))
    x[:, 2] = -30.0
    sol = Solution(
        case="0",
        success=True,
        status="test",
        iterations=0,
        solve_s=0.0,
        J=3.0,
        phase_s=[1.0, 1.0, 1.0],
        t_s=t,
        x=x,
        u=np.zeros((3 * n, 11)),
        u15=np.tile(u15, (3 * n, 1)),
        control_names=[],
        nodes=n,
    )
    hover = {"r_n_z_m": -30.0, "v_c_mps": (0.0, 0.0, 0.0), "phi_rad": 0.0, "psi_rad": 0.0}
    return sol, [dict(hover) for _ in range(4)]


def test_trimmed_hover_is_reproduced():
    sol, bc = _hover_solution(1.0)
    r = refly(sol, bc)
    assert r["done"] and r["reproduced"], r["at_boundaries"]
    # trim residual and the 100 Hz actuator lag: the hover drifts by centimetres in 3 s
    assert abs(r["at_boundaries"][-1]["r_n_z_m"]) < 0.5


def test_thrust_deficit_is_flagged_not_reproduced():
    sol, bc = _hover_solution(0.8)
    r = refly(sol, bc)
    assert r["done"] and not r["reproduced"]
    assert r["at_boundaries"][-1]["r_n_z_m"] > 5.0  # sank (r_z grows downwards)
    assert "NOT reproduced" in r["note"]


def test_tabulated_hand_gives_the_filter_the_optimums_conditioned_inputs():
    """The piloted re-flight's hand (refly.TabulatedHand): between two nodes the stick's
    dead-zoned value is linear between the nodes' (the trapezoidal rule's assumption), and the
    three-position heave switch, pulsed, has the mean of the conditioned delta_h."""
    from tiltwing_ocp.refly import HEAVE_PULSE_S, TabulatedHand

    w = 0.1  # dead zone of the test (params/command_filter.yaml's stick.dead_zone is the same)
    t_nodes = np.array([0.0, 10.0])
    rows = np.array([[0.5, -0.05, 0.0, -0.64], [0.01, -1.0, 0.0, -0.64]])
    hand = TabulatedHand(t_nodes, rows, dead_zone=w)
    cond = lambda d: np.sign(d) * max(abs(d) - w, 0.0) / (1.0 - w)  # noqa: E731
    dt = 0.01
    dh = []
    for k in range(1000):
        h = hand.step(k * dt, None)
        s = k * dt / 10.0
        for j in (0, 1):
            want = (1.0 - s) * cond(rows[0, j]) + s * cond(rows[1, j])
            assert abs(cond(h.position[j]) - want) < 1e-9, (k, j)
        assert h.dh in (-1.0, 0.0, 1.0)
        dh.append(h.dh)
    # sigma-delta: the running sum stays within one pulse of the target's, 100 pulses in 10 s
    mean = np.mean(dh)
    assert abs(mean - cond(-0.64)) < 1.0 / (10.0 / HEAVE_PULSE_S) + 1e-9, mean
