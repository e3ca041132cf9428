"""Receiver process of the interface test: subscribes /roundtrip/<Type> for every tiltwing_msgs
type, checks each received message field by field against msg_samples.fill(Type(), seed), prints
one line per type ("OK Type" or "MISMATCH Type: field: a != b") and exits 0 once every type
matched, 1 on a mismatch or after the timeout (argv[1], seconds)."""

import sys
import time

import rclpy
from msg_samples import TILTWING_TYPES, fill, first_difference, message_class, to_plain

SEED = 7


def main() -> int:
    timeout_s = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
    rclpy.init()
    node = rclpy.create_node("tiltwing_msg_receiver")
    pending = set(TILTWING_TYPES)
    failed = []

    def make_cb(name):
        expected = to_plain(fill(message_class(f"tiltwing_msgs/{name}")(), SEED))

        def cb(msg):
            if name not in pending:
                return
            diff = first_difference(expected, to_plain(msg))
            pending.discard(name)
            if diff:
                failed.append(name)
                print(f"MISMATCH {name}: {diff}", flush=True)
            else:
                print(f"OK {name}", flush=True)

        return cb

    subs = [
        node.create_subscription(message_class(f"tiltwing_msgs/{n}"), f"/roundtrip/{n}", make_cb(n), 10)
        for n in TILTWING_TYPES
    ]
    print(f"READY {len(subs)}", flush=True)
    end = time.monotonic() + timeout_s
    while pending and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    for n in sorted(pending):
        print(f"MISSING {n}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 1 if (failed or pending) else 0


if __name__ == "__main__":
    sys.exit(main())
