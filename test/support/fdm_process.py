"""The fdm node as the lockstep node tests start it: lockstep mode, airborne at 50 m above the
origin (r^N_z = -50 m) on the hover trim actuators, parameter files as given."""

from __future__ import annotations

HOVER_50M_ARGS = (
    "-p",
    "mode:=lockstep",
    "-p",
    "init.on_ground:=false",
    "-p",
    "init.r_n_m:=[0.0, 0.0, -50.0]",
    "-p",
    "init.u:=hover_trim",
)


def start_hover_fdm(ros_proc, params):
    """ros_proc (the conftest factory) starting tiltwing_fdm/fdm with HOVER_50M_ARGS and ``params``
    (parameter files, aircraft.yaml first); returns its NodeProcess."""
    return ros_proc("tiltwing_fdm", "fdm", *HOVER_50M_ARGS, params=list(params))
