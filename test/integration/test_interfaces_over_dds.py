"""Every tiltwing_msgs type crosses a process boundary over real DDS with every field intact."""

import subprocess
import sys
import time
from pathlib import Path

import pytest
from msg_samples import TILTWING_TYPES, fill, message_class

SUPPORT = Path(__file__).resolve().parents[1] / "support"
pytestmark = pytest.mark.ros


def test_every_message_type_arrives_field_for_field(ros_node, tmp_path):
    receiver = subprocess.Popen(
        [sys.executable, str(SUPPORT / "msg_receiver.py"), "40"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=SUPPORT,
        start_new_session=True,
    )
    try:
        pubs = {
            n: ros_node.node.create_publisher(message_class(f"tiltwing_msgs/{n}"), f"/roundtrip/{n}", 10)
            for n in TILTWING_TYPES
        }
        for name, pub in pubs.items():
            assert ros_node.wait_for_subscribers(pub, 1, timeout_s=30), f"receiver never subscribed {name}"
        samples = {n: fill(message_class(f"tiltwing_msgs/{n}")(), 7) for n in TILTWING_TYPES}
        end = time.monotonic() + 30
        while receiver.poll() is None and time.monotonic() < end:
            for name, pub in pubs.items():
                pub.publish(samples[name])
            ros_node.spin_for(0.2)
        out, _ = receiver.communicate(timeout=20)
    finally:
        if receiver.poll() is None:
            receiver.kill()
    lines = out.splitlines()
    assert receiver.returncode == 0, out
    assert sorted(line.split()[1] for line in lines if line.startswith("OK ")) == sorted(TILTWING_TYPES)


def test_sample_filler_sets_distinct_values():
    """The check above is only meaningful if samples differ from default messages in every leaf."""
    from msg_samples import first_difference, to_plain

    for name in TILTWING_TYPES:
        cls = message_class(f"tiltwing_msgs/{name}")
        default, sample = to_plain(cls()), to_plain(fill(cls(), 7))
        assert first_difference(default, sample) is not None, name
        assert first_difference(sample, to_plain(fill(cls(), 7))) is None, name
