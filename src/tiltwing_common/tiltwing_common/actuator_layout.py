"""Actuator vector layout shared by the flight dynamics and the controller (sec:config).

u = [T_1..T_8 (N), delta_w,1..2 (rad), delta_e,1..4 (rad), delta_ab (rad)], 15 entries.
Propellers 1-4 sit on the front wing from the left tip to the right tip, 5-8 on the rear wing.
Tilt 1 is the front wing, 2 the rear (0 = chord horizontal for cruise, pi/2 = hover).
Elevons: 1 front-left, 2 front-right, 3 rear-left, 4 rear-right; + trailing edge down.
"""

from __future__ import annotations

N_PROP, N_TILT, N_ELEVON = 8, 2, 4
THRUST = slice(0, 8)
TILT = slice(8, 10)
ELEVON = slice(10, 14)
AIRBRAKE = 14
N_U = 15

NAMES = (
    [f"thrust_{i + 1}" for i in range(N_PROP)]
    + [f"tilt_{i + 1}" for i in range(N_TILT)]
    + [f"elevon_{i + 1}" for i in range(N_ELEVON)]
    + ["airbrake"]
)
