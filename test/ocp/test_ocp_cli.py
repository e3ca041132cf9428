"""``tiltwing ocp`` through the workspace command: a piloted case (2b) stopped by the iteration
limit is a failed solve: exit 1, IPOPT's status and the most violated constraint on stderr, no
result file (docs/ocp.md)."""

from __future__ import annotations

import subprocess
import sys


def test_iteration_limited_case2b_exits_1_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", "ocp", "--case", "2b", "--nodes", "3", "--max-iter", "1"]
        + ["--quiet", "--no-refly", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "case 2b: FAILED, IPOPT status Maximum_Iterations_Exceeded" in r.stderr
    assert "most violated:" in r.stderr
    assert not (out / "ocp_2b.json").exists()
