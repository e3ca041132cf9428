"""Active side stick of tiltwing: force-feedback cue laws (zero point, resistance), virtual stick model, evdev force-feedback joystick bridge, and the active_stick node."""
