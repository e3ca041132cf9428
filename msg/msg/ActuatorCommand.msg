# Actuator commands from the controller to the flight dynamics (sec:config: 8 thrusts,
# 2 tilt wings, 4 elevons, plus the air brake). Published on /fcs/actuator_command.
# Propeller numbering: 1-4 front wing from left to right tip, 5-8 rear wing from left to right.
# Elevon numbering: 1 front-left, 2 front-right, 3 rear-left, 4 rear-right.

std_msgs/Header header     # stamp: simulation time of the state this command answers

float64[8] thrust_n        # commanded propeller thrust T_1..T_8, N, >= 0
float64[2] tilt_rad        # commanded wing tilt delta_w (front, rear), rad; 0 = cruise, pi/2 = hover
float64[4] elevon_rad      # commanded elevon deflection delta_e,1..4, rad; + trailing edge down
float64 airbrake_rad       # commanded air-brake deflection delta_ab, rad, [0, pi/2]
uint64 state_seq           # AircraftState.seq this command was computed from (lockstep pairing)
