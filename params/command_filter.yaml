# Pilot command filter (sec:pilotcontrol), node 'command_filter'.
# Validated against tiltwing_fcs.command_filter.COMMAND_FILTER_SCHEMA (units and ranges there).
# SI units and radians; *_min limits are negative.
command_filter:
  ros__parameters:
    stick:
      dead_zone: 0.1   # 1
      tau_s: 0.1   # s
      timeout_s: 0.5   # s
    phase:
      v_min_mps: -5.0   # m/s
      v_ht_mps: 10.0   # m/s
      v_tc_mps: 37.0   # m/s
      v_max_mps: 70.0   # m/s
      tilt_cruise_max_rad: 0.209439510239   # rad (12 deg)
    funnel:
      h_f_m: 30.0   # m
    forward:
      vdot_max_mps2: 5.0   # m/s^2
      vdot_min_mps2: -2.5   # m/s^2
      delta_th: 0.7   # 1
      k_omega: 3.0   # 1/s
      k_envelope: 1.0   # 1/s
    lateral:
      a_y_hover_max_mps2: 2.5   # m/s^2
      phi_turn_max_rad: 0.523598775598   # rad (30 deg)
      v_y_max_mps: 5.0   # m/s
      k_omega: 3.0   # 1/s
      trc_k_p: 0.3   # 1/s
      trc_k_i: 0.02   # 1/s^2
      trc_k_ff: 1.0   # 1
      trc_tau_s: 0.5   # s
      vdot_y_max_mps2: 5.0   # m/s^2
    altitude:
      hdot_max_mps: 3.0   # m/s
      hdot_min_mps: -4.0   # m/s
      k_h: 0.5   # 1/s
      k_hdot: 0.2   # 1/s
      decel_funnel_mps2: 2.5   # m/s^2
      sink_touchdown_mps: 0.3   # m/s
      ground_margin_m: 0.5   # m
      h_err_max_m: 10.0   # m
      h_max_m: 3000.0   # m
      v_z_max_mps: 5.0   # m/s
      vdot_z_max_mps2: 5.0   # m/s^2
    yaw:
      psi_dot_max_radps: 0.253072741539   # rad/s (14.5 deg/s: tab:Vars 15 deg/s less a 0.5 deg/s margin for the closed-loop overshoot; equals the controller's yaw-rate reference bound)
      integrate_turn_rate: false
    limits:
      phi_max_rad: 0.785398163397   # rad (45 deg)
      theta_max_rad: 0.261799387799   # rad (15 deg)
      phi_dot_max_radps: 0.523598775598   # rad/s (30 deg/s)
      phi_dot_tau_s: 0.1   # s: phi_dot_d = phi_d through s / (tau s + 1) (0: difference quotient); a ramp passes exactly, white noise on phi_d (the TRC answering sensor noise on v^C_y) 14x weaker than through the difference quotient
      theta_dot_max_radps: 0.0872664626   # rad/s (5 deg/s)
    position_hold:
      enabled: false
      k_p: 0.3   # 1/s
      v_max_mps: 1.5   # m/s
      capture_speed_mps: 0.5   # m/s
    dt_s: 0.01   # s
