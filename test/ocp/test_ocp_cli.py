"""``tiltwing ocp`` through the workspace command: a case that is not built yet exits 2 with a
note and writes nothing (cases 2a-2c, docs/ocp.md)."""

from __future__ import annotations

import subprocess
import sys


def test_unbuilt_case_exits_2_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "ocp", "--case", "2b", "--nodes", "4", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2, r.stderr
    assert "case 2b" in r.stderr and "not built yet" in r.stderr
    assert not out.exists()
