"""The shipped Foxglove layout (foxglove/tiltwing-layout.json) plots fields that exist: every
message path of its panels names a graph topic and a field chain of that topic's message type
(the rosidl classes), so the same layout shows the live bridge and a recorded bag."""

import json
import re
from pathlib import Path

import pytest

LAYOUT = Path(__file__).resolve().parents[2] / "foxglove" / "tiltwing-layout.json"
TOPIC_TYPES = {
    "/fdm/state": "tiltwing_msgs/AircraftState",
    "/fcs/command": "tiltwing_msgs/FcsCommand",
    "/fcs/status": "tiltwing_msgs/ControllerStatus",
    "/pilot/stick": "tiltwing_msgs/Inceptor",
    "/pilot/hand": "tiltwing_msgs/PilotHand",
    "/force_feedback/cue": "tiltwing_msgs/ForceFeedbackCue",
}


def _paths(layout: dict) -> list[str]:
    out = []
    for panel, cfg in layout["configById"].items():
        if panel.startswith(("Plot!", "StateTransitions!")):
            out += [p["value"] for p in cfg["paths"]]
        elif panel.startswith("RawMessages!"):
            out.append(cfg["topicPath"])
    return out


def _resolve(path: str) -> None:
    from tiltwing_tools.topic_tools import import_message_class

    topic, _, fields = path.partition(".")
    assert topic in TOPIC_TYPES, f"{path}: {topic} is not a graph topic the layout knows"
    cls = import_message_class(TOPIC_TYPES[topic])
    for name in [f for f in fields.split(".") if f and not f.startswith("@")]:  # @degrees: a modifier
        assert cls is not None, f"{path}: {name!r} after a primitive field"
        base = re.sub(r"\[\d+\]$", "", name)
        types = cls.get_fields_and_field_types()
        assert base in types, f"{path}: {cls.__name__} has no field {base!r}"
        t = re.sub(r"\[\d*\]$|<.*$", "", types[base])
        cls = import_message_class(t) if "/" in t else None


def test_every_plotted_path_names_a_field_of_its_topic():
    layout = json.loads(LAYOUT.read_text())
    paths = _paths(layout)
    assert len(paths) > 20
    for p in paths:
        _resolve(p)


def test_the_self_check_catches_a_wrong_field():
    with pytest.raises(AssertionError):
        _resolve("/fdm/state.v_c_mps.q")
    with pytest.raises(AssertionError):
        _resolve("/fdm/stat.altitude_m")
    with pytest.raises(AssertionError):
        _resolve("/fdm/state.altitude_m.x")
