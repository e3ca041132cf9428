"""The flight controller's onboard model (tiltwing_fcs.onboard_model) is its own: built from
params/onboard_model.yaml, equal to the plant's aircraft.yaml by default, and a value changed there
reaches the controller and not the plant, in process and in the controller node over DDS. A
malformed onboard parameter stops the node with a message naming file, key and allowed range."""

import shutil
import time

import numpy as np
import pytest
import yaml
from tiltwing_model.vehicle import VEHICLE_PARAMS

from tiltwing_common.params import ParamError, load_params_file, read_params_section
from tiltwing_fcs.onboard_model import MISMATCH, ONBOARD_MODEL_SCHEMA, PREFIX, OnboardModel
from tiltwing_fdm.model import forces_moments
from tiltwing_fdm.trim import trim_cruise, trim_hover
from tiltwing_fdm.vehicle import FDM_SCHEMA, load_vehicle
from tiltwing_tools.sim_chain import ChainParams, build_chain


def _with_onboard(params_dir, tmp_path, **changes):
    """A copy of params/ whose onboard_model.yaml has the ``model.`` values ``changes`` (flat
    vehicle names) set; aircraft.yaml and the rest unchanged."""
    d = tmp_path / "params"
    shutil.copytree(params_dir, d)
    doc = yaml.safe_load((d / "onboard_model.yaml").read_text())
    for name, value in changes.items():
        node = doc["controller"]["ros__parameters"]["model"]
        *path, leaf = name.split(".")
        for part in path:
            node = node[part]
        node[leaf] = value
    (d / "onboard_model.yaml").write_text(yaml.safe_dump(doc))
    return d


def test_onboard_file_holds_every_vehicle_value_of_the_plant(params_dir):
    """Every vehicle number is set in the onboard file (none falls back to a schema default) and
    equals the plant's in aircraft.yaml: the two differ only where someone makes them differ."""
    raw = read_params_section(params_dir / "onboard_model.yaml", "controller")
    names = [p.name for p in VEHICLE_PARAMS]
    assert sorted(k for k in raw if not k.startswith(MISMATCH)) == sorted(PREFIX + n for n in names)
    assert sorted(k for k in raw if k.startswith(MISMATCH)) == sorted(
        p.name for p in ONBOARD_MODEL_SCHEMA if p.name.startswith(MISMATCH)
    )  # every mismatch factor written out (neutral: test_onboard_mismatch.py)
    onboard = load_params_file(params_dir / "onboard_model.yaml", ONBOARD_MODEL_SCHEMA)
    plant = load_params_file(params_dir / "aircraft.yaml", FDM_SCHEMA)
    differ = {n: (onboard[PREFIX + n], plant[n]) for n in names if onboard[PREFIX + n] != plant[n]}
    assert differ == {}


def test_a_mass_factor_in_the_onboard_file_reaches_the_controller_and_not_the_plant(params_dir, tmp_path):
    """In the in-process chain, onboard mass x1.1 and thrust limit x0.9: the controller's model has
    them, the plant keeps aircraft.yaml's; the two hold no common model object."""
    plant_veh = load_vehicle(params_dir / "aircraft.yaml")
    m0, t0 = plant_veh.mass_kg, plant_veh["act.thrust_max_n"]
    d = _with_onboard(params_dir, tmp_path, **{"mass_kg": 1.1 * m0, "act.thrust_max_n": 0.9 * t0})
    _, controller, plant = build_chain(pilot=None, params=ChainParams.from_dir(d))
    assert controller.m == pytest.approx(1.1 * m0, rel=1e-12)
    assert plant.rb.m == pytest.approx(m0, rel=1e-12)
    assert float(np.max(controller.u_hi[:8])) == pytest.approx(0.9 * t0, rel=1e-12)
    assert float(np.max(plant.act.hi[:8])) == pytest.approx(t0, rel=1e-12)
    assert controller.model.vehicle is not plant.vehicle
    assert controller.model._fm is not plant.fm


def test_an_aero_factor_changes_the_onboard_effectiveness_and_not_the_plant_loads(params_dir, tmp_path):
    """Onboard reaction torque per thrust x2: the thrust columns of B change by the extra reaction
    torque alone, while the plant's loads at the same state stay those of aircraft.yaml. Propeller i
    of spin s_i reacts with -s_i k_Q T_i along its thrust axis x_W = (cos d, 0, -sin d) in B (tilt d),
    so k_Q enters B only there: delta (d m_x / d T_i) = -s_i dk_Q cos d, delta (d m_z / d T_i) =
    s_i dk_Q sin d, forces and m_y unchanged."""
    plant_veh = load_vehicle(params_dir / "aircraft.yaml")
    k_q = plant_veh["prop.torque_per_thrust_m"]
    d = _with_onboard(params_dir, tmp_path, **{"prop.torque_per_thrust_m": 2.0 * k_q})
    _, controller, plant = build_chain(pilot=None, params=ChainParams.from_dir(d))
    tr = trim_cruise(plant_veh, 30.0)  # a transition state: both tilt components present
    x, u = tr.state(), tr.u
    _, B_onboard = controller.model.effectiveness(x, u)
    _, B_plant = OnboardModel(plant_veh).effectiveness(x, u)
    spin = np.array(plant_veh["prop.spin"], dtype=float)
    tilt = np.where(np.arange(8) < 4, u[8], u[9])
    dB = B_onboard - B_plant
    # 1e-9 per N: rounding of sums of loads of order 1e3 N m
    assert np.allclose(dB[2, :8], -spin * k_q * np.cos(tilt), rtol=0.0, atol=1e-9)
    assert np.allclose(dB[4, :8], spin * k_q * np.sin(tilt), rtol=0.0, atol=1e-9)
    assert np.allclose(dB[[0, 1, 3], :], 0.0, rtol=0.0, atol=1e-9)
    assert np.allclose(dB[:, 8:], 0.0, rtol=0.0, atol=1e-6)  # tilts: through T_i, 1e-6 per rad
    assert np.max(np.abs(dB[4, :8])) > 1e-3  # and the change is there
    # the plant's loads are those of a vehicle from aircraft.yaml alone (1e-9 N m: rounding)
    m_plant = forces_moments(x, u, plant.vehicle)[1]
    m_ref = forces_moments(x, u, load_vehicle(params_dir / "aircraft.yaml"))[1]
    assert np.allclose(m_plant, m_ref, rtol=0.0, atol=1e-9)


def test_malformed_onboard_value_is_refused_naming_file_key_and_range(params_dir, tmp_path):
    d = _with_onboard(params_dir, tmp_path, **{"mass_kg": 99999.0})
    with pytest.raises(ParamError) as err:
        OnboardModel.from_file(d / "onboard_model.yaml")
    msg = str(err.value)
    assert str(d / "onboard_model.yaml") in msg and "model.mass_kg" in msg and "out of range" in msg
    assert "[100, 5000] kg" in msg


def test_launch_gives_the_controller_the_files_of_params_dir(tmp_path):
    """`tiltwing launch --params-dir D`: the controller node gets D's controller and onboard-model
    files (not the workspace's), as the fdm gets D's aircraft.yaml."""
    import argparse

    from tiltwing_tools.launch import add_arguments, graph_specs

    p = argparse.ArgumentParser()
    add_arguments(p)
    d = tmp_path / "D"
    opts = p.parse_args(["--params-dir", str(d), "--no-record"])
    specs = {s.name: s for s in graph_specs(opts, d, tmp_path / "run")}
    assert [str(f) for f in specs["controller"].params] == [str(d / "controller.yaml"), str(d / "onboard_model.yaml")]
    assert [str(f) for f in specs["fdm"].params] == [str(d / "aircraft.yaml")]


@pytest.mark.ros
def test_controller_node_refuses_a_malformed_onboard_parameter(ros_proc, params_dir, tmp_path):
    d = _with_onboard(params_dir, tmp_path, **{"inertia.jyy_kgm2": -5.0})
    path = d / "onboard_model.yaml"
    proc = ros_proc("tiltwing_fcs", "controller", params=[d / "controller.yaml", path])
    status = proc.wait_exit(timeout_s=60)
    out = proc.output()
    assert status != 0, out
    assert str(path) in out and "model.inertia.jyy_kgm2" in out and "out of range" in out, out
    assert "Traceback" not in out, out


@pytest.mark.ros
def test_controller_node_flies_with_the_onboard_file_it_is_given(ros_proc, ros_node, params_dir, tmp_path):
    """Over DDS: the controller node given an onboard thrust limit of 600 N and a hover state whose
    trim needs about 920 N per propeller answers as an in-process Controller with that onboard
    model does (thrusts on their way down to the limit at the thrust rate limit), not as one with
    the plant's 1250 N; with the shipped file it answers as the plant's model does."""
    from builtin_interfaces.msg import Time

    from tiltwing_common.state_convert import outputs_to_state_msg
    from tiltwing_fcs.command_filter.convert import filter_output_to_msg
    from tiltwing_fcs.controller import CONTROLLER_SCHEMA, Controller
    from tiltwing_fcs.lockstep import hold_command
    from tiltwing_fdm.model import TiltwingModel
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState, FcsCommand

    veh = load_vehicle(params_dir / "aircraft.yaml")
    tr = trim_hover(veh, 50.0)
    model = TiltwingModel(veh, 0.01)
    x = tr.state()
    model.reset(r_n_m=x[:3], euler_rad=x[3:6], v_b_mps=x[6:9], omega_b_radps=x[9:12], u=tr.u)
    out = model.outputs()
    assert float(np.min(tr.u[:8])) > 800.0  # the state needs more than the onboard limit
    node = ros_node.node
    pub_state = node.create_publisher(AircraftState, "/fdm/state", 10)
    pub_cmd = node.create_publisher(FcsCommand, "/fcs/command", 10)
    answers = []
    node.create_subscription(ActuatorCommand, "/fcs/actuator_command", answers.append, 10)

    def expected(d):
        ctl = Controller(
            OnboardModel.from_file(d / "onboard_model.yaml"),
            load_params_file(d / "controller.yaml", CONTROLLER_SCHEMA),
            0.01,
        )
        ctl.reset(out)
        return ctl.step(hold_command(out), out)[0][:8]

    def node_thrusts(d):
        answers.clear()
        ctl = ros_proc(
            "tiltwing_fcs",
            "controller",
            "-p",
            "command_wait_s:=5.0",
            params=[d / "controller.yaml", d / "onboard_model.yaml"],
        )
        assert ros_node.wait_for_subscribers(pub_state, 1, timeout_s=30.0), ctl.output()[-2000:]
        assert ros_node.wait_for_subscribers(pub_cmd, 1, timeout_s=30.0), ctl.output()[-2000:]
        assert ros_node.wait_for_publishers("/fcs/actuator_command", 1, timeout_s=30.0)
        stamp = Time(sec=0, nanosec=0)
        cmd = filter_output_to_msg(hold_command(out))
        cmd.header.stamp = stamp
        # resent until answered: a sample is lost if a writer has not matched its reader yet (in
        # either direction), and the controller answers a repeated state with the same cached answer
        end = time.monotonic() + 30.0  # as the discovery waits above
        while not answers and time.monotonic() < end:
            pub_cmd.publish(cmd)
            pub_state.publish(outputs_to_state_msg(out, stamp))
            ros_node.spin_until(lambda: len(answers) > 0, timeout_s=0.5)  # the resend period
        assert answers, ctl.output()[-2000:]
        ctl.stop()
        # unmatched before the next controller starts, else the waits above pass at once on this
        # one's readers; 30 s: a lost removal lingers for the lease (about 20 s). The spinning also
        # takes any late answer of this controller before the next run clears the list
        gone = lambda: pub_state.get_subscription_count() == 0 and pub_cmd.get_subscription_count() == 0
        assert ros_node.spin_until(gone, timeout_s=30.0), "the stopped controller is still matched"
        return np.array(answers[0].thrust_n, dtype=float)

    limited_dir = _with_onboard(params_dir, tmp_path, **{"act.thrust_max_n": 600.0})
    want_limited, want_shipped = expected(limited_dir), expected(params_dir)
    # the two models' answers differ by the thrust rate limit times the step (5000 N/s * 0.01 s)
    assert float(np.min(want_shipped - want_limited)) > 40.0
    # node against in-process: the same inputs and code; 1 N covers the solver's tolerances
    assert np.allclose(node_thrusts(limited_dir), want_limited, rtol=0.0, atol=1.0)
    assert np.allclose(node_thrusts(params_dir), want_shipped, rtol=0.0, atol=1.0)
