# Inner flight controller of the tandem tilt-wing (sec:fdm, sec:refmodel, fig:cascade): reference
# models, hybrid NDI, tilt feedback with pitch support, OSQP allocation. Node 'controller'
# (tiltwing_fcs.controller_node); every key is validated against tiltwing_fcs.controller.CONTROLLER_SCHEMA
# (unit, range and meaning are declared there). SI units and radians (degrees in comments only).
#
# Allocation axis priority (alloc.priority_weights = [f_x, f_z, m_x, m_y, m_z]): roll and pitch
# moments are kept longest (100), then vertical force f_z (10) and yaw moment m_z (10); forward force
# f_x (1) gives first when the demand cannot be met. Preferred setting: thrusts at their mean, elevons
# and air brake at 0, with the small weights alloc.pref_weight_*.
controller:
  ros__parameters:
    ref:
      vel:
        omega_radps: [1.2, 1.5, 1.5]  # omega_0 of v^C_x, v^C_y, v^C_z [rad/s]
        zeta: [0.9, 0.9, 0.9]  # zeta of v^C_x, v^C_y, v^C_z
        lo_mps: [-4.5, -5.0, -5.0]  # lower bound of v^C_d (V_min -5 m/s of tab:Vars with a 0.5 m/s margin for the closed-loop overshoot) [m/s]
        hi_mps: [69.0, 5.0, 5.0]  # upper bound of v^C_d (V_max 70 m/s of tab:Vars with a 1 m/s margin) [m/s]
        rate_lo_mps2: [-2.5, -2.5, -5.0]  # lower bound of d v^C_ref/dt (tab:Vars) [m/s^2]
        rate_hi_mps2: [5.0, 2.5, 5.0]  # upper bound of d v^C_ref/dt (tab:Vars) [m/s^2]
        acc_max_mps3: [5.0, 5.0, 5.0]  # bound of d^2 v^C_ref/dt^2 (tab:Vars RC of v_dot_d) [m/s^3]
      att:
        omega_radps: [2.5, 2.0, 1.5]  # omega_0 of phi, theta, psi [rad/s]
        zeta: [0.9, 0.9, 0.9]  # zeta of phi, theta, psi
        max_rad: [0.785398, 0.261799]  # bound of |phi_d|, |theta_d| (tab:Vars 45, 15 deg) [rad]
        rate_max_radps: [0.523599, 0.069813, 0.253073]  # bound of the Euler reference rates (30, 4.0, 14.5 deg/s: tab:Vars 30, 5, 15 deg/s with margins of 1.0 deg/s on pitch rate, which the tilt sweep through the stall corridor overshoots by up to 0.8 deg/s, and 0.5 deg/s on yaw rate, for the closed-loop overshoot) [rad/s]
        acc_max_radps2: [0.174533, 0.0872665, 0.174533]  # bound of the Euler reference accelerations (10, 5, 10 deg/s^2: tab:Vars 10 deg/s^2; pitch at half: the pitch support steps the pitch input by up to 10 deg while the tilt sweeps the stall corridor at its rate limit, where the closed loop overshoots the pitch-rate reference) [rad/s^2]
      coord_v_min_mps: 10.0  # turn coordination off at and below this v^C_x,ref (V_h/t) [m/s]
      coord_v_full_mps: 20.0  # turn coordination fully on from this v^C_x,ref [m/s]
    ndi:
      k_v_per_s: [1.2, 1.0, 1.5]  # velocity error gain K_v (x, y, z in C) [1/s]
      k_i_v_per_s2: [0.2, 0.0, 0.3]  # velocity error integral gain K_i (x, y, z) [1/s^2]
      int_max_mps: 3.0  # bound of each velocity error integral [m/s]
      force_residual_tau_s: 0.1  # low-pass time constant of the measured-minus-model body force f_x, f_z: gusts and model error reach the velocity loop below 1.6 Hz, not step by step through the actuator-lag credit (0: the measured force alone, purely incremental; CONTROLLER.md step 2) [s]
      k_p_att_per_s2: [16.0, 16.0, 6.0]  # Euler angle error gain K_p [1/s^2]
      k_d_att_per_s: [7.0, 7.0, 4.5]  # Euler rate error gain K_d [1/s]
      k_vy_roll_per_s: 0.0  # hover roll feedback per v^C_y error in atan((psi_dot v^C_x + k e_vy) / g); 0 behind the command filter, whose TRC (eq:trc_filter) is the v^C_y loop (0.3 or 0.5 on top of it diverged after lateral reversals in hover) [1/s]
      roll_corr_max_rad: 0.174533  # bound of the hover roll correction (frame-rotation term plus any v^C_y feedback) [rad]
    tilt:
      pitch_support_gain: 1.0  # pitch per radian of tilt deficit (0 disables pitch support)
      pitch_support_max_rad: 0.174533  # bound of the pitch support [rad]
      pitch_support_h_full_m: 5.0  # gear height above terrain from which the full pitch support is allowed; it fades linearly below [m]
      pitch_support_h_zero_m: 0.5  # gear height at and below which there is no pitch support: a touchdown level on the skids, not nose-up on the rear ones [m]
      schedule_v_mps: [0.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 35.5, 37.0, 40.0, 50.0, 60.0, 70.0]  # speeds of the preferred-tilt schedule: the transition corridor (tiltwing_fdm.trim.trim_corridor, `tiltwing trim`) [m/s]
      schedule_rad: [1.5708, 1.2434, 1.0666, 0.8936, 0.7362, 0.6007, 0.4889, 0.4712, 0.2094, 0.1419, 0.0791, 0.0443, 0.0234]  # preferred tilt at those speeds (90, 71.2, 61.1, 51.2, 42.2, 34.4, 28.0, 27.0, 12.0, 8.1, 4.5, 2.5, 1.3 deg) [rad]
      schedule_weight: 2.0  # weight of the pull towards the scheduled tilt (relative to the force error in units of m g), times min(1, (v^C_x / v_direction_full)^2)
      v_direction_full_mps: 30.0  # below this v^C_x the tilt follows the thrust-direction law alone [m/s]
      v_direction_off_mps: 45.0  # above this v^C_x the tilt follows the Newton force step alone [m/s]
      newton_step_max_rad: 0.523599  # bound of the tilt demand relative to the actual tilt [rad]
    alloc:
      priority_weights: [1.0, 10.0, 100.0, 100.0, 10.0]  # axis weights [f_x, f_z, m_x, m_y, m_z]; larger = kept longer (f_x gives first)
      nu_scale: [7355.0, 7355.0, 4000.0, 4000.0, 4000.0]  # row scales of [f_x, f_z, m_x, m_y, m_z] [N, N m]
      pref_weight_thrust: 0.01  # weight of thrusts at their common mean (it alone holds the thrust combinations no pseudo-control sees: CONTROLLER.md step 5)
      lag_credit: 1.0  # share of the actuator lag the allocation counts (0: a commanded change arrives within the step; 1: only g = 1 - exp(-dt/tau) of it)
      pref_weight_elevon: 0.001  # weight of elevons at 0
      pref_weight_airbrake: 0.01  # weight of the air brake at 0
      eps_abs: 1.0e-04  # OSQP absolute tolerance (scaled variables: 1e-4 of an actuator range, 0.125 N of thrust; 0.7 N and 0.4 N m of the pseudo-controls). With sensor noise and turbulence 1e-5 cost twice the iterations and ten times the fallbacks for no change the aircraft feels (docs/performance.md)
      eps_rel: 1.0e-04  # OSQP relative tolerance
      max_iter: 4000  # OSQP iteration limit; beyond it the fallback is used
      rho: 0.1  # OSQP ADMM step rho
      check_termination: 25  # OSQP checks termination every this many iterations (its default). 5 stopped a still-air QP at about 10 instead of 25 iterations but saved no time measurably (each check costs residuals and the duality gap) and, solving each QP only just to tolerance, cleared 12 fewer of the robustness campaign's 200 runs (docs/performance.md)
    hedge:
      max: [3.0, 3.0, 3.0, 1.0, 1.0, 1.0]  # bound of the hedge per channel [v_x, v_y, v_z, phi, theta, psi] [m/s^2, rad/s^2]
      relaxation: 0.5  # share k of the last deficit in the hedge, h <- (1 - k) h + k deficit: 0.5 settles a saturated channel in one step, where 1 (the deficit itself) rings at half the step rate (CONTROLLER.md step 6)
    ground:                 # weight on wheels (src/tiltwing_fcs/tiltwing_fcs/CONTROLLER.md "Ground handling")
      liftoff_hdot_mps: 0.1  # on the ground, a commanded climb rate above this lifts off; at or below it the ground hold applies [m/s]
      level_rad: 0.0872664626  # the ground hold needs roll and pitch within this of level (5 deg) [rad]
      idle_thrust_n: 0.0  # thrust per propeller at ground idle [N]
      thrust_down_rate_nps: 400.0  # each thrust falls to ground idle at this rate in the ground hold (2.3 s from hover thrust) [N/s]
      thrust_equalise_rate_nps: 2000.0  # each thrust's difference from the mean of the eight closes at this rate in the ground hold [N/s]
    command_wait_s: 0.2  # wall time to wait for the FcsCommand of a state before using the latest one [s]
