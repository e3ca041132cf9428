"""keyboard_pilot node: keys in this terminal -> /pilot/hand (pilot_interface.keyboard for keys).

Puts the terminal in cbreak mode while running (restored on exit, Ctrl-C included), reads keys
without blocking at rate_hz and publishes the held stick position, heave switch and hand state.
Refuses to start, with a clear message, when stdin is not a terminal.
"""
from __future__ import annotations

import os
import select
import sys
import termios
import tty

from rclpy.node import Node
from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_msgs.msg import PilotHand

from .keyboard import HELP, KeyboardPilot
from .messages import hand_to_msg
from .pilot_schema import KEYBOARD_SCHEMA


class KeyboardPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("keyboard_pilot", **node_options)
        p = declare_and_validate(self, KEYBOARD_SCHEMA)
        self.keys = KeyboardPilot(step=p["keyboard.step"])
        self.fd = sys.stdin.fileno()
        self.saved = termios.tcgetattr(self.fd)
        tty.setcbreak(self.fd)
        self.pub = self.create_publisher(PilotHand, "/pilot/hand", publisher_qos())
        self.create_timer(1.0 / p["rate_hz"], self.tick)
        print(HELP, flush=True)

    def tick(self) -> None:
        if select.select([self.fd], [], [], 0.0)[0]:
            text = os.read(self.fd, 64).decode(errors="ignore")
            if self.keys.press_all(text):
                print("\r" + self.keys.status() + "   ", end="", flush=True)
        self.pub.publish(hand_to_msg(self.keys.hand(), self.get_clock().now().to_msg()))

    def close(self) -> None:
        termios.tcsetattr(self.fd, termios.TCSADRAIN, self.saved)
        print(flush=True)


def main(argv=None) -> int:
    if not sys.stdin.isatty():
        print("error: keyboard_pilot reads keys from a terminal, but stdin is not a TTY; run it in a "
              "terminal of its own (or use joy_pilot / scripted_pilot)", file=sys.stderr, flush=True)
        return 2
    return run_node(KeyboardPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
