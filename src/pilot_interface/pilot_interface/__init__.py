"""Pilot sources for tiltwing: scripted mission pilot (YAML), sensor_msgs/Joy and local joystick input, keyboard input."""
