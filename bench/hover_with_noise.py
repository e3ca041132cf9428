"""A 20 s hover held by the controller alone with sensor noise: the largest excursions of the true
state and the allocation's OSQP iterations, for the shipped noise (params/sensors.yaml enabled) on
three seeds, with the hedge off, at 2-3x the shipped noise, and at 2-3x with the counterfactual law
(the whole deficit as the hedge, the measured force unfiltered: hedge.relaxation 1,
ndi.force_residual_tau_s 0). The scenario is test/fcs_control/test_closed_loop_sensors.py's; the
table of docs/sensors.md comes from it. Run by hand (a few seconds per row):

    python bench/hover_with_noise.py
"""

from __future__ import annotations

import argparse

import numpy as np

from tiltwing_common.params import find_params_dir, load_params_file
from tiltwing_fcs.interfaces import FilterOutput
from tiltwing_fdm.sensors import PREFIX, SENSORS_SCHEMA, Sensors
from tiltwing_fdm.trim import trim_hover
from tiltwing_fdm.vehicle import load_vehicle
from tiltwing_tools.sim_chain import run_closed_loop

THREE_TIMES = {
    "rates.sigma_degps": [0.05] * 3,
    "attitude.sigma_deg": [0.05] * 3,
    "specific_force.sigma_g": [0.002] * 3,
    "velocity.sigma_mps": [0.03] * 3,
    "altitude.sigma_m": 0.3,
}
COUNTERFACTUAL = {"ndi.force_residual_tau_s": 0.0, "hedge.relaxation": 1.0}


def hover(vehicle, reset, noise: dict, seed: int, controller_params=None) -> str:
    p = noise | {PREFIX + "seed": seed}
    log = run_closed_loop(
        lambda t, y, truth=None: FilterOutput(t_s=t, v_c_d_mps=np.zeros(3), euler_d_rad=np.zeros(3)),
        20.0,
        vehicle=vehicle,
        reset=reset,
        sensors=Sensors(p, 0.01),
        controller_params=controller_params,
    )
    e0 = log["y.euler_rad"][0]
    alt = np.abs(log["y.altitude_m"] - log["y.altitude_m"][0]).max()
    ang = np.degrees(np.abs(log["y.euler_rad"] - e0).max(axis=0))
    it = np.asarray(log["status.iterations"])
    return (
        f"{alt:.2f} m | {np.abs(log['y.v_c_mps']).max():.2f} m/s | {ang[0]:.1f}, {ang[1]:.1f}, {ang[2]:.1f} deg "
        f"| {np.median(it):.0f} / {it.mean():.0f}"
    )


def main(argv=None) -> int:
    argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    ).parse_args(argv)
    vehicle = load_vehicle()
    tr = trim_hover(vehicle)
    x = tr.state()
    reset = dict(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], u=tr.u)
    shipped = load_params_file(f"{find_params_dir()}/sensors.yaml", SENSORS_SCHEMA) | {PREFIX + "enabled": True}
    triple = shipped | {PREFIX + k: v for k, v in THREE_TIMES.items()}
    print("| noise (every channel) | seed | altitude | v^C | roll, pitch, heading | OSQP iterations |")
    print("|---|---|---|---|---|---|")
    rows = [
        ("shipped", shipped, 0, None),
        ("shipped", shipped, 1, None),
        ("shipped", shipped, 2, None),
        ("shipped, hedge off (`hedge.max` 0)", shipped, 2, {"hedge.max": [0.0] * 6}),
        ("2-3x shipped", triple, 0, None),
        ("2-3x shipped", triple, 1, None),
        ("2-3x shipped, counterfactual law", triple, 0, COUNTERFACTUAL),
    ]
    for name, noise, seed, ctrl in rows:
        print(f"| {name} | {seed} | {hover(vehicle, reset, noise, seed, ctrl)} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
