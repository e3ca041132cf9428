"""How a launched graph ends when its launcher ends, however that happens, and that two graphs
never share a DDS domain: real `tiltwing launch` processes in real time, real DDS.

* SIGHUP (the terminal closed: the launcher runs on a pseudo-terminal that is its controlling
  terminal, with the keyboard pilot reading it, and the test closes the terminal's master side),
  SIGTERM and SIGKILL of the launcher: afterwards no process the launcher started is left (every
  process of the machine whose environment carries this launcher's TILTWING_LAUNCHER_PID is
  looked up in /proc; a zombie counts as gone), and the bag folder is read back by rosbags'
  rosbag2 Reader (which needs metadata.yaml) and by mcap-ros2-support.
* A second launch on the domain of a running graph refuses to start and names the graph's nodes.
"""

import os
import pty
import re
import select
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from waiting import wait_text

HERE = Path(__file__).resolve().parent
MISSION = HERE / "short_mission.yaml"
pytestmark = pytest.mark.ros
# wall s: generous bounds for a loaded 2-core machine; they only end a hung test, they measure nothing
UP_TIMEOUT_S = 180.0
GONE_TIMEOUT_S = 60.0


def _launcher_children(launcher_pid: int) -> list[int]:
    """Live (non-zombie) processes whose environment names ``launcher_pid`` as their launcher."""
    tag = f"TILTWING_LAUNCHER_PID={launcher_pid}".encode()
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/environ", "rb") as fh:
                env = fh.read().split(b"\0")
            with open(f"/proc/{entry}/stat") as fh:
                state = fh.read().rsplit(")", 1)[1].split()[0]
        except OSError:  # gone meanwhile, or not ours to read
            continue
        if tag in env and state != "Z":
            found.append(int(entry))
    return found


def _wait_gone(launcher_pid: int, timeout_s: float = GONE_TIMEOUT_S) -> tuple[list[int], float]:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        left = _launcher_children(launcher_pid)
        if not left:
            return [], time.monotonic() - t0
        time.sleep(0.05)
    return _launcher_children(launcher_pid), time.monotonic() - t0


RECORDED = {"/fdm/state", "/fcs/command", "/pilot/stick", "/clock"}


def _wait_states(bag: Path, n: int, proc, timeout_s: float = UP_TIMEOUT_S) -> None:
    """Until the recorder has flushed ``n`` /fdm/state messages to the bag it is writing, and has
    found every topic of RECORDED (it polls the graph every 0.5 s; a loaded machine slows that)."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    end = time.monotonic() + timeout_s
    while time.monotonic() < end and proc.poll() is None:
        count, state_id, topics = 0, None, set()
        try:
            with open(bag / "bag_0.mcap", "rb") as fh:
                for rec in StreamReader(fh).records:
                    if isinstance(rec, Channel):
                        topics.add(rec.topic)
                        if rec.topic == "/fdm/state":
                            state_id = rec.id
                    elif isinstance(rec, Message) and rec.channel_id == state_id:
                        count += 1
        except Exception:  # noqa: BLE001 - the unfinished end of a file being written
            pass
        if count >= n and RECORDED <= topics:
            return
        time.sleep(0.5)
    raise AssertionError(f"fewer than {n} states in {bag} (launcher status {proc.poll()})")


def _check_bag(bag: Path, min_states: int) -> None:
    """The bag folder as rosbag2 readers see it: rosbags' Reader opens the folder through its
    metadata.yaml; mcap-ros2-support decodes every /fdm/state of the MCAP file."""
    from mcap_ros2.reader import read_ros2_messages
    from rosbags.rosbag2 import Reader

    assert (bag / "metadata.yaml").is_file(), sorted(p.name for p in bag.iterdir())
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert RECORDED <= set(counts), counts
        state = [c for c in reader.connections if c.topic == "/fdm/state"]
        n_read = sum(1 for _ in reader.messages(connections=state))
    assert n_read == counts["/fdm/state"] >= min_states
    seqs = [m.ros_msg.seq for m in read_ros2_messages(str(bag / "bag_0.mcap"), topics=["/fdm/state"])]
    # real time: the fdm does not wait for the recorder, so the bag may start a few steps in;
    # from there on no state is missing up to the last one before the stop, and none repeated but
    # state 0, which the lockstep fdm republishes (every 0.5 s) until the first command comes
    unique = sorted(set(seqs))
    assert len(seqs) == n_read and unique == list(range(unique[0], unique[0] + len(unique))), "states missing"
    assert {q for q in seqs if seqs.count(q) > 1} <= {0}, "states repeated"


def _launch_args(run: Path, *extra, mode: str = "realtime") -> list[str]:
    return [sys.executable, "-m", "tiltwing_tools.cli", "launch", "--mode", mode, "--quiet", "--out", str(run), *extra]


@pytest.mark.parametrize(
    "sig, mode",
    [(signal.SIGTERM, "realtime"), (signal.SIGKILL, "realtime"), (signal.SIGKILL, "lockstep")],
    ids=["SIGTERM", "SIGKILL", "SIGKILL-lockstep"],
)
def test_launcher_ended_by_a_signal_leaves_no_node_and_a_readable_bag(tmp_path, sig, mode):
    """In lockstep the recorder lags the graph and still drains its queues when the death signal
    comes, which the kernel repeats for each thread of the dying launcher: the repeats must not
    cut the finishing of the bag short."""
    out = tmp_path / "launch.out"
    with open(out, "wb") as log:
        proc = subprocess.Popen(
            _launch_args(tmp_path / "run", "--mission", str(MISSION), mode=mode),
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
    try:
        up = wait_text(out.read_text, r"graph up after .*", proc, UP_TIMEOUT_S)
        pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", up.group(0))]
        assert sorted(pids) == sorted(_launcher_children(proc.pid)), up.group(0)
        _wait_states(tmp_path / "run" / "bag", 200, proc)  # 2 s of flight recorded
        if sig == signal.SIGTERM:
            # meanwhile a second graph on the same domain: refused before it starts anything
            second = subprocess.run(
                _launch_args(tmp_path / "second"), capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL
            )
            assert second.returncode == 3, second.stdout + second.stderr
            listed = second.stderr.split("another graph:", 1)[1].split(". Stop", 1)[0].split("; ")
            named = {e.split(" (", 1)[0].strip() for e in listed}
            ours = {
                "/fdm",
                "/controller",
                "/command_filter",
                "/active_stick",
                "/scripted_pilot",
                "/state_publisher",
                "/recorder",
                "/tiltwing_launch",
                "a node DDS has not named yet",
            }
            # DDS reports the nodes one by one (an endpoint may come before its node's name): the
            # refusal lists those seen by then, all of them this graph's
            assert listed and named <= ours, second.stderr
            print(f"second launch refused, naming {sorted(named)}")
            assert not (tmp_path / "second").exists()
        os.kill(proc.pid, sig)
        status = proc.wait(timeout=120)
        left, took_s = _wait_gone(proc.pid)
        print(f"{sig.name} ({mode}): every node gone {took_s:.2f} s after the launcher ended")
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        for p in _launcher_children(proc.pid):
            os.kill(p, signal.SIGKILL)
    text = out.read_text(errors="replace")
    assert not left, f"still running after the launcher ended: {left}\n{text[-2000:]}"
    assert status == (0 if sig == signal.SIGTERM else -signal.SIGKILL), text
    if sig == signal.SIGTERM:
        assert "[launch] stopping (terminated)" in text, text
    # after SIGKILL the kernel's SIGTERM stopped the recorder, which finished the bag itself
    logs = {p.name: p.read_text(errors="replace") for p in (tmp_path / "run" / "logs").glob("*.log")}
    assert "recorder: wrote bag" in logs["recorder.log"], logs["recorder.log"][-2000:]
    assert not [n for n, t in logs.items() if "Traceback" in t], {
        n: t[-1500:] for n, t in logs.items() if "Traceback" in t
    }
    _check_bag(tmp_path / "run" / "bag", 200)


def test_closing_the_terminal_stops_the_keyboard_graph_in_order(tmp_path):
    """`tiltwing launch --mode realtime --pilot keyboard` on a terminal that is then closed."""
    master, slave = pty.openpty()  # the slave stays open here: reading the master of a pty
    slave_name = os.ttyname(slave)  # no process holds gives EIO
    # a new session whose controlling terminal is the pty (opening a tty after setsid makes it
    # one), then the launcher in its place: the situation of a launcher typed into a terminal
    boot = (
        "import os, sys; os.setsid(); fd = os.open(sys.argv[1], os.O_RDWR); "
        "[os.dup2(fd, i) for i in (0, 1, 2)]; os.execv(sys.executable, [sys.executable] + sys.argv[2:])"
    )
    args = _launch_args(tmp_path / "run", "--pilot", "keyboard")
    proc = subprocess.Popen([sys.executable, "-c", boot, slave_name, *args[1:]], close_fds=True)
    buf = bytearray()
    closing = threading.Event()

    def drain():  # the terminal's screen: what the launcher and pilot print
        while not closing.is_set():  # (a read blocked in the kernel would keep the pty open)
            if not select.select([master], [], [], 0.1)[0]:
                continue
            try:
                data = os.read(master, 4096)
            except OSError:
                return
            if not data:
                return
            buf.extend(data)

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    screen = lambda: buf.decode(errors="replace")  # noqa: E731
    try:
        wait_text(screen, r"graph up after .*", proc, UP_TIMEOUT_S)
        _wait_states(tmp_path / "run" / "bag", 200, proc)
        closing.set()
        reader.join()
        os.close(master)  # the terminal window closes: the kernel hangs the session up
        status = proc.wait(timeout=120)
        left, took_s = _wait_gone(proc.pid)
        print(f"SIGHUP: every node gone {took_s:.2f} s after the launcher ended")
    finally:
        os.close(slave)
        if proc.poll() is None:
            proc.kill()
        for p in _launcher_children(proc.pid):
            os.kill(p, signal.SIGKILL)
    log = (tmp_path / "run" / "logs" / "launch.log").read_text(errors="replace")
    assert not left, f"still running after the hang-up: {left}\n{screen()[-2000:]}\n{log}"
    assert status == 0, screen()[-2000:] + log
    assert "[launch] stopping (hung up)" in log, log
    assert "exited with status" not in log, log  # every node stopped cleanly
    _check_bag(tmp_path / "run" / "bag", 200)
