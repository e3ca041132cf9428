# The pilot's hand acting on the active side stick (force_feedback), per stick axis
# x (longitudinal), y (lateral), z (yaw twist). Published by a pilot source on /pilot/hand.

std_msgs/Header header   # stamp: simulation time

uint8 MODE_FORCE=0       # the hand applies force_n; the stick moves under spring, damper and hand force
uint8 MODE_POSITION=1    # the hand holds position through a grip of finite stiffness

bool hand_on             # false: hand off the stick; the stick returns to its zero point delta_0 by itself
uint8[3] mode            # per axis x, y, z: MODE_FORCE or MODE_POSITION
float64[3] force_n       # per axis x, y, z: hand force, N (+ in the + deflection direction); used in MODE_FORCE
float64[3] position      # per axis x, y, z: deflection the hand aims to hold, [-1, 1]; used in MODE_POSITION
float64 dh               # heave switch: -1 (sink), 0 (hold), +1 (climb); three positions, no feedback
