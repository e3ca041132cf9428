"""The ros2cli-style options of ``tiltwing topic`` and ``tiltwing bag`` that could be read
wrong, without ROS: record selection (names, patterns, regexes), play selection and remaps,
pause and resume of the play pacing, echo's TYPE against the older FIELD positional."""

import argparse

import pytest

from tiltwing_common.params import ParamError
from tiltwing_tools.bag_info import BagError
from tiltwing_tools.recorder_node import SCHEMA, build_parser, overrides_from, topic_wanted
from tiltwing_tools.replay import Pacer, parse_remaps, select_topics
from tiltwing_tools.replay import build_parser as play_parser
from tiltwing_tools.topic_tools import echo_type_and_field

GRAPH = [
    "/clock",
    "/fdm/state",
    "/fdm/odom",
    "/fcs/command",
    "/fcs/status",
    "/pilot/stick",
    "/parameter_events",
    "/rosout",
]


def recorded(*argv):
    p = dict(SCHEMA.resolve({}))
    p.update(overrides_from(build_parser(argparse.ArgumentParser()).parse_args(list(argv))))
    return [t for t in GRAPH if topic_wanted(t, p)], p


def test_record_selection_by_names_all_and_regexes():
    assert recorded()[0] == [t for t in GRAPH if t != "/parameter_events"]  # default: all
    assert recorded("-a")[0] == recorded()[0]
    assert recorded("--topics", "/fdm/state", "/clock")[0] == ["/clock", "/fdm/state"]
    assert recorded("/fdm/state")[0] == ["/fdm/state"]
    # -x is a regular expression matched anywhere in the name, as rosbag2's
    assert recorded("-a", "-x", "/fdm/.*|^/clock$")[0] == ["/fcs/command", "/fcs/status", "/pilot/stick", "/rosout"]
    assert recorded("-a", "-x", "status")[0] == [t for t in recorded()[0] if t != "/fcs/status"]
    assert recorded("-e", "^/fcs/")[0] == ["/fcs/command", "/fcs/status"]  # --regex alone
    assert recorded("/clock", "-e", "stick$")[0] == ["/clock", "/pilot/stick"]
    assert recorded("--exclude-topics", "/rosout")[0] == [t for t in recorded()[0] if t != "/rosout"]
    assert recorded("-s", "mcap", "--use-sim-time")[1]["use_sim_time"] is True
    with pytest.raises(ParamError, match="not a regular expression"):
        recorded("-x", "/fdm/(")
    with pytest.raises(SystemExit):
        recorded("-s", "sqlite3")  # MCAP is the only storage


def test_play_selection_and_remap():
    assert select_topics(GRAPH, exclude_regex="^/fdm/|rosout") == [
        "/clock",
        "/fcs/command",
        "/fcs/status",
        "/pilot/stick",
        "/parameter_events",
    ]
    assert select_topics(GRAPH, topics=["/fdm/state", "/clock"], exclude_topics=["/clock"]) == ["/fdm/state"]
    assert select_topics(GRAPH, regex="^/fcs/", topics=["/clock"]) == ["/clock", "/fcs/command", "/fcs/status"]
    with pytest.raises(BagError, match="no topic /nope"):
        select_topics(GRAPH, topics=["/nope"])
    assert parse_remaps(["/fdm/state:=/old/state", "/a:=/b"]) == {"/fdm/state": "/old/state", "/a": "/b"}
    with pytest.raises(ValueError, match="FROM:=TO"):
        parse_remaps(["/fdm/state=/old"])
    opts = play_parser().parse_args(["bag", "--clock"])
    assert opts.clock == 40.0  # rosbag2's default rate
    assert play_parser().parse_args(["bag"]).clock == 0.0  # off unless asked
    assert play_parser().parse_args(["bag", "-p", "-m", "/a:=/b"]).start_paused


def test_paused_start_holds_bag_time_and_resume_continues_from_it():
    p = Pacer(start_ns=5_000_000_000, rate=2.0, wall_s=100.0, paused=True)
    assert p.bag_now(130.0) == 5_000_000_000 and p.wall_of(5_000_000_001) == float("inf")
    assert p.resume(140.0) and not p.resume(141.0)
    assert p.bag_now(141.0) == 7_000_000_000  # 1 s wall at rate 2
    assert p.wall_of(9_000_000_000) == pytest.approx(142.0)
    assert p.pause(141.5) and p.bag_now(200.0) == 8_000_000_000  # stands while paused
    p.resume(300.0)
    assert p.bag_now(300.5) == 9_000_000_000


def test_echo_second_positional_is_a_type_and_the_older_field_form_still_reads():
    assert echo_type_and_field("tiltwing_msgs/msg/AircraftState", None, "altitude_m") == (
        "tiltwing_msgs/msg/AircraftState",
        "altitude_m",
    )
    assert echo_type_and_field("altitude_m", None, None) == (None, "altitude_m")  # older form
    assert echo_type_and_field("v_c_mps.x", "tiltwing_msgs/AircraftState", None) == (
        "tiltwing_msgs/AircraftState",
        "v_c_mps.x",
    )
    with pytest.raises(ValueError, match="two fields"):
        echo_type_and_field("altitude_m", None, "v_c_mps.x")
    with pytest.raises(ValueError, match="two message types"):
        echo_type_and_field("std_msgs/msg/Header", "tiltwing_msgs/msg/AircraftState", None)
