"""tiltwing_common.private_api against the installed rclpy and osqp: every private attribute the
project uses is there and means what the accessor assumes. A library upgrade that drops or
renames one fails here, by name, instead of somewhere deep in a graph run."""

import numpy as np
import pytest
import scipy.sparse as sp

from tiltwing_common import private_api


def test_a_missing_attribute_raises_by_name():
    with pytest.raises(private_api.PrivateApiMissing, match="_solver"):
        private_api.osqp_extension(object())
    with pytest.raises(private_api.PrivateApiMissing, match="_time_source"):
        private_api.time_source(object())


def test_osqp_extension_solves_the_problem_set_up_in_the_wrapper():
    """min x^2 + (y - 1)^2 subject to x + y >= 2: x = 0.5, y = 1.5 by hand (Lagrange)."""
    import osqp

    solver = osqp.OSQP()
    solver.setup(
        P=sp.csc_matrix(2.0 * np.eye(2)),
        q=np.array([0.0, -2.0]),
        A=sp.csc_matrix([[1.0, 1.0]]),
        l=np.array([2.0]),
        u=np.array([np.inf]),
        verbose=False,
        eps_abs=1e-9,
        eps_rel=1e-9,
        polishing=True,
    )
    ext = private_api.osqp_extension(solver)
    for name in ("update_data_vec", "update_data_mat", "solve"):
        assert callable(getattr(ext, name)), name
    ext.solve()
    assert ext.info.status_val == osqp.SolverStatus.OSQP_SOLVED
    # 1e-6: OSQP's ADMM tolerance is 1e-9 on the residuals, polishing makes the solution exact
    # to round-off; 1e-6 leaves room for a build without polishing
    assert np.asarray(ext.solution.x) == pytest.approx([0.5, 1.5], abs=1e-6)


@pytest.fixture
def rclpy_context():
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    rclpy.shutdown(context=context)


def test_rclpy_time_source_and_clock_subscription(rclpy_context):
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    node = Node("private_api_probe", context=rclpy_context, parameter_overrides=[Parameter("use_sim_time", value=True)])
    try:
        source = private_api.time_source(node)
        assert source.ros_time_is_active
        clock_subs = [s for s in node.subscriptions if s.topic_name == "/clock"]
        assert len(clock_subs) == 1 and source._clock_sub is clock_subs[0]
        private_api.drop_clock_subscription(node, source)
        assert source._clock_sub is None
        assert not [s for s in node.subscriptions if s.topic_name == "/clock"]
    finally:
        node.destroy_node()


def test_rclpy_subscription_callback_kind(rclpy_context):
    from rclpy.node import Node
    from std_msgs.msg import Empty

    node = Node("private_api_probe_subs", context=rclpy_context)
    try:
        plain = node.create_subscription(Empty, "probe", lambda msg: None, 1)
        with_info = node.create_subscription(Empty, "probe", lambda msg, info: None, 1)
        assert not private_api.subscription_takes_info(plain)
        assert private_api.subscription_takes_info(with_info)
    finally:
        node.destroy_node()
