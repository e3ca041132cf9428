"""The recorded pilot (pilot_interface.recorded_pilot): zero-order hold by stamp, the CSV round
trip, and clear refusals of recordings that cannot be flown."""

import pytest

from force_feedback.hand import MODE_FORCE, MODE_POSITION, HandInput
from pilot_interface.recorded_pilot import COLUMNS, HandRecording, RecordedPilot, RecordingError


def _rec():
    return HandRecording.from_hands(
        [
            (0.02, HandInput.holding(0.5, -0.25, 0.0, dh=1.0)),
            (0.01, HandInput.holding(0.1, 0.0, 0.0)),  # out of order: sorted by stamp
            (
                0.03,
                HandInput(
                    hand_on=True,
                    mode=[MODE_FORCE, MODE_POSITION, MODE_POSITION],
                    force_n=[3.5, 0.0, 0.0],
                    position=[0.0, 0.2, 0.0],
                    dh=-1.0,
                ),
            ),
            (0.03 + 1e-12, HandInput.off()),  # a later sample at (nearly) the same stamp
        ]
    )


def test_hand_at_a_time_is_the_newest_sample_stamped_at_or_before_it():
    pilot = RecordedPilot(_rec())
    assert pilot.step(0.0).hand_on is False  # before the first sample: hand off
    assert pilot.step(0.01).position == [0.1, 0.0, 0.0]  # at a stamp: that sample
    assert pilot.step(0.0199).position == [0.1, 0.0, 0.0]  # between stamps: the earlier one held
    h = pilot.step(0.02 - 1e-9)  # a float sum of steps a ns short of the stamp
    assert h.position == [0.5, -0.25, 0.0] and h.dh == 1.0
    assert not pilot.done
    assert pilot.step(5.0).hand_on is False and pilot.done  # after the end: the last sample held, done


def test_csv_round_trip_keeps_every_value(tmp_path):
    rec = _rec()
    back = HandRecording.load_csv(rec.save_csv(tmp_path / "hand.csv"))
    for name in ("t_s", "hand_on", "mode", "force_n", "position", "dh"):
        assert (getattr(back, name) == getattr(rec, name)).all(), name
    assert back.t_s[-1] == 0.03 + 1e-12  # float64 written exactly (repr)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda rows: [rows[0][:-1]] + rows[1:], "first row must name the columns"),
        (lambda rows: rows[:1], "no hand samples"),
        (lambda rows: rows[:1] + [rows[1][:-1]] + rows[2:], "row 2 has 11 values"),
        (
            lambda rows: rows[:1] + [[rows[1][0], "1", "1", "1", "1", "0", "0", "0", "nan", "0", "0", "0"]] + rows[2:],
            "row 2, column position_x: not finite",
        ),
        (lambda rows: rows[:1] + [[rows[1][0], "1", "7", "1", "1"] + rows[1][5:]] + rows[2:], "mode"),
        (lambda rows: rows[:1] + rows[2:3] + rows[1:2], "must not decrease"),
    ],
)
def test_a_recording_that_cannot_be_flown_is_refused_naming_file_and_row(tmp_path, edit, message):
    path = _rec().save_csv(tmp_path / "hand.csv")
    rows = [line.split(",") for line in path.read_text().splitlines()]
    assert tuple(rows[0]) == COLUMNS
    path.write_text("\n".join(",".join(r) for r in edit(rows)) + "\n")
    with pytest.raises(RecordingError, match=message) as err:
        HandRecording.load_csv(path)
    assert "hand.csv" in str(err.value)


def test_missing_file_is_refused_clearly(tmp_path):
    with pytest.raises(RecordingError, match="cannot read the hand recording"):
        HandRecording.load_csv(tmp_path / "nope.csv")
