"""joystick_pilot node: a local joystick read through evdev -> /pilot/hand (no ROS joy driver).

The first event device with ABS_X and ABS_Y (or evdev.device_path) is read at rate_hz; its axes
(evdev.axis_*, evdev.sign_*) become the held stick position, its hat the heave switch. Exits with
a clear message when no joystick is found.
"""

from __future__ import annotations

import sys

from rclpy.node import Node

from force_feedback.evdev_bridge import EvdevStick, NoDeviceError, find_joystick
from force_feedback.hand import HandInput
from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_msgs.msg import PilotHand

from .messages import hand_to_msg
from .pilot_schema import JOYSTICK_SCHEMA


class JoystickPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("joystick_pilot", **node_options)
        self.p = p = declare_and_validate(self, JOYSTICK_SCHEMA)
        try:
            self.stick = EvdevStick(find_joystick(p["evdev.device_path"], require_ff=False), p, render_ff=False)
        except (NoDeviceError, OSError) as exc:
            print(f"error: joystick_pilot: {exc}", file=sys.stderr, flush=True)
            raise SystemExit(1) from None
        self.pub = self.create_publisher(PilotHand, "pilot/hand", publisher_qos())
        self.create_timer(1.0 / p["rate_hz"], self.tick)
        self.get_logger().info(f"reading joystick {self.stick.dev.path} '{self.stick.dev.name}'")

    def tick(self) -> None:
        (x, y, z), dh = self.stick.read()
        self.pub.publish(hand_to_msg(HandInput.holding(x, y, z, dh), self.get_clock().now().to_msg()))

    def close(self) -> None:
        if getattr(self, "stick", None) is not None:
            self.stick.close()


def main(argv=None) -> int:
    return run_node(JoystickPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
