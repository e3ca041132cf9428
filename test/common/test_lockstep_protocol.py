"""The lockstep protocol's rules (tiltwing_common.lockstep), without ROS: the fdm's step gate,
stamp pairing, the nesting of the waits and the step order."""

import pytest

from tiltwing_common.lockstep import (
    COMMAND_WAIT_S,
    CONTROLLER_STEP_ORDER,
    FDM_STEP_ORDER,
    FDM_TIMEOUT_S,
    HAND_WAIT_S,
    HOLD,
    LATEST,
    LOOP_EDGES,
    LOOP_NODES,
    LOOP_TOPICS,
    MATCHED,
    PILOT,
    STICK_STEP_ORDER,
    STICK_WAIT_S,
    PartnerHold,
    StampPairing,
    StateRate,
    StepGate,
    lockstep_parameters,
    loop_partners,
    parse_partner,
    partner_on,
)


def test_gate_steps_only_on_the_command_of_the_current_state():
    g = StepGate(timeout_s=1.0)
    assert g.republish() and not g.step_now()  # no command yet: state 0 again
    g.on_command(state_seq=4, seq=5)  # an answer to an older state
    assert g.have_command and not g.step_now() and not g.republish()
    g.on_command(state_seq=5, seq=5)
    assert g.step_now()
    g.on_step()
    assert not g.step_now()  # the next state needs its own answer
    assert not g.timed_out(0.9) and g.timed_out(1.1)


def test_gate_holds_the_first_step_until_the_awaited_nodes_subscribe():
    g = StepGate(timeout_s=0.1, wait_for=["recorder", " ", "", "fdm/sensed_state>controller"])
    assert g.waiting_for == {("fdm/state", "recorder"), ("fdm/sensed_state", "controller")}
    g.on_command(0, 0)
    assert not g.step_now() and not g.timed_out(5.0) and g.republish()
    readers = {"fdm/state": ["controller"], "fdm/sensed_state": ["recorder"]}
    assert not g.subscribed(lambda t: readers[t])  # each on the other's topic: neither counts
    assert g.awaited() == "controller (fdm/sensed_state), recorder"
    readers["fdm/sensed_state"].append("controller")
    assert not g.subscribed(lambda t: readers[t]) and g.awaited() == "recorder"
    readers["fdm/state"].append("recorder")
    assert g.subscribed(lambda t: readers[t])  # released by this call
    assert g.step_now() and not g.subscribed(lambda t: readers[t])


def test_pairing_matches_by_stamp_then_latest_then_fallback():
    p = StampPairing(0.2, fallback=lambda state: ("hold", state))
    assert p.on_state(10, "s0", 0, wall_s=0.0)
    assert p.ready(0.1) is None
    assert p.ready(0.25) == ("s0", ("hold", "s0"), HOLD)  # none ever came
    p.on_partner(30, "c30")  # partner before its state
    assert p.on_state(30, "s2", 2, 1.0) and p.ready(1.0) == ("s2", "c30", MATCHED)
    p.on_state(40, "s3", 3, 2.0)
    assert p.ready(2.1, force=True) == ("s3", "c30", LATEST)  # a newer state forces the answer
    assert not p.on_state(40, "s3", 3, 2.5)  # seq 3 answered: resend the cache


def test_waits_nest_inside_the_fdm_timeout():
    params = lockstep_parameters("lockstep", record=True, rate_hz=100.0)
    stick = params["command_filter"]["stick_wait_s"]
    command = params["controller"]["command_wait_s"]
    fdm = params["fdm"]["lockstep_timeout_s"]
    assert (stick, command, fdm) == (STICK_WAIT_S, COMMAND_WAIT_S, FDM_TIMEOUT_S)
    assert stick < command < fdm  # each fallback answers before the outer one
    assert "hand_wait_s" not in params["active_stick"]  # no pilot on simulation time: the stick waits for nobody
    piloted = lockstep_parameters("lockstep", record=True, rate_hz=100.0, sim_time_pilot="scripted_pilot")
    assert piloted["active_stick"]["hand_wait_s"] == HAND_WAIT_S < stick  # inside the filter's wait
    assert params["fdm"]["lockstep_wait_for"].split(",") == ["recorder", *LOOP_NODES]
    assert params["recorder"]["hold_topic"] == "/fdm/state"
    assert set(params["recorder"]["hold_until"]) == set(LOOP_TOPICS)
    assert "/fdm/state" not in LOOP_TOPICS  # the held topic waits for the others
    rt = lockstep_parameters("realtime", record=True, rate_hz=200.0)
    assert rt == {"command_filter": {"stick_wait_s": pytest.approx(0.0025)}}  # half a step
    assert "recorder" not in lockstep_parameters("lockstep", record=False, rate_hz=100.0)


def test_a_pilot_on_simulation_time_is_waited_for_at_the_start_and_by_the_stick(tmp_path):
    """Rule 7: the fdm publishes no state until a pilot that flies on simulation time subscribes the
    state, beside the recorder, and the stick waits for its hand at every state; a human's pilot
    node is not waited for, and real time waits for nobody."""
    from tiltwing_common.params import find_params_dir
    from tiltwing_tools.graph_description import GraphOptions, describe_graph

    loop = list(LOOP_NODES)
    both = lockstep_parameters("lockstep", record=True, rate_hz=100.0, sim_time_pilot="scripted_pilot")
    assert both["fdm"]["lockstep_wait_for"].split(",") == ["recorder", *loop, "scripted_pilot"]
    alone = lockstep_parameters("lockstep", record=False, rate_hz=100.0, sim_time_pilot="recorded_pilot")
    assert alone["fdm"]["lockstep_wait_for"].split(",") == [*loop, "recorded_pilot"]
    assert "fdm" not in lockstep_parameters("realtime", record=True, rate_hz=100.0, sim_time_pilot="scripted_pilot")

    hand = tmp_path / "hand.csv"  # the recorded pilot's file is only named here, not read
    hand.write_text("")

    def node_params(pilot: str, mode: str, name: str) -> dict:
        options = GraphOptions(pilot=pilot, mode=mode, record=False, hand=hand)
        return next(n for n in describe_graph(options, find_params_dir(), tmp_path) if n.name == name).parameters

    def fdm_wait(pilot: str, mode: str = "lockstep") -> set:
        return set(filter(None, str(node_params(pilot, mode, "fdm").get("lockstep_wait_for", "")).split(",")))

    def hand_wait_s(pilot: str, mode: str = "lockstep") -> float:
        return node_params(pilot, mode, "active_stick").get("hand_wait_s", 0.0)

    assert fdm_wait("scripted") == {*loop, "scripted_pilot"}
    assert fdm_wait("recorded") == {*loop, "recorded_pilot"}
    assert fdm_wait("keyboard") == fdm_wait("joy") == set(loop)
    assert fdm_wait("scripted", mode="realtime") == set()
    assert hand_wait_s("scripted") == hand_wait_s("recorded") == HAND_WAIT_S
    assert hand_wait_s("keyboard") == hand_wait_s("joy") == hand_wait_s("scripted", mode="realtime") == 0.0


def test_step_order_sends_time_first_and_the_releasing_message_last():
    assert FDM_STEP_ORDER[:2] == ("/clock", "/fdm/state")
    assert STICK_STEP_ORDER[-1] == "/pilot/stick"  # releases the command filter
    assert CONTROLLER_STEP_ORDER[-1] == "/fcs/actuator_command"  # releases the fdm


def test_a_pilot_answers_its_first_state_then_at_its_rate():
    """Rule 7: a 50 Hz pilot on 100 Hz states answers every other one, from the first on, and a
    repeated state is not answered again."""
    rate = StateRate(50.0)
    states_ns = [0, 0, 10_000_000, 20_000_000, 30_000_000, 40_000_000, 50_000_000]
    assert [rate.due(t) for t in states_ns] == [True, False, False, True, False, True, False]
    loop = StateRate(100.0)
    assert all(loop.due(k * 10_000_000) for k in range(5))  # at the loop's rate: every state


def test_every_edge_of_the_loop_is_held_at_both_ends(tmp_path):
    """Rule 6: for each loop edge, its writer holds for 'topic>reader' and its reader for
    'topic<writer' (the fdm's ends: it waits for its state's readers by name, and steps only on a
    command that reached it); a human's pilot has no edges held, real time none at all; and
    tiltwing launch passes every node its partners."""
    from tiltwing_common.params import find_params_dir
    from tiltwing_tools.graph_description import GraphOptions, describe_graph

    pilot = "scripted_pilot"
    params = lockstep_parameters("lockstep", record=True, rate_hz=100.0, sim_time_pilot=pilot)
    held = {n: set(params[n]["lockstep_partners"]) for n in (*LOOP_NODES, pilot)}
    for topic, writer, reader in LOOP_EDGES:
        writer, reader = (pilot if n == PILOT else n for n in (writer, reader))
        assert writer == "fdm" or f"{topic}>{reader}" in held[writer], (topic, writer, reader)
        assert reader == "fdm" or f"{topic}<{writer}" in held[reader], (topic, writer, reader)
        if writer == "fdm":
            assert reader in params["fdm"]["lockstep_wait_for"].split(",")
    assert sum(map(len, held.values())) == 2 * len(LOOP_EDGES) - 5  # 4 fdm/state + 1 actuator ends at the fdm
    human = lockstep_parameters("lockstep", record=False, rate_hz=100.0)
    assert "pilot/hand<" not in " ".join(human["active_stick"]["lockstep_partners"])
    assert all("lockstep_partners" not in v for v in lockstep_parameters("realtime", True, 100.0, pilot).values())
    assert "lockstep_partners" not in params["fdm"] and loop_partners("station", pilot) == []

    graph = describe_graph(GraphOptions(pilot="scripted", record=False), find_params_dir(), tmp_path)
    passed = {n.name: n.parameters.get("lockstep_partners") for n in graph}
    assert all(passed[n] == params[n]["lockstep_partners"] for n in (*LOOP_NODES, pilot))


def test_partner_hold_lists_the_partners_not_yet_seen():
    """PartnerHold: 'topic<node' is seen when node publishes the topic, 'topic>node' when it
    subscribes it; the hold expires timeout_s after its start."""
    hold = PartnerHold(["pilot/stick<active_stick", "fcs/command>controller", ""], start_wall_s=100.0, timeout_s=10.0)
    graph_pubs, graph_subs = {"pilot/stick": {"recorder"}}, {"fcs/command": {"active_stick"}}

    def missing():
        return hold.missing(lambda t: graph_pubs.get(t, set()), lambda t: graph_subs.get(t, set()))

    assert missing() == ["pilot/stick<active_stick", "fcs/command>controller"]
    graph_subs["pilot/stick"] = {"active_stick"}  # a reader named so is not the writer awaited
    graph_pubs["pilot/stick"].add("active_stick")
    assert missing() == ["fcs/command>controller"]
    graph_subs["fcs/command"].add("controller")
    assert missing() == []
    assert not hold.expired(109.9) and hold.expired(110.0)
    assert PartnerHold([""], 0.0).partners == []


@pytest.mark.parametrize("entry", ["pilot/stick", "<active_stick", "pilot/stick<", "a<b>c", "a>b<c"])
def test_a_malformed_partner_entry_is_refused_by_name(entry):
    with pytest.raises(ValueError, match="lockstep_partners entry"):
        parse_partner(entry)
    assert parse_partner(" fdm/state < fdm ") == ("fdm/state", "<", "fdm")


def test_the_stick_finds_its_pilot_among_its_partners():
    stick = loop_partners("active_stick", "recorded_pilot")
    assert partner_on(stick, "pilot/hand", "<") == "recorded_pilot"
    assert (
        partner_on(stick, "pilot/hand", ">") == ""
        and partner_on(loop_partners("active_stick"), "pilot/hand", "<") == ""
    )


def test_with_sensors_the_fdm_waits_for_each_node_on_the_topic_it_reads():
    """The FCS nodes read /fdm/sensed_state, the recorder and the pilot /fdm/state: the recorder's
    early subscription of the sensed state must not count as its subscription of the state (its
    hold subscribes the state last, and a bag missed 5 states when it counted)."""
    params = lockstep_parameters("lockstep", record=True, rate_hz=100.0, sim_time_pilot="scripted_pilot", sensed=True)
    gate = StepGate(wait_for=params["fdm"]["lockstep_wait_for"].split(","))
    assert gate.waiting_for == {
        ("fdm/state", "recorder"),
        ("fdm/state", "scripted_pilot"),
        *(("fdm/sensed_state", n) for n in LOOP_NODES),
    }
    assert "/fdm/sensed_state" in params["recorder"]["hold_until"]
    plain = lockstep_parameters("lockstep", record=True, rate_hz=100.0, sensed=False)
    assert "/fdm/sensed_state" not in plain["recorder"]["hold_until"]
