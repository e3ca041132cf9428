# Output of the pilot command filter (sec:command_filtering) and input of the controller's
# reference models (sec:refmodel). Published on /fcs/command at the controller rate.
# Control frame C (eq:vc): heading-aligned, x forward-horizontal, y right, z down.

std_msgs/Header header                 # stamp: simulation time

# What each channel commands (one value per channel in channel_mode).
uint8 CMD_VELOCITY=0                   # the desired velocity v_c_d is tracked
uint8 CMD_ACCELERATION=1               # an acceleration is commanded; v_c_d is its integral
uint8 CMD_ANGLE=2                      # the desired angle in euler_d is tracked
uint8 CMD_RATE=3                       # an angular rate is commanded; euler_d is its integral

# Flight phase (reported only, never used to switch semantics); same values as AircraftState.
uint8 PHASE_HOVER=0
uint8 PHASE_TRANSITION=1
uint8 PHASE_CRUISE=2

geometry_msgs/Vector3 v_c_d_mps        # desired velocity in frame C, m/s
geometry_msgs/Vector3 v_c_dot_d_mps2   # desired acceleration in frame C (feed-forward), m/s^2
geometry_msgs/Vector3 euler_d_rad      # desired roll phi, pitch theta, heading psi, rad
geometry_msgs/Vector3 euler_dot_d_radps # desired Euler-angle rates, rad/s
uint8[6] channel_mode                  # channels [v_x, v_y, v_z, phi, theta, psi]: CMD_* above
float64 h_com_m                        # commanded altitude (positive up), m
float64 h_dot_com_mps                  # commanded climb rate (positive up), m/s
float64 psi_dot_c_radps                # commanded turn rate (eq:phi_dot_turn), rad/s
uint8 phase                            # PHASE_* above
float64 hat_funnel_eta                 # HAT funnel factor eta(h_HAT), [0, 1]
float64[4] stick_conditioned           # dx, dy, dz, dh after dead zone, rescale and low-pass, [-1, 1]
bool stick_released                    # true when the inceptor is stale, invalid or released
