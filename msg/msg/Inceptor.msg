# Pilot inceptor deflections as they enter the command filter (sec:pilotcontrol,
# tab:inceptor_assignment). All deflections are normalised to [-1, 1], dimensionless.
# Published by the active stick (or a pilot source) on /pilot/stick.

std_msgs/Header header   # stamp: simulation time of the sample; frame_id unused

float64 dx               # longitudinal stick, [-1, 1]; + forward = accelerate forward (v^C_x)
float64 dy               # lateral stick, [-1, 1]; + right = sideward acceleration / roll right
float64 dz               # yaw twist, [-1, 1]; + right = heading rate to the right (psi increasing)
float64 dh               # heave switch, [-1, 1]; + climb, - sink, 0 = hold altitude
bool hand_on             # true while a hand holds the stick; false = released (stick at its zero point)
