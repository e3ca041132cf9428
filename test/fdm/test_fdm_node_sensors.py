"""Over DDS: the fdm node in lockstep with sensors on publishes /fdm/sensed_state beside
/fdm/state (same seq, same stamp), offset by the configured bias; a test node answering the
sensed state (as the controller does under tiltwing launch) drives the lockstep.

Tolerances: the sensed altitude is the true one plus the altitude bias to round-off (1e-9 m;
noise off); the sensed roll is the true one plus the roll bias to 1e-9 rad.
"""

import math

import pytest
from fdm_process import start_hover_fdm

pytestmark = pytest.mark.ros

N_STEPS = 50
BIAS_M, BIAS_DEG = 2.5, 1.0


def test_fdm_node_publishes_the_sensed_state_and_steps_on_its_answers(ros_proc, ros_node, params_dir, tmp_path):
    from tiltwing_common.state_convert import state_msg_to_outputs, u_to_actuator_msg
    from tiltwing_fdm.sensors import SENSORS_SCHEMA
    from tiltwing_fdm.trim import trim_hover
    from tiltwing_fdm.vehicle import load_vehicle
    from tiltwing_msgs.msg import ActuatorCommand, AircraftState

    # noise off, a bias on altitude and roll
    quiet = "\n".join(
        f"      {k.split('.', 1)[1]}: {[0.0] * 3 if isinstance(v, list) else 0.0}"
        for k, v in SENSORS_SCHEMA.defaults().items()
        if "sigma" in k
    )
    sensors = tmp_path / "sensors.yaml"
    sensors.write_text(
        "fdm:\n  ros__parameters:\n    sensors:\n      enabled: true\n"
        f"      altitude.bias_m: {BIAS_M}\n      attitude.bias_deg: [{BIAS_DEG}, 0.0, 0.0]\n{quiet}\n"
    )
    u_trim = trim_hover(load_vehicle(params_dir / "aircraft.yaml")).u
    fdm = start_hover_fdm(ros_proc, [params_dir / "aircraft.yaml", sensors])
    node = ros_node.node
    pub = node.create_publisher(ActuatorCommand, "/fcs/actuator_command", 10)
    true, sensed = {}, {}

    def on_true(msg):
        true.setdefault(msg.seq, (state_msg_to_outputs(msg), msg.header.stamp))

    def on_sensed(msg):
        if msg.seq not in sensed:
            sensed[msg.seq] = (state_msg_to_outputs(msg), msg.header.stamp)
        pub.publish(u_to_actuator_msg(u_trim, msg.header.stamp, msg.seq))  # answer the sensed seq

    node.create_subscription(AircraftState, "/fdm/state", on_true, 10)
    node.create_subscription(AircraftState, "/fdm/sensed_state", on_sensed, 10)
    ok = ros_node.spin_until(lambda: len(set(true) & set(sensed)) > N_STEPS, timeout_s=90.0)
    assert ok, f"lockstep on the sensed state stalled at {len(sensed)} states\n{fdm.output()[-3000:]}"
    assert fdm.wait_output("sensors on", timeout_s=5.0)
    both = sorted(set(true) & set(sensed))
    assert both[: N_STEPS + 1] == list(range(N_STEPS + 1))  # stepped on every answer, none skipped
    for k in both:
        (y, ys), (ty, ts) = (true[k][0], sensed[k][0]), (true[k][1], sensed[k][1])
        assert (ty.sec, ty.nanosec) == (ts.sec, ts.nanosec)
        assert ys.altitude_m - y.altitude_m == pytest.approx(BIAS_M, abs=1e-9)
        assert ys.euler_rad[0] - y.euler_rad[0] == pytest.approx(math.radians(BIAS_DEG), abs=1e-9)
        assert ys.actuators == pytest.approx(y.actuators)
