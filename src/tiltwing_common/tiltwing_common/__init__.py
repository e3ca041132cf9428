"""Shared plumbing of tiltwing: parameter-file loading and validation, ROS environment defaults, message conversion helpers."""
