# Active side stick (package force_feedback, node active_stick): Force-Feedback subsection of
# sec:pilotcontrol. Schema with ranges and meanings: force_feedback.active_stick.ACTIVE_STICK_SCHEMA.
active_stick:
  ros__parameters:
    backend: virtual          # virtual (stick model driven by /pilot/hand) or evdev (real FF joystick)
    rate_hz: 100.0            # stick step rate on simulation time (trigger: timer)
    trigger: timer            # timer, or state (one step per /fdm/state)
    hand_timeout_s: 0.5       # no /pilot/hand for this long: hand off
    hand_wait_s: 0.0          # lockstep, trigger state: wall s a state waits for its hand (launch sets it)
    cue:
      v_ht_mps: 10.0          # V_h/t (sec:config)
      v_tc_mps: 37.0          # V_t/c (sec:config)
      dv_ffb_mps: 5.0         # Delta V_ffb, blending width at the transition-band borders
      capture_margin_mps: 1.5 # Delta V_cap: zero-point band widened at both ends (0: the paper's law; cue_laws docstring)
      phi_lim_deg: 15.0       # phi_lim < phi_max
      phi_max_deg: 45.0       # phi_max (tab:Vars)
      base_resistance: 0.25   # the paper's base resistance
      accel_sign_deadband_mps2: 0.05   # |commanded vdot_x| up to this: sign = 0
      lat_zero_point_direction: with_roll
    stick:
      mass_kg: 0.2            # equivalent grip mass per full deflection
      stiffness_max_n: 40.0   # spring stiffness at resistance 1, N per full deflection
      damping_ratio: 0.7      # released stick returns to delta_0 with this damping
      grip_stiffness_n: 2000.0  # hand grip holding a position: 2 % give against the full spring
      grip_damping_ratio: 0.7
      heave_threshold: 0.5
    evdev:
      device_path: ""         # empty: first force-feedback joystick found
      axis_x: ABS_Y
      axis_y: ABS_X
      axis_z: ABS_RZ
      axis_heave: ABS_HAT0Y
      sign_x: -1.0
      sign_y: 1.0
      sign_z: 1.0
      sign_heave: -1.0
      coeff_max: 1.0
      saturation: 1.0
      damper_coeff: 0.2
      min_upload_interval_s: 0.05
      upload_tolerance: 0.005
