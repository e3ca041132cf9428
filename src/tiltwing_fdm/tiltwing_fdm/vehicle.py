"""The plant's parameters: the vehicle (tiltwing_model.vehicle) and the fdm node's run parameters.

VEHICLE_PARAMS (tiltwing_model.vehicle) declares every vehicle number, RUN_SCHEMA the fdm node's
run parameters (mode, rate, initial condition). Both live in the ``fdm`` section of
``params/aircraft.yaml``; FDM_SCHEMA is their union, the node's full parameter set.
:func:`load_vehicle` reads and validates that file and returns the plant's Vehicle.
"""

from __future__ import annotations

import math
import os

from tiltwing_model.vehicle import Vehicle, vehicle_from_params, vehicle_schema

from tiltwing_common.params import Param, Schema, find_params_dir, load_params_file

P = Param
_RUN_PARAMS = [
    P(
        "mode",
        "realtime",
        unit="",
        doc="'realtime' (wall-clock paced) or 'lockstep' (step on the command for the last state)",
        choices=("realtime", "lockstep"),
    ),
    P("rate_hz", 100.0, 10.0, 1000.0, "Hz", "integration and publication rate"),
    P(
        "lockstep_timeout_s",
        1.0,
        0.01,
        60.0,
        "s",
        "wall time to wait for the matching command before stepping with the last one",
    ),
    P(
        "realtime_priority",
        10,
        0,
        99,
        "",
        "realtime mode: SCHED_FIFO priority of the fdm's thread (and the executor threads it starts) "
        "where the OS permits it (root, CAP_SYS_NICE or RLIMIT_RTPRIO), so that its ticks never wait "
        "behind the processes its states wake (docs/performance.md); 0 = the normal time-sharing scheduler",
    ),
    P(
        "lockstep_wait_for",
        "",
        doc="lockstep: comma-separated node names (e.g. 'recorder') that must subscribe "
        "fdm/state, or 'topic>node' entries for another topic (an FCS node reading "
        "fdm/sensed_state), before the first state is published, so that they miss nothing "
        "(tiltwing_common.lockstep rule 6); '' = publish state 0 at once",
    ),
    P(
        "init.r_n_m",
        [0.0, 0.0, 0.0],
        -1e5,
        1e5,
        "m",
        "initial position in N; z is ignored when init.on_ground",
        length=3,
    ),
    P("init.euler_rad", [0.0, 0.0, 0.0], -math.pi, math.pi, "rad", "initial roll, pitch, yaw", length=3),
    P("init.v_b_mps", [0.0, 0.0, 0.0], -100.0, 100.0, "m/s", "initial body velocity", length=3),
    P("init.omega_b_radps", [0.0, 0.0, 0.0], -5.0, 5.0, "rad/s", "initial body rate", length=3),
    P("init.on_ground", True, doc="start resting on the gear (height from the static gear deflection)"),
    P(
        "init.u",
        "idle",
        doc="initial actuators: 'idle' (on-ground idle) or 'hover_trim'",
        choices=("idle", "hover_trim"),
    ),
]
RUN_SCHEMA = Schema("fdm", _RUN_PARAMS)
FDM_SCHEMA = Schema("fdm", vehicle_schema("fdm").params + _RUN_PARAMS)


def default_params_path() -> str:
    """params/aircraft.yaml of the workspace (tiltwing_common.params.find_params_dir)."""
    return os.path.join(find_params_dir(), "aircraft.yaml")


def load_vehicle(path: str | os.PathLike | None = None) -> Vehicle:
    """Vehicle from the ``fdm`` section of a ROS parameter file (default params/aircraft.yaml).

    Every key is validated against FDM_SCHEMA; raises tiltwing_common.params.ParamError naming file,
    key and allowed range.
    """
    values = load_params_file(default_params_path() if path is None else path, FDM_SCHEMA)
    return vehicle_from_params(values)
