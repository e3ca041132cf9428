"""The ``tiltwing`` entry point: help, ``run`` lookup errors, lazy dispatch, ``bag record``
through the command line (SIGINT -> finished bag folder), ``bag info``, ``bag repair`` and
``bag play`` taking the folder or its MCAP file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from msg_samples import message_class
from rclpy.qos import QoSProfile
from tools_readers import flushed_counts

from tiltwing_tools import cli


def tiltwing(*args, timeout=60):
    return subprocess.run(
        [sys.executable, "-m", "tiltwing_tools.cli", *args], capture_output=True, text=True, timeout=timeout
    )


def test_help_lists_every_command():
    top = tiltwing("--help")
    assert top.returncode == 0
    for name in ("run", "launch", "mission", "plot", "topic", "bag"):
        assert f"    {name} " in top.stdout, name
    bag = tiltwing("bag", "--help")
    for name in ("record", "play", "info", "repair"):
        assert f"    {name} " in bag.stdout, name
    topic = tiltwing("topic", "--help")
    for name in ("list", "info", "echo", "hz"):
        assert f"    {name} " in topic.stdout, name


def test_run_finds_executables_and_names_the_choices_when_wrong():
    wrong = tiltwing("run", "tiltwing_tools", "no_such_exe")
    assert wrong.returncode == 2
    assert "has no executable 'no_such_exe'" in wrong.stderr
    assert "recorder" in wrong.stderr and "replay" in wrong.stderr
    nopkg = tiltwing("run", "no_such_package", "x")
    assert nopkg.returncode == 2 and "package 'no_such_package' not found" in nopkg.stderr
    ok = tiltwing("run", "tiltwing_tools", "replay", "--help")
    assert ok.returncode == 0 and "usage: replay" in ok.stdout


def test_missing_delegated_module_is_reported_with_status_2(capsys):
    assert cli._delegate("tiltwing_tools.no_such_module", [], "tiltwing nothing") == 2
    assert "`tiltwing nothing` is not available" in capsys.readouterr().err


@pytest.mark.ros
def test_bag_record_info_repair_through_the_command_line(ros_node, tmp_path):
    bag = tmp_path / "cli.mcap"  # -o cli.mcap: the bag folder cli/ with cli/cli_0.mcap
    rec = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tiltwing_tools.cli",
            "bag",
            "record",
            "-o",
            str(bag),
            "/cli_test/*",
            "--compression",
            "lz4",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        cls = message_class("tiltwing_msgs/Inceptor")
        pub = ros_node.node.create_publisher(cls, "/cli_test/stick", QoSProfile(depth=1000))
        assert ros_node.wait_for_subscribers(pub, 1, timeout_s=20)
        for i in range(100):
            pub.publish(cls(dy=i * 0.01))
            time.sleep(0.002)
        # wait (not a timing assertion) until the recorder has flushed all 100: the stop drains only
        # what its queues already hold (the lz4 chunks are read with the lz4 the recorder needs)
        written, deadline = tmp_path / "cli" / "cli_0.mcap", time.monotonic() + 20
        while flushed_counts(written).get("/cli_test/stick", 0) < 100 and time.monotonic() < deadline:
            time.sleep(0.2)
        os.killpg(rec.pid, signal.SIGINT)
        out, _ = rec.communicate(timeout=20)
    finally:
        if rec.poll() is None:
            os.killpg(rec.pid, signal.SIGKILL)
            rec.wait()
    assert rec.returncode == 0, out
    folder = tmp_path / "cli"
    assert sorted(p.name for p in folder.iterdir()) == ["cli_0.mcap", "metadata.yaml"], out
    assert not bag.exists()
    for given in (folder, folder / "cli_0.mcap"):  # info takes the folder or the file
        info = tiltwing("bag", "info", str(given))
        assert info.returncode == 0, info.stderr
        assert f"Files:             {folder / 'cli_0.mcap'}" in info.stdout
        assert f"Bag metadata:      {folder / 'metadata.yaml'}" in info.stdout
    bag = folder
    assert "lz4 compression" in info.stdout
    line = next(ln for ln in info.stdout.splitlines() if "/cli_test/stick" in ln)
    assert line.split()[1:3] == ["tiltwing_msgs/msg/Inceptor", "100"]
    verbose = tiltwing("bag", "info", "-v", str(bag))
    assert "offered QoS: reliable, volatile; type hash: RIHS01_" in verbose.stdout, verbose.stdout
    assert "tiltwing_version:" in verbose.stdout and "rosbag2: serialized_metadata" in verbose.stdout
    fixed = tiltwing("bag", "repair", str(bag), "-o", str(tmp_path / "copy.mcap"))
    assert fixed.returncode == 0, fixed.stderr
    assert "100 messages on 1 topics; the source was complete" in fixed.stdout
    assert sorted(p.name for p in (tmp_path / "copy").iterdir()) == ["copy_0.mcap", "metadata.yaml"]
    default = tiltwing("bag", "repair", str(bag / "cli_0.mcap"))  # the file given: cli_repaired beside cli/
    assert default.returncode == 0, default.stderr
    copy = tiltwing("bag", "info", str(tmp_path / "cli_repaired"))
    assert copy.returncode == 0 and "/cli_test/stick" in copy.stdout, copy.stderr + default.stdout
    again = tiltwing("bag", "repair", str(bag), "-o", str(tmp_path / "copy"))
    assert again.returncode == 1 and "exists already" in again.stderr
