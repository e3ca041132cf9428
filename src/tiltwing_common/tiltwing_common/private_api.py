"""The only place where the project reaches into private attributes of the libraries it uses.

Each accessor below names the library, the private attribute and why no public API serves;
it raises ``PrivateApiMissing`` (naming the attribute) instead of returning a silent default if
a library release drops or renames the attribute, and test/common/test_private_api.py checks
every attribute on real objects of the installed versions, so an upgrade that breaks one
fails there first. No import of rclpy or osqp here: the accessors take the objects.

* ``osqp_extension(solver)``: the compiled OSQP solver behind an ``osqp.OSQP`` instance
  (``solver._solver``). The allocator updates the QP data and solves through it directly: the
  Python wrapper's ``update``/``solve`` copy the arrays, clip them to its infinity and build a
  result namespace, which cost more than the solve itself at the allocation's size.
* ``time_source(node)`` and ``drop_clock_subscription(source)``: an rclpy node's
  ``_time_source`` and that source's ``_clock_sub`` (the /clock subscription of a
  use_sim_time node). rclpy has no public handle on either; tiltwing_common.ros.clock_from_stamps
  drops the subscription because the node's clock follows the stamps of the states it takes.
* ``subscription_takes_info(sub)``: whether an rclpy subscription callback takes
  (message, message info), from ``sub._callback_type``; rclpy decides it from the callback's
  signature at creation and exposes it only privately. tiltwing_common.drain needs it to call
  the callback the way rclpy's own executors would.
"""

from __future__ import annotations

from typing import Any


class PrivateApiMissing(AttributeError):
    """A private attribute the project relies on is not there (library upgrade)."""


def _get(obj: Any, name: str, library: str) -> Any:
    try:
        return getattr(obj, name)
    except AttributeError:
        raise PrivateApiMissing(
            f"{library}: {type(obj).__name__}.{name} is gone (see tiltwing_common.private_api)"
        ) from None


def osqp_extension(solver: Any) -> Any:
    """The compiled solver of a set-up ``osqp.OSQP`` (``update_data_vec``, ``update_data_mat``,
    ``solve``, ``info``, ``solution``)."""
    ext = _get(solver, "_solver", "osqp")
    if ext is None:
        raise RuntimeError("osqp_extension: the OSQP solver has not been set up")
    return ext


def time_source(node: Any) -> Any:
    """The rclpy TimeSource of ``node`` (``node._time_source``)."""
    return _get(node, "_time_source", "rclpy")


def drop_clock_subscription(node: Any, source: Any) -> None:
    """Destroy the /clock subscription a sim-time TimeSource holds for ``node`` (if any) and
    clear it in the source so that the source does not destroy it again."""
    sub = _get(source, "_clock_sub", "rclpy")
    if sub is not None:
        node.destroy_subscription(sub)
        source._clock_sub = None


def subscription_takes_info(sub: Any) -> bool:
    """True when the callback of rclpy subscription ``sub`` takes (message, message info)."""
    kind = _get(sub, "_callback_type", "rclpy")
    return kind is not type(sub).CallbackType.MessageOnly
