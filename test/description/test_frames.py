"""NED/FRD to ENU/FLU (REP 103) against hand-derived values, and against the fdm's own rotation
matrix for arbitrary attitudes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tiltwing_description.frames import (
    Q_MAP_NED,
    orientation_enu_flu,
    position_enu,
    quat_multiply,
    quat_to_matrix,
    specific_force_flu_mps2,
    vector_flu,
)

DEG = math.pi / 180.0
TOL = 1e-12  # exact arithmetic on sines and cosines of the given angles: only round-off


def ros_rpy(q):
    """(roll, pitch, yaw) of an (x, y, z, w) quaternion in the ROS (fixed-axis ZYX) convention."""
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def body_x_in_enu(euler):
    return quat_to_matrix(orientation_enu_flu(euler))[:, 0]


def test_heading_north_points_base_link_x_along_enu_y():
    assert body_x_in_enu((0.0, 0.0, 0.0)) == pytest.approx([0.0, 1.0, 0.0], abs=TOL)
    assert ros_rpy(orientation_enu_flu((0.0, 0.0, 0.0)))[2] == pytest.approx(90 * DEG, abs=TOL)


def test_heading_east_is_enu_yaw_zero_and_west_is_180():
    assert body_x_in_enu((0.0, 0.0, 90 * DEG)) == pytest.approx([1.0, 0.0, 0.0], abs=TOL)
    assert ros_rpy(orientation_enu_flu((0.0, 0.0, 90 * DEG)))[2] == pytest.approx(0.0, abs=TOL)
    assert abs(ros_rpy(orientation_enu_flu((0.0, 0.0, -90 * DEG)))[2]) == pytest.approx(math.pi, abs=TOL)


def test_nose_up_is_negative_ros_pitch_and_right_wing_down_positive_roll():
    # theta +10 deg (nose up) heading east: body x rises, FLU pitch about y (left) is -10 deg
    q = orientation_enu_flu((0.0, 10 * DEG, 90 * DEG))
    assert quat_to_matrix(q)[:, 0] == pytest.approx([math.cos(10 * DEG), 0.0, math.sin(10 * DEG)], abs=TOL)
    assert ros_rpy(q) == pytest.approx((0.0, -10 * DEG, 0.0), abs=TOL)
    # phi +20 deg (right wing down) heading east: the left wing (FLU +y) rises
    q = orientation_enu_flu((20 * DEG, 0.0, 90 * DEG))
    assert quat_to_matrix(q)[:, 1] == pytest.approx([0.0, math.cos(20 * DEG), math.sin(20 * DEG)], abs=TOL)
    assert ros_rpy(q) == pytest.approx((20 * DEG, 0.0, 0.0), abs=TOL)


def test_position_and_vectors():
    # 100 m north, 20 m east, 50 m up (z_n = -50)
    assert position_enu((100.0, 20.0, -50.0)) == pytest.approx([20.0, 100.0, 50.0], abs=TOL)
    # body rates p, q, r (FRD) -> (p, -q, -r) in FLU
    assert vector_flu((0.1, 0.2, 0.3)) == pytest.approx([0.1, -0.2, -0.3], abs=TOL)


def test_hover_specific_force_is_plus_g_up_in_flu():
    # at rest or in hover n^B = (0, 0, -1) (eq:loadfactor): an accelerometer reads +g along FLU z
    assert specific_force_flu_mps2((0.0, 0.0, -1.0)) == pytest.approx([0.0, 0.0, 9.81], abs=TOL)


def test_map_ned_axes():
    # map_ned's x (north) is map's y, its y (east) map's x, its z (down) map's -z
    assert quat_to_matrix(Q_MAP_NED) == pytest.approx(np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]]), abs=TOL)


angles = st.tuples(st.floats(-math.pi, math.pi), st.floats(-1.5, 1.5), st.floats(-math.pi, math.pi))


@settings(deadline=None)  # no timing threshold: the first example imports the fdm (numba)
@given(angles)
def test_orientation_equals_the_fdm_rotation_matrix(euler):
    """Independent route: the fdm's R_NB (rigid_body) sandwiched between the axis permutations."""
    from tiltwing_common.frames import rotation_nb_matrix

    enu_from_ned = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1.0]])
    want = enu_from_ned @ rotation_nb_matrix(np.array(euler)) @ np.diag([1.0, -1.0, -1.0])
    q = orientation_enu_flu(euler)
    assert q[3] >= 0.0
    # 1e-12: products of a few unit-magnitude terms, round-off only
    assert quat_to_matrix(q) == pytest.approx(want, abs=1e-12)
    # and ENU -> base_link composes as map -> map_ned -> (NED attitude) -> FRD -> FLU
    assert quat_to_matrix(quat_multiply(q, (1.0, 0.0, 0.0, 0.0))) == pytest.approx(
        enu_from_ned @ rotation_nb_matrix(np.array(euler)), abs=1e-12
    )
