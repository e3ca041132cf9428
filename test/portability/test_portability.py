"""The suite does not lean on one machine's arithmetic.

The mission, stick-release and graph-versus-runner tests assert behaviour within bands, so they
must also pass where the arithmetic differs in its last bits: another CPU lets numba fuse
multiply-adds or not, OpenBLAS picks its kernels and splits its sums by thread count. Here they
run again in a child pytest (its own ROS domain), with
(a) the start perturbed by 1e-9 m and 1e-9 m/s: in every run already (test/mission/conftest.py
    flies the mission both ways; the graph tests' bands come from the same perturbation);
(b) NUMBA_DISABLE_JIT=1: the flight dynamics' and the allocation's kernels as plain Python (no
    fused operations, numpy's own rounding) for the in-process mission and its releases;
(c) the other BLAS thread count (1 where it is more, else 2) for the mission, the releases and
    the graph against the runner.
Marked ``portability`` (deselect with -m "not portability"); a few minutes on 2 cores.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.portability, pytest.mark.slow]
MISSION_TESTS = ["test/mission/test_mission_paper.py", "test/mission/test_stick_release.py"]
GRAPH_TESTS = [
    "test/graph/test_launch_graph.py::test_graph_and_runner_fly_the_same_stick_input_to_the_same_trajectory",
    "test/graph/test_launch_graph.py::test_graph_and_runner_fly_the_same_script_alike",
]


def _child_pytest(env_extra: dict, args: list[str], timeout_s: float = 1800.0) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("TILTWING_TEST_DOMAIN_ID", "PYTEST_ADDOPTS")}
    env.update(env_extra)
    res = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout_s,
    )
    tail = (res.stdout + res.stderr)[-6000:]
    assert res.returncode == 0, f"child pytest with {env_extra} failed:\n{tail}"
    assert re.search(r"\d+ passed", res.stdout) and " failed" not in res.stdout.splitlines()[-1], tail
    return tail


def test_mission_and_releases_without_numba():
    _child_pytest({"NUMBA_DISABLE_JIT": "1"}, [*MISSION_TESTS, "-k", "not perturbed"])


def _blas_threads() -> int:
    for key in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        if os.environ.get(key, "").isdigit():
            return int(os.environ[key])
    return os.cpu_count() or 1


def test_mission_releases_and_graph_with_the_other_blas_thread_count():
    other = "1" if _blas_threads() > 1 else "2"
    _child_pytest({"OPENBLAS_NUM_THREADS": other, "OMP_NUM_THREADS": other}, [*MISSION_TESTS, *GRAPH_TESTS])
