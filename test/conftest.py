"""Test harness for real multi-process ROS tests.

* Every test run gets its own ROS_DOMAIN_ID (held by a lock file in the temp folder so that two
  runs on one machine never share one) and ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, set before
  anything imports rclpy; a user's TILTWING_TEST_DOMAIN_ID / discovery range win.
* ``ros_proc`` starts a node executable from the built workspace as its own process (own process
  group, output in a log file) and always stops it again: SIGINT, then SIGTERM, then SIGKILL of
  the whole group, even when the test fails.
* ``ros_node`` gives an rclpy node in the test process with helpers to wait on conditions.
"""

from __future__ import annotations

import fcntl
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from tiltwing_tools.processes import signal_group, stop_process_group

ROOT = Path(__file__).resolve().parents[1]
PARAMS_DIR = ROOT / "params"
_domain_lock = None


def _claim_domain_id() -> int:
    """A ROS domain id in 1..100 that no other test run on this machine holds."""
    global _domain_lock
    ids = list(range(1, 101))
    random.Random(os.getpid() ^ int(time.time())).shuffle(ids)
    for d in ids:
        fh = open(os.path.join(tempfile.gettempdir(), f"tiltwing-test-domain-{d}.lock"), "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        _domain_lock = fh
        return d
    raise RuntimeError("no free ROS_DOMAIN_ID in 1..100 for this test run")


@pytest.hookimpl(tryfirst=True)  # before hypothesis' plugin reads --hypothesis-seed
def pytest_configure(config):
    # property-based tests draw a fresh seed on every run, printed in the header, so that a
    # failure is reproduced with --hypothesis-seed=N (given, that seed is used)
    if config.getoption("hypothesis_seed", None) is None:
        config.option.hypothesis_seed = random.SystemRandom().randrange(2**32)
    domain = os.environ.get("TILTWING_TEST_DOMAIN_ID") or str(_claim_domain_id())
    os.environ["ROS_DOMAIN_ID"] = domain
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("TILTWING_PARAMS_DIR", str(PARAMS_DIR))
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    os.environ.setdefault("RCUTILS_LOGGING_BUFFERED_STREAM", "0")


def pytest_report_header(config):
    return (
        f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID')} "
        f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE')}\n"
        f"hypothesis seed {config.getoption('hypothesis_seed')} (reproduce a failure with "
        f"--hypothesis-seed={config.getoption('hypothesis_seed')})"
    )


def find_executable(pkg: str, exe: str) -> Path:
    """install/<pkg>/lib/<pkg>/<exe> of the sourced workspace (the place `ros2 run` looks)."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(str(ROOT / "install" / pkg))
    for prefix in prefixes:
        cand = Path(prefix) / "lib" / pkg / exe
        if cand.is_file() and os.access(cand, os.X_OK):
            return cand
    raise FileNotFoundError(
        f"executable {exe!r} of package {pkg!r} not found; run scripts/setup.sh and source scripts/env.sh"
    )


class NodeProcess:
    """A node executable running as its own process, with its output in a log file."""

    def __init__(self, argv: list[str], log_path: Path, env: dict):
        self.argv = argv
        self.log_path = log_path
        self._log = open(log_path, "wb")
        self.proc = subprocess.Popen(
            argv, stdout=self._log, stderr=subprocess.STDOUT, env=env, stdin=subprocess.DEVNULL, start_new_session=True
        )

    @property
    def pid(self) -> int:
        return self.proc.pid

    def output(self) -> str:
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def running(self) -> bool:
        return self.proc.poll() is None

    def wait_exit(self, timeout_s: float) -> int:
        """Exit status after the process ends by itself (raises TimeoutExpired)."""
        return self.proc.wait(timeout=timeout_s)

    def wait_output(self, text: str, timeout_s: float = 20.0) -> bool:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if text in self.output():
                return True
            if not self.running():
                return text in self.output()
            time.sleep(0.05)
        return False

    def signal(self, sig: int) -> None:
        signal_group(self.proc, sig)

    def stop(self, grace_s: float = 5.0) -> int | None:
        """SIGINT, then SIGTERM, then SIGKILL the process group; returns the exit status."""
        status = stop_process_group(self.proc, grace_s)
        self._log.close()
        return status


@pytest.fixture
def ros_proc(tmp_path):
    """Factory: ros_proc(pkg, exe, *ros_args, params=[paths], name=None, args=[...]) -> NodeProcess.

    ``params`` become ``--params-file`` arguments, ``ros_args`` go after ``--ros-args`` (for example
    ``"-p", "mode:=lockstep"``), ``args`` before it. Every process is stopped when the test ends.
    """
    started: list[NodeProcess] = []

    def start(
        pkg: str, exe: str, *ros_args: str, params=(), args=(), name: str | None = None, env: dict | None = None
    ) -> NodeProcess:
        argv = [str(find_executable(pkg, exe)), *args, "--ros-args"]
        for p in params:
            argv += ["--params-file", str(p)]
        if name:
            argv += ["-r", f"__node:={name}"]
        argv += list(ros_args)
        full_env = dict(os.environ)
        full_env.update(env or {})
        log = tmp_path / f"{name or exe}-{len(started)}.log"
        proc = NodeProcess(argv, log, full_env)
        started.append(proc)
        return proc

    yield start
    for proc in reversed(started):
        proc.stop()


def dump_logs_on_failure(procs) -> str:
    return "\n".join(f"--- {p.argv[0]} ---\n{p.output()[-4000:]}" for p in procs)


class RosTestNode:
    """An rclpy node in the test process plus waiting helpers."""

    def __init__(self, node, executor):
        self.node = node
        self.executor = executor

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)

    def spin_until(self, predicate, timeout_s: float = 10.0) -> bool:
        """Spin until predicate() is true; False on timeout."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return bool(predicate())

    def wait_for_subscribers(self, publisher, count: int = 1, timeout_s: float = 15.0) -> bool:
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout_s)

    def wait_for_publishers(self, topic: str, count: int = 1, timeout_s: float = 15.0) -> bool:
        return self.spin_until(lambda: self.node.count_publishers(topic) >= count, timeout_s)


@pytest.fixture(scope="session")
def _rclpy_session():
    import rclpy

    rclpy.init(args=[])
    yield rclpy
    rclpy.try_shutdown()


@pytest.fixture
def ros_node(_rclpy_session, request):
    """An rclpy node (in the test process) named after the test; destroyed afterwards."""
    from rclpy.executors import SingleThreadedExecutor

    safe = "".join(c if c.isalnum() else "_" for c in request.node.name)[:60]
    node = _rclpy_session.create_node(f"test_{safe}_{os.getpid()}")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    yield RosTestNode(node, executor)
    executor.remove_node(node)
    node.destroy_node()
    executor.shutdown()


@pytest.fixture
def params_dir() -> Path:
    return PARAMS_DIR


sys.path.insert(0, str(Path(__file__).parent / "support"))
