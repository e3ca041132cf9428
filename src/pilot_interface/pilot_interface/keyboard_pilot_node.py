"""keyboard_pilot node: keys in this terminal -> /pilot/hand (pilot_interface.keyboard for keys).

Puts the terminal in cbreak mode while running (restored on exit, Ctrl-C included), reads keys
without blocking at rate_hz and publishes the held stick position, heave switch and hand state.
The key help and a live status line (inputs, phase, v^C_x, h, phi, psi from /fdm/state, redrawn
at STATUS_HZ) are written to that same terminal, also when the node's output goes to a log file
(as under ``tiltwing launch --pilot keyboard``). Refuses to start, with a clear message, when
stdin is not a terminal.
"""

from __future__ import annotations

import os
import select
import sys
import termios
import tty

from rclpy.node import Node

from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_msgs.msg import AircraftState, PilotHand

from .keyboard import HELP, FlightStatus, KeyboardPilot, status_line
from .messages import hand_to_msg
from .pilot_schema import KEYBOARD_SCHEMA

STATUS_HZ = 5.0  # redraw rate of the status line: readable, and cheap for the terminal


class KeyboardPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("keyboard_pilot", **node_options)
        p = declare_and_validate(self, KEYBOARD_SCHEMA)
        self.keys = KeyboardPilot(step=p["keyboard.step"])
        self.fd = sys.stdin.fileno()
        self.saved = termios.tcgetattr(self.fd)
        tty.setcbreak(self.fd)
        # the terminal the keys come from, for the help and the status line (stdout may be a log)
        self.term = open(os.ttyname(self.fd), "w", buffering=1)
        self.flight: FlightStatus | None = None
        self.pub = self.create_publisher(PilotHand, "pilot/hand", publisher_qos())
        self.create_subscription(AircraftState, "fdm/state", self.on_state, 1)
        self.create_timer(1.0 / p["rate_hz"], self.tick)
        self.create_timer(1.0 / STATUS_HZ, self.draw)
        print(HELP, flush=True)
        if not os.isatty(sys.stdout.fileno()) or os.ttyname(sys.stdout.fileno()) != os.ttyname(self.fd):
            self.term.write(HELP + "\n")

    def on_state(self, msg) -> None:
        self.flight = FlightStatus(
            int(msg.phase), msg.v_c_mps.x, msg.altitude_m, msg.euler_rad.x, msg.euler_rad.z, bool(msg.on_ground)
        )

    def tick(self) -> None:
        if select.select([self.fd], [], [], 0.0)[0]:
            text = os.read(self.fd, 64).decode(errors="ignore")
            if self.keys.press_all(text):
                self.draw()
        self.pub.publish(hand_to_msg(self.keys.hand(), self.get_clock().now().to_msg()))

    def draw(self) -> None:
        """Redraw the status line in place (carriage return, erase to the end of the line)."""
        try:
            self.term.write("\r\x1b[K" + status_line(self.keys, self.flight))
            self.term.flush()
        except OSError:
            pass  # the terminal is gone (hung up): the node stops on the signal that follows

    def close(self) -> None:
        termios.tcsetattr(self.fd, termios.TCSADRAIN, self.saved)
        try:
            self.term.write("\n")
            self.term.close()
        except OSError:
            pass


def main(argv=None) -> int:
    if not sys.stdin.isatty():
        print(
            "error: keyboard_pilot reads keys from a terminal, but stdin is not a TTY; run it in a "
            "terminal of its own (or use joy_pilot / scripted_pilot)",
            file=sys.stderr,
            flush=True,
        )
        return 2
    return run_node(KeyboardPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
