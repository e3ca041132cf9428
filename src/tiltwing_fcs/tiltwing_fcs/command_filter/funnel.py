"""Height-above-terrain funnel (sec:pilotcontrol, HAT funnel, fig:3dfunnel).

eta(h_HAT) = ([h_HAT / h_f]_0^1)^2: 0 on the ground, 1 at and above the funnel height h_f (m).
The same shape scales the sink rate while decelerating (altitude command filter), with an
acceleration (m/s^2) in place of the height.
"""

from __future__ import annotations


def clip01(x: float) -> float:
    """[x]_0^1: x clipped to [0, 1]."""
    return min(1.0, max(0.0, x))


def funnel_eta(x: float, x_f: float) -> float:
    """eta = ([x / x_f]_0^1)^2, in [0, 1]; x_f > 0 is the funnel height (or normaliser)."""
    return clip01(x / x_f) ** 2
