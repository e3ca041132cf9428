"""The in-process chain's logged trajectory (tiltwing_tools.sim_chain.run_closed_loop): the loop
logs the model's outputs as the one array per step its vectors are views of (and the sensed
outputs likewise); the trajectory must be the one the field-by-field log gives, column for column.

The two runs compared here are the same chain built twice in one process, one with the plant as
it is and one behind a plain proxy object (which the loop logs field by field): the same
arithmetic in the same order, so every column is compared exactly (names, order, dtype, shape,
values), with the sensors off and on, in turbulence.
"""

import gc
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_common.params import find_params_dir
from tiltwing_fdm.sensors import sensors_or_none
from tiltwing_tools.sim_chain import ChainParams, build_chain, run_closed_loop


class _Proxy:
    """Every attribute of the wrapped model; not a TiltwingModel (the loop's field-by-field log)."""

    def __init__(self, model):
        object.__setattr__(self, "_m", model)

    def __getattr__(self, name):
        return getattr(self._m, name)


def _fly(params, proxy: bool) -> dict:
    pilot = ScriptedPilot(load_mission(Path(find_params_dir()) / "missions" / "paper_mission.yaml"))
    commander, controller, model = build_chain(pilot, params)
    return run_closed_loop(
        commander,
        4.0,
        controller=controller,
        model=_Proxy(model) if proxy else model,
        sensors=sensors_or_none(params.sensors, 0.01),
    )


@pytest.mark.parametrize("sensors", [False, True])
def test_array_log_equals_the_field_by_field_log(sensors):
    params = ChainParams.from_dir()
    params.environment = {**params.environment, "wind.speed_mps": 4.0, "turbulence.intensity": "moderate"}
    if sensors:
        params.sensors = {**params.sensors, "sensors.enabled": True}
    a, b = _fly(params, False), _fly(params, True)
    assert list(a) == list(b)
    assert any(k.startswith("sensed.") for k in a) == sensors
    for k in a:
        if k == "status.solve_time_s":  # the solver's wall time
            continue
        if isinstance(b[k], list):
            assert a[k] == b[k], k
            continue
        assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape, k
        assert np.array_equal(a[k], b[k]), k
    assert len(a["t"]) == 400 and a["y.on_ground"].dtype == bool


_NO_CYCLE_SCRIPT = """
import gc
import subprocess
import sys
from pathlib import Path
from pilot_interface.mission_script import ScriptedPilot, load_mission
from tiltwing_common.params import find_params_dir
from tiltwing_fdm.sensors import sensors_or_none
from tiltwing_tools.sim_chain import ChainParams, build_chain, run_closed_loop
params = ChainParams.from_dir()
params.environment = {**params.environment, "wind.speed_mps": 4.0, "turbulence.intensity": "moderate"}
params.sensors = {**params.sensors, "sensors.enabled": True}
pilot = ScriptedPilot(load_mission(Path(find_params_dir()) / "missions" / "paper_mission.yaml"))
commander, controller, model = build_chain(pilot, params)
sensors = sensors_or_none(params.sensors, 0.01)
gc.collect()
traj = run_closed_loop(commander, 3.0, controller=controller, model=model, sensors=sensors)
assert gc.isenabled()
del traj
print("unreachable", gc.collect())
"""


def test_the_loop_makes_no_reference_cycle_and_restores_the_collector():
    """run_closed_loop pauses the cyclic garbage collector for the run (sim_chain): that is only
    sound while the chain makes no reference cycle, or a long run would keep its cyclic garbage
    until the end. A piloted run in turbulence with the sensors on leaves nothing for the
    collector (everything it allocated is freed by reference counting). Counted in a fresh
    interpreter: in the test process other threads (the ROS tests' executors) make cyclic garbage
    of their own meanwhile. The collector is on again afterwards, also when the run ends in an
    error."""
    out = subprocess.run([sys.executable, "-c", _NO_CYCLE_SCRIPT], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.split()[-2:] == ["unreachable", "0"], out.stdout  # the loop made a reference cycle

    params = ChainParams.from_dir()
    pilot = ScriptedPilot(load_mission(Path(find_params_dir()) / "missions" / "paper_mission.yaml"))
    commander, controller, model = build_chain(pilot, params)

    def failing(t_s, y, truth=None):
        raise RuntimeError("commander failed")

    assert gc.isenabled()
    with pytest.raises(RuntimeError, match="commander failed"):
        run_closed_loop(failing, 1.0, controller=controller, model=model)
    assert gc.isenabled()
