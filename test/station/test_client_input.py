"""What a station client may publish: the pilot-input topics only, parsed, rate-limited; every
other message dropped under its reason (tiltwing_station.client_input). Pure, no graph."""

import json

import pytest
from tiltwing_station.client_input import ClientInputGuard, HandWatch, hand_from_json, pilot_inputs

from force_feedback.hand import MODE_POSITION


class FakeClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


GOOD = json.dumps({"hand_on": True, "position": [0.5, -0.25, 0.0], "dh": 1}).encode()


def test_good_hand_is_parsed_into_the_hand_it_names():
    hand = hand_from_json(GOOD)
    assert hand.hand_on and hand.position == [0.5, -0.25, 0.0] and hand.dh == 1.0
    assert hand.mode == [MODE_POSITION] * 3  # position mode unless the client says otherwise


@pytest.mark.parametrize(
    "bad",
    [
        b"{not json",
        b"[1, 2]",
        b'{"hand_on": 1}',  # not a hand at all
        json.dumps({"hand_on": True, "position": [2.0, 0, 0]}).encode(),  # beyond full deflection
        json.dumps({"hand_on": True, "position": [float("nan"), 0, 0]}).encode(),
        json.dumps({"hand_on": True, "dh": 0.5}).encode(),  # the switch has three positions
        json.dumps({"hand_on": True, "mode": [0, 1, 2]}).encode(),
        json.dumps({"hand_on": True, "thrust": 1}).encode(),  # a field PilotHand does not have
    ],
)
def test_malformed_hand_is_dropped_as_parse(bad):
    g = ClientInputGuard()
    assert g.advertise(1, 7, "/pilot/hand", "json") is None
    assert g.accept(1, 7, bad) is None
    assert g.counts()["dropped"]["parse"] == 1 and g.counts()["accepted"] == 0


def test_unknown_or_forbidden_channels_are_dropped():
    g = ClientInputGuard()
    assert g.advertise(1, 1, "/fcs/actuator_command", "json")  # refused with a reason
    assert g.accept(1, 1, GOOD) is None  # a topic that is not pilot input
    assert g.accept(1, 99, GOOD) is None  # never advertised
    g.advertise(2, 1, "/pilot/hand", "json")
    assert g.accept(1, 1, GOOD) is None  # client 2's channel is not client 1's
    assert g.counts()["dropped"]["unknown_channel"] == 3
    g.advertise(1, 2, "/pilot/hand", "protobuf")
    assert g.accept(1, 2, GOOD) is None and g.counts()["dropped"]["encoding"] == 1


def test_in_a_namespace_the_inputs_are_the_resolved_names_only():
    """A station under /a1 (its names resolved by the node, here as rcl expands a relative name)
    takes /a1/pilot/hand and /a1/joy, each as its kind; the root-namespace names are another
    graph's topics and are refused like any other."""
    inputs = pilot_inputs(lambda name: "/a1/" + name)
    assert inputs == {"/a1/pilot/hand": "/pilot/hand", "/a1/joy": "/joy"}
    g = ClientInputGuard(inputs=inputs)
    assert g.advertise(1, 1, "/a1/pilot/hand", "json") is None
    assert g.advertise(1, 2, "/pilot/hand", "json")  # refused with a reason
    kind, hand = g.accept(1, 1, GOOD)
    assert kind == "/pilot/hand" and hand.position == [0.5, -0.25, 0.0]
    assert g.accept(1, 2, GOOD) is None and g.counts()["dropped"]["unknown_channel"] == 1
    g.advertise(1, 3, "/a1/joy", "json")
    assert g.accept(1, 3, json.dumps({"axes": [0.5], "buttons": [1]}).encode()) == ("/joy", ([0.5], [1]))


def test_rate_above_the_bucket_is_dropped_and_the_channel_recovers():
    clock = FakeClock()
    g = ClientInputGuard(rate_max_hz=100.0, burst=5, clock=clock)
    g.advertise(1, 1, "/pilot/hand", "json")
    got = [g.accept(1, 1, GOOD) is not None for _ in range(8)]  # 8 at one instant
    assert got == [True] * 5 + [False] * 3  # the burst, then dropped
    assert g.counts()["dropped"]["rate"] == 3
    clock.t += 0.02  # 2 tokens at 100 Hz
    assert [g.accept(1, 1, GOOD) is not None for _ in range(3)] == [True, True, False]


def test_too_large_is_dropped_before_parsing():
    g = ClientInputGuard(max_bytes=64)
    g.advertise(1, 1, "/joy", "json")
    big = json.dumps({"axes": [0.0] * 40, "buttons": []}).encode()
    assert len(big) > 64 and g.accept(1, 1, big) is None
    assert g.counts()["dropped"]["too_large"] == 1


def test_joy_is_parsed_for_the_joy_pilot():
    g = ClientInputGuard()
    g.advertise(1, 3, "/joy", "json")
    assert g.accept(1, 3, json.dumps({"axes": [0.1, -0.2], "buttons": [0, 1]}).encode()) == (
        "/joy",
        ([0.1, -0.2], [0, 1]),
    )
    assert g.accept(1, 3, json.dumps({"axes": [0.1], "buttons": [2]}).encode()) is None


def test_cdr_hand_round_trip():
    from force_feedback.hand import HandInput
    from pilot_interface.messages import hand_to_cdr

    g = ClientInputGuard()
    g.advertise(1, 1, "/pilot/hand", "cdr")
    data = hand_to_cdr(HandInput.holding(0.3, 0.0, -0.1, dh=-1.0), 1, 2)
    topic, hand = g.accept(1, 1, data)
    assert hand.position == pytest.approx([0.3, 0.0, -0.1]) and hand.dh == -1.0
    assert g.accept(1, 1, data[:20]) is None  # truncated CDR
    assert g.counts()["dropped"]["parse"] == 1


def test_hand_watch_takes_the_hand_off_when_the_client_is_silent():
    clock = FakeClock()
    w = HandWatch(0.3, clock=clock)
    assert not w.current().hand_on  # nothing sent yet: hand off
    w.update(hand_from_json(GOOD))
    clock.t += 0.29
    assert w.current().hand_on and w.current().dh == 1.0
    clock.t += 0.02  # past the timeout
    off = w.current()
    assert not off.hand_on and off.dh == 0.0  # hand off, heave at hold
