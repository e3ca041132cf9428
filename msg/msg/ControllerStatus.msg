# Status of the hybrid NDI controller and its OSQP control allocation (sec:fdm, fig:cascade).
# Published by the controller on /fcs/status, one per actuator command.
# Pseudo-controls nu = [f_x (N), f_z (N), m_x (N m), m_y (N m), m_z (N m)] in the body frame B.

std_msgs/Header header             # stamp: simulation time of the state this status answers

uint8 SOLVER_SOLVED=0              # OSQP reached its tolerance
uint8 SOLVER_FALLBACK=1            # OSQP did not converge; weighted pseudo-inverse with clipping used
uint8 SOLVER_ERROR=2               # no usable solution; last command held

uint64 state_seq                   # AircraftState.seq this status answers
float64[5] nu_desired              # pseudo-controls demanded by the NDI, body frame, N and N m
float64[5] nu_achieved             # pseudo-controls the allocated actuators produce, N and N m
float64 residual_norm              # |nu_desired - nu_achieved| in the scaled allocation metric, dimensionless
uint8 solver_status                # SOLVER_* above
string solver_status_text          # solver's own status text
uint32 iterations                  # solver iterations
float64 solve_time_s               # wall time of the allocation solve, s
float64[6] hedge                   # pseudo-control hedging per channel [v_x, v_y, v_z (m/s^2), phi, theta, psi (rad/s^2)]
float64 tilt_desired_rad           # tilt demanded by the force direction, before limits, rad
float64 pitch_support_rad          # pitch offset from pitch-supported tilting, rad
string[] saturated                 # names of actuators at a position or rate limit, e.g. "thrust_3", "tilt_1"
