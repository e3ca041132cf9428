"""Node processes of a launched graph: where executables live, how they start and how they stop.

A :class:`NodeSpec` names an executable the way ``ros2 run`` does (package, executable) plus its
ROS arguments. :class:`ManagedProcess` runs one as its own process group with its output in a log
file, and stops it with SIGINT, then SIGTERM, then SIGKILL. No rclpy here.

A launcher passes ``env`` with ``TILTWING_LAUNCHER_PID`` (its pid): the node process then arms
its death signal against the launcher (tiltwing_common.ros.follow_launcher), which is why the
process is started directly (no shell in between: the launcher must be its parent).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path


def find_executable(pkg: str, exe: str) -> Path:
    """``<prefix>/lib/<pkg>/<exe>`` for the first prefix of AMENT_PREFIX_PATH that has it.

    Raises FileNotFoundError listing the package's executables when ``exe`` is not among them.
    """
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    known: list[str] = []
    for prefix in prefixes:
        libdir = Path(prefix) / "lib" / pkg
        cand = libdir / exe
        if cand.is_file() and os.access(cand, os.X_OK):
            return cand
        if libdir.is_dir():
            known += sorted(p.name for p in libdir.iterdir() if p.is_file() and os.access(p, os.X_OK))
    if known:
        raise FileNotFoundError(f"package {pkg!r} has no executable {exe!r}; it has: {', '.join(known)}")
    raise FileNotFoundError(
        f"package {pkg!r} not found in AMENT_PREFIX_PATH (run scripts/setup.sh, then source scripts/env.sh)"
    )


@dataclass
class NodeSpec:
    """One node of a graph: ``pkg``/``exe`` with parameter files and extra ROS arguments."""

    name: str
    pkg: str
    exe: str
    params: list[Path] = field(default_factory=list)
    ros_args: list[str] = field(default_factory=list)
    args: list[str] = field(default_factory=list)
    required: bool = True  # the graph fails when a required node dies
    ends_run: bool = False  # when this node exits 0, the run is complete

    def argv(self) -> list[str]:
        argv = [str(find_executable(self.pkg, self.exe)), *self.args, "--ros-args", "-r", f"__node:={self.name}"]
        for p in self.params:
            argv += ["--params-file", str(p)]
        return argv + list(self.ros_args)


def signal_group(proc: subprocess.Popen, sig: int) -> None:
    """Send ``sig`` to the process group led by ``proc`` (to ``proc`` alone if it has none)."""
    try:
        os.killpg(proc.pid, sig)
    except (ProcessLookupError, PermissionError):
        try:
            proc.send_signal(sig)
        except ProcessLookupError:
            pass


def stop_process_group(proc: subprocess.Popen, grace_s: float = 5.0) -> int | None:
    """SIGINT, then (after ``grace_s``) SIGTERM, then SIGKILL to the group; finally SIGKILL the group
    once more so no child survives its leader. Returns the leader's exit status."""
    for sig, wait in ((signal.SIGINT, grace_s), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
        if proc.poll() is not None:
            break
        signal_group(proc, sig)
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    return proc.returncode


class ManagedProcess:
    """A running node: own process group, output to ``log_path``."""

    def __init__(self, spec: NodeSpec, log_path: Path, env: dict | None = None, stdin_tty: bool = False):
        self.spec = spec
        self.log_path = log_path
        self._log = open(log_path, "wb")
        self.proc = subprocess.Popen(
            spec.argv(),
            stdout=self._log,
            stderr=subprocess.STDOUT,
            stdin=None if stdin_tty else subprocess.DEVNULL,
            env=env,
            start_new_session=not stdin_tty,
        )
        self.started_at = time.monotonic()

    @property
    def returncode(self) -> int | None:
        return self.proc.poll()

    def tail(self, n_lines: int = 15) -> str:
        self._log.flush()
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n_lines:])
        except OSError:
            return ""

    def stop(self, grace_s: float = 5.0) -> int | None:
        """SIGINT, then SIGTERM, then SIGKILL; returns the exit status."""
        status = stop_process_group(self.proc, grace_s)
        if not self._log.closed:
            self._log.close()
        return status
