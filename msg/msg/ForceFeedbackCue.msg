# Force-feedback cue of the active side stick (Force-Feedback subsection of sec:pilotcontrol),
# per stick axis x (longitudinal), y (lateral), z (yaw twist). Published on /force_feedback/cue.

std_msgs/Header header       # stamp: simulation time

float64[3] zero_point        # delta_0 per axis x, y, z: neutral point the spring pulls to, [-1, 1]
float64[3] resistance        # R per axis x, y, z: cue resistance, [0, 1] (added on top of the base resistance)
float64 base_resistance      # base resistance always applied, [0, 1] (the paper uses 0.25)
