# Actual actuator positions inside the flight dynamics (sec:config: 8 thrusts,
# 2 tilt wings, 4 elevons, plus the air brake). Part of AircraftState.
# Propeller numbering: 1-4 front wing from left to right tip, 5-8 rear wing from left to right.
# Elevon numbering: 1 front-left, 2 front-right, 3 rear-left, 4 rear-right.

std_msgs/Header header     # stamp: simulation time

float64[8] thrust_n        # actual propeller thrust T_1..T_8, N, >= 0
float64[2] tilt_rad        # actual wing tilt delta_w (front, rear), rad; 0 = cruise, pi/2 = hover
float64[4] elevon_rad      # actual elevon deflection delta_e,1..4, rad; + trailing edge down
float64 airbrake_rad       # actual air-brake deflection delta_ab, rad, [0, pi/2]
