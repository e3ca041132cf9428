"""`tiltwing plot` and `tiltwing refly` read the bag of a namespaced graph (`tiltwing launch
--namespace a1`: its topics are /a1/fdm/state, /a1/pilot/hand, ...): the namespace is found from
the bag's channels, the series are the values written, and a bag with the states of two
namespaces asks for one. The bags are written here with the graph's message definitions (the
schemas a recorder stores), so no graph has to run."""

from pathlib import Path

import pytest

PARAMS = Path(__file__).resolve().parents[2] / "params"
H_M = [0.0, 1.5, 3.0, 4.5, 6.0]  # altitude per state, m (distinct, so a mix-up would show)


def _write_bag(path: Path, namespaces: list[str]) -> Path:
    from mcap.writer import Writer
    from rclpy.serialization import serialize_message

    from tiltwing_msgs.msg import AircraftState, PilotHand
    from tiltwing_tools.msg_definitions import full_definition

    with open(path, "wb") as f:
        w = Writer(f)
        w.start("ros2", "test")
        channels = {}
        for ns in namespaces:
            for topic, cls, name in (
                ("/fdm/state", AircraftState, "tiltwing_msgs/msg/AircraftState"),
                ("/pilot/hand", PilotHand, "tiltwing_msgs/msg/PilotHand"),
            ):
                sid = w.register_schema(name, "ros2msg", full_definition(name).encode())
                channels[ns + topic] = (w.register_channel(ns + topic, "cdr", sid), cls)
        for i, h in enumerate(H_M):
            t_ns = i * 10_000_000  # 100 Hz
            for ns in namespaces:
                s = AircraftState()
                s.header.stamp.sec, s.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
                s.altitude_m, s.r_n_m.z, s.seq = h, -h, i
                hand = PilotHand()
                hand.header.stamp = s.header.stamp
                hand.hand_on, hand.mode, hand.position, hand.dh = True, [1, 1, 1], [0.25, 0.0, 0.0], 0.0
                for topic, msg in (("/fdm/state", s), ("/pilot/hand", hand)):
                    cid, _ = channels[ns + topic]
                    w.add_message(cid, log_time=t_ns, data=serialize_message(msg), publish_time=t_ns)
        w.finish()
    return path


@pytest.mark.ros
def test_a_namespaced_bag_is_read_under_its_namespace(tmp_path):
    from tiltwing_eval.mission_series import bag_namespace, series_from_bag
    from tiltwing_tools.refly import read_hand_recording, state_rate_hz

    bag = _write_bag(tmp_path / "bag_0.mcap", ["/a1"])
    assert bag_namespace(bag) == "/a1"
    s = series_from_bag(bag)
    assert list(s["state.h"]) == pytest.approx(H_M)
    assert state_rate_hz(s) == pytest.approx(100.0)
    hands = read_hand_recording(bag)
    assert len(hands) == len(H_M) and hands.t_s[-1] == pytest.approx(0.04)
    # the root-namespace names hold nothing here
    assert series_from_bag(bag, namespace="")["state.t_s"].size == 0


@pytest.mark.ros
def test_a_bag_of_two_namespaces_asks_for_one(tmp_path):
    from tiltwing_eval.mission_series import bag_namespace, series_from_bag

    bag = _write_bag(tmp_path / "bag_0.mcap", ["/a1", "/a2"])
    with pytest.raises(ValueError, match="several namespaces"):
        bag_namespace(bag)
    assert list(series_from_bag(bag, namespace="a2")["state.h"]) == pytest.approx(H_M)


@pytest.mark.ros
def test_plot_command_draws_a_namespaced_bag(tmp_path):
    from tiltwing_tools import plot

    bag = _write_bag(tmp_path / "bag_0.mcap", ["/a1"])
    assert plot.main([str(bag), "-o", str(tmp_path / "m.png")]) == 0
    assert (tmp_path / "m.png").stat().st_size > 0
