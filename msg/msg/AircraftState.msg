# Full aircraft state and derived outputs of the flight dynamics (sec:fdm, eq:sys6dof,
# eq:loadfactor, eq:vc). Published by the fdm on /fdm/state at every integration step.
# Frames: N = North-East-Down, B = body (x forward, y right, z down), C = control frame (eq:vc).

std_msgs/Header header                 # stamp: simulation time; frame_id "map_ned" (the TF frame of N)

uint8 PHASE_HOVER=0                    # V_min <= v^C_x <= V_h/t
uint8 PHASE_TRANSITION=1               # between hover and cruise
uint8 PHASE_CRUISE=2                   # V_t/c <= v^C_x <= V_max and tilt <= 12 deg

uint64 seq                             # integration step counter, starts at 0
geometry_msgs/Point r_n_m              # position in N relative to the origin on the ground, m
geometry_msgs/Vector3 euler_rad        # roll phi, pitch theta, yaw psi (N to B), rad
geometry_msgs/Vector3 v_b_mps          # velocity w.r.t. N, in B, m/s
geometry_msgs/Vector3 omega_b_radps    # angular rate w.r.t. N, in B, rad/s
geometry_msgs/Vector3 v_c_mps          # velocity in the control frame C (eq:vc), m/s
geometry_msgs/Vector3 v_n_mps          # velocity in N, m/s
geometry_msgs/Vector3 n_b              # load factor in B (eq:loadfactor, inertial d/dt: specific force), g (1 g = 9.81 m/s^2); rest (0, 0, -1)
float64 v_cas_mps                      # calibrated airspeed, m/s
float64 v_tas_mps                      # true airspeed, m/s
float64 v_gnd_mps                      # ground speed (horizontal), m/s
float64 gamma_rad                      # flight-path angle, rad (+ climbing)
float64 chi_rad                        # flight-path course, rad
float64 alpha_rad                      # angle of attack, rad
float64 beta_rad                       # sideslip angle, rad
float64 altitude_m                     # altitude above the origin (-r^N_z), m
float64 h_hat_m                        # height above terrain of the landing gear, m, >= 0
bool on_ground                         # true while any landing-gear leg carries load
uint8 phase                            # PHASE_* above
ActuatorState actuators                # actual actuator positions
geometry_msgs/Vector3 wind_n_mps        # velocity of the air at the CG in N (steady + gust + turbulence), m/s; zeros when the environment is off
float64 power_kw                       # total electrical power drawn by the motors, kW
float64 energy_kwh                     # electrical energy used since the start, kWh
