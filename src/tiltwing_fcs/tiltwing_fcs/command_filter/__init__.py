"""Pilot command filter of sec:pilotcontrol: stick conditioning, hover damping (eq:hover_damping),
HAT funnel, TRC (eq:trc_filter), altitude, forward, lateral (eq:phi_dot_turn) and yaw/course
filters, the inceptor guard, chained by CommandFilter. Pure Python (no rclpy)."""

from .filter import CommandFilter
from .guard import GuardResult, InceptorGuard
from .schema import COMMAND_FILTER_SCHEMA

__all__ = ["COMMAND_FILTER_SCHEMA", "CommandFilter", "InceptorGuard", "GuardResult"]
