# Pilot sources (package pilot_interface). Schemas with ranges and meanings:
# pilot_interface.pilot_schema. Each pilot is its own executable publishing /pilot/hand.
scripted_pilot:
  ros__parameters:
    rate_hz: 50.0             # /pilot/hand rate on simulation time
    script_path: ""           # empty: params/missions/paper_mission.yaml (sec:res:sim)
    exit_when_done: false     # true: exit 0 when the script completes, 1 when a segment timed out

recorded_pilot:
  ros__parameters:
    rate_hz: 50.0
    hand_path: ""             # hand recording (CSV) written by `tiltwing refly` from a bag's /pilot/hand
    exit_when_done: false     # true: exit 0 once the recording has been flown to its end

joy_pilot:
  ros__parameters:
    rate_hz: 50.0
    joy:                      # sensor_msgs/Joy axes/buttons (ROS joy convention: left/forward are +)
      axis_x: 1
      axis_y: 0
      axis_z: 2
      scale_x: 1.0
      scale_y: -1.0
      scale_z: -1.0
      button_climb: 4
      button_sink: 2
      axis_heave: -1          # e.g. 5 for a hat axis; -1: use the buttons
      scale_heave: 1.0
      button_release: -1

joystick_pilot:
  ros__parameters:
    rate_hz: 50.0
    evdev:
      device_path: ""         # empty: first joystick found
      axis_x: ABS_Y
      axis_y: ABS_X
      axis_z: ABS_RZ
      axis_heave: ABS_HAT0Y
      sign_x: -1.0
      sign_y: 1.0
      sign_z: 1.0
      sign_heave: -1.0

keyboard_pilot:
  ros__parameters:
    rate_hz: 50.0
    keyboard:
      step: 0.1
