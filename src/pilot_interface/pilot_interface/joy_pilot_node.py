"""joy_pilot node: sensor_msgs/Joy on /joy (ROS joy package convention) -> /pilot/hand.

Each Joy message is mapped (pilot_interface.joy_mapping, parameters joy.*) and published at once;
the last hand is also republished at rate_hz so the stick keeps its hand while the joystick driver
is quiet (joy publishes on change unless autorepeat is set).
"""

from __future__ import annotations

import sys

from rclpy.node import Node
from sensor_msgs.msg import Joy

from tiltwing_common.ros import declare_and_validate, publisher_qos, run_node
from tiltwing_msgs.msg import PilotHand

from .joy_mapping import JoyMappingError, joy_to_hand
from .messages import hand_to_msg
from .pilot_schema import JOY_SCHEMA


class JoyPilotNode(Node):
    def __init__(self, **node_options):
        super().__init__("joy_pilot", **node_options)
        self.p = declare_and_validate(self, JOY_SCHEMA)
        self.hand = None
        self.pub = self.create_publisher(PilotHand, "pilot/hand", publisher_qos())
        self.create_subscription(Joy, "joy", self.on_joy, 10)
        self.create_timer(1.0 / self.p["rate_hz"], self.publish)
        self.get_logger().info("waiting for sensor_msgs/Joy on /joy")

    def on_joy(self, msg: Joy) -> None:
        try:
            self.hand = joy_to_hand(msg.axes, msg.buttons, self.p)
        except JoyMappingError as exc:
            self.get_logger().error(f"/joy ignored: {exc}; fix the joy.* parameters", throttle_duration_sec=5.0)
            return
        self.publish()

    def publish(self) -> None:
        if self.hand is not None:
            self.pub.publish(hand_to_msg(self.hand, self.get_clock().now().to_msg()))


def main(argv=None) -> int:
    return run_node(JoyPilotNode, argv, executor="events")


if __name__ == "__main__":
    sys.exit(main())
