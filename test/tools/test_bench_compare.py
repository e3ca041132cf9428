"""The pairing logic of bench/compare_refs.py (no timing: it only parses bench output)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

_spec = importlib.util.spec_from_file_location("compare_refs", Path(__file__).parents[2] / "bench" / "compare_refs.py")
C = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(C)


def test_commands_split_at_double_dash():
    assert C.split_commands(["a.py", "--steps", "5", "--", "b.py", "--"]) == [["a.py", "--steps", "5"], ["b.py"]]


def test_line_key_ignores_numbers_and_spacing():
    assert C.line_key(" 100Hz hover   12.5  8e-3") == C.line_key("100Hz hover 13 9.1E-3")
    assert C.line_key("no figures here") is None


def test_figure_is_first_number_that_varies():
    # '100Hz' and the step count 3000 are the same in every run: the figure is the third number
    runs = [
        C.numbers_by_line("100Hz case 3000 steps 12.5 us")[C.line_key("100Hz case 3000 steps 12.5 us")],
        C.numbers_by_line("100Hz case 3000 steps 14.0 us")[C.line_key("100Hz case 3000 steps 14.0 us")],
    ]
    assert C.figure_index(runs) == 2
    assert C.figure_index([[1.0, 2.0], [1.0, 2.0]]) == 0  # nothing varies: the first number
