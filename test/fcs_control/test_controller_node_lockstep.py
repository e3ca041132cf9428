"""Two processes over DDS: the controller node and the fdm node in lockstep; the test process is
the command filter (one FcsCommand per state, stamped like the state). The aircraft holds hover
while it turns to a commanded heading, and the DDS graph flies the same trajectory as the
in-process runner (tiltwing_tools.sim_chain) given the same commands."""

import numpy as np
import pytest
from fdm_process import start_hover_fdm

pytestmark = pytest.mark.ros

N_STEPS = 300
PSI_D = np.radians(5.0)


def hover_command(t_s):
    from tiltwing_fcs.interfaces import FilterOutput

    return FilterOutput(t_s=t_s, euler_d_rad=np.array([0.0, 0.0, PSI_D if t_s >= 1.0 - 1e-9 else 0.0]))


def test_controller_and_fdm_nodes_hold_commanded_hover(ros_proc, ros_node, params_dir):
    from tiltwing_common.state_convert import state_msg_to_outputs
    from tiltwing_fcs.command_filter.convert import filter_output_to_msg
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState, ControllerStatus, FcsCommand
    from tiltwing_tools.sim_chain import run_closed_loop

    # controller first, with a long command wait, so that state 0 already gets its own command
    ctl = ros_proc(
        "tiltwing_fcs",
        "controller",
        "-p",
        "command_wait_s:=5.0",
        params=[params_dir / "controller.yaml", params_dir / "onboard_model.yaml"],
    )
    node = ros_node.node
    pub = node.create_publisher(FcsCommand, "/fcs/command", 10)
    assert ros_node.wait_for_subscribers(pub, 1, timeout_s=30.0), ctl.output()[-2000:]
    states, commands, statuses = {}, [], []

    def on_state(msg):
        if msg.seq in states:
            return
        states[msg.seq] = state_msg_to_outputs(msg)
        cmd = filter_output_to_msg(hover_command(states[msg.seq].t_s))
        cmd.header.stamp = msg.header.stamp
        pub.publish(cmd)

    node.create_subscription(AircraftState, "/fdm/state", on_state, 10)
    node.create_subscription(ActuatorCommand, "/fcs/actuator_command", lambda m: commands.append(m.state_seq), 10)
    node.create_subscription(ControllerStatus, "/fcs/status", statuses.append, 10)
    assert ros_node.wait_for_publishers("/fcs/actuator_command", 1, timeout_s=30.0)
    fdm = start_hover_fdm(ros_proc, [params_dir / "aircraft.yaml"])
    # should discovery still be late, the controller answers a state with its hold command
    # (equal to hover_command before t = 1 s) and the test sees the run from a later state k0
    ok = ros_node.spin_until(lambda: len(states) > N_STEPS, timeout_s=120.0)
    logs = fdm.output()[-2000:] + ctl.output()[-2000:]
    assert ok, f"lockstep stalled at {len(states)} states\n{logs}"
    k0 = min(states)
    assert sorted(states)[: N_STEPS + 1] == list(range(k0, k0 + N_STEPS + 1))
    # exactly one actuator command per state, from the first one this process received
    c0 = max(k0, min(commands)) + 1
    assert c0 < k0 + 90, f"first command seen for state {c0 - 1}"
    # commands and states come from different publishers, in any order: the last commands may
    # still be on their way (10 s: far above the machine's stalls; if short, the check below fails)
    ros_node.spin_until(lambda: set(range(c0, k0 + N_STEPS)) <= set(commands), timeout_s=10.0)
    seen = [s for s in commands if c0 <= s < k0 + N_STEPS]
    assert sorted(seen) == list(range(c0, k0 + N_STEPS)), logs
    last = states[k0 + N_STEPS]
    assert last.altitude_m == pytest.approx(50.0, abs=0.2)
    assert np.linalg.norm(last.v_n_mps) < 0.1
    assert np.all(np.abs(last.euler_rad[:2]) < np.radians(1.0))
    assert not last.on_ground
    assert statuses and all(s.solver_status == 0 for s in statuses)
    assert last.euler_rad[2] == pytest.approx(PSI_D, abs=np.radians(1.0))  # turned on the spot
    # The same run in process: the same trajectory within a band found by a perturbation study
    # of the runner itself. The two processes run the same code on the same commands, but OSQP's
    # warm start carries history (the node answered the states before k0 with its hold command,
    # and another CPU rounds differently), and the allocation is converged only to its tolerance
    # along the directions its objective barely weighs (CONTROLLER.md step 5): single thrusts may
    # differ by tens of newtons while forces, moments and the flight agree. So the band per
    # quantity is 4x the largest difference between the nominal runner and runners with (a) the
    # start perturbed by 1e-9 m and m/s, (b) the solver cold-started every 50 and every 7 steps
    # (histories no less different than the node's); compared: position, attitude, the thrusts'
    # sum and the wing tilts, not single thrusts.
    assert k0 < 90
    vehicle = load_vehicle(params_dir / "aircraft.yaml")
    tr = trim_hover(vehicle)
    from tiltwing_common.params import load_params_file
    from tiltwing_fcs.allocation import Allocator
    from tiltwing_fcs.controller import CONTROLLER_SCHEMA, Controller
    from tiltwing_fcs.onboard_model import OnboardModel

    ctl_params = load_params_file(params_dir / "controller.yaml", CONTROLLER_SCHEMA)  # as the node

    def runner(eps=0.0, cold_every=0):
        ctl = Controller(OnboardModel.from_file(params_dir / "onboard_model.yaml"), ctl_params, 0.01)  # as the node
        n = [0]

        def commander(t, y):
            n[0] += 1
            if cold_every and n[0] % cold_every == 0:
                ctl.alloc = Allocator(ctl.alloc.cfg, ctl.alloc.dt)
            return hover_command(t)

        log = run_closed_loop(
            commander,
            (k0 + N_STEPS) * 0.01,
            vehicle=vehicle,
            controller=ctl,
            reset=dict(r_n_m=(eps, eps, -50.0 + eps), v_b_mps=(eps, eps, eps), u=tr.u),
        )
        return {
            "r_n": log["y.r_n_m"],
            "euler": log["y.euler_rad"],
            "seq": log["y.seq"],
            "thrust_sum": log["u_actual"][:, :8].sum(axis=1),
            "tilt": log["u_actual"][:, 8:10],
        }

    nominal = runner()
    variants = [runner(eps=1e-9), runner(cold_every=50), runner(cold_every=7)]
    steps = list(range(k0 + 50, k0 + N_STEPS))
    band = {
        key: 4.0 * max(float(np.max(np.abs(v[key][steps] - nominal[key][steps]))) for v in variants) + 1e-9
        for key in ("r_n", "euler", "thrust_sum", "tilt")
    }
    worst = {key: 0.0 for key in band}
    for k in steps:
        assert nominal["seq"][k] == k
        got = {
            "r_n": states[k].r_n_m,
            "euler": states[k].euler_rad,
            "thrust_sum": float(np.sum(states[k].actuators[:8])),
            "tilt": states[k].actuators[8:10],
        }
        for key in band:
            worst[key] = max(worst[key], float(np.max(np.abs(np.asarray(got[key]) - nominal[key][k]))))
    assert all(worst[key] <= band[key] for key in band), f"graph against runner {worst}, bands {band}"
