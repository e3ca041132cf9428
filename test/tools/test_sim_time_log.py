"""Simulation log times by send time (tiltwing_tools.sim_time_log), without ROS."""

from tiltwing_tools.sim_time_log import SimTimeLog

MS = 1_000_000


def test_each_message_gets_the_clock_sent_before_it_whatever_the_arrival_order():
    log = SimTimeLog(hold_s=1.0)
    # the graph: clock k sent at 10k ms (sim k*10 ms), then state k at 10k+1 ms and the command at 10k+5
    assert log.on_message(1 * MS, "before any clock", 0.0) == []  # latched at start-up: kept
    assert log.on_clock(10 * MS, 100 * MS) == [("before any clock", 100 * MS)]  # at the first /clock's time
    # the recorder lags: it takes state 1 and command 1 only after it has clock 2 ...
    assert log.on_message(11 * MS, "state1", 0.0) == []  # no later clock yet: pending
    assert log.on_clock(20 * MS, 110 * MS) == [("state1", 100 * MS)]
    assert log.on_message(15 * MS, "command1", 0.0) == [("command1", 100 * MS)]  # known at once
    assert log.on_message(21 * MS, "state2", 0.0) == []
    assert log.on_message(20 * MS, "clock2 as recorded", 0.0) == [("clock2 as recorded", 110 * MS)]
    assert log.due(0.5) == []  # not yet held for hold_s
    assert log.due(1.5) == [("state2", 110 * MS)]  # no further clock (end of the run)


def test_flush_resolves_every_pending_message_with_the_last_clock():
    log = SimTimeLog()
    log.on_clock(5, 7)
    assert log.on_message(6, "a", 0.0) == [] and log.on_message(8, "b", 0.0) == []
    assert log.flush() == [("a", 7), ("b", 7)]
    assert log.flush() == []


def test_a_clock_running_backwards_in_send_time_is_ignored():
    log = SimTimeLog()
    log.on_clock(100, 1000)
    assert log.on_clock(50, 9999) == []
    assert log.on_message(120, "m", 0.0) == [] and log.flush() == [("m", 1000)]


def test_a_run_without_any_clock_records_nothing_and_counts_it():
    log = SimTimeLog()
    assert log.on_message(5, "a", 0.0) == [] and log.flush() == [] and log.dropped == 1


def test_latched_messages_wait_for_the_first_clock_however_long_the_start_takes():
    """A graph that holds its first step (the fdm waits for the recorder and the loop) sends its
    latched topics long before /clock starts: they are not due, and the first /clock logs them."""
    log = SimTimeLog(hold_s=1.0)
    assert log.on_message(1, "tf_static", 0.0) == []
    assert log.due(30.0) == [] and log.dropped == 0  # 30 s of start-up: still kept
    assert log.on_clock(5, 0) == [("tf_static", 0)]
