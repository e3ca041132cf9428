"""HAT funnel eta(h_HAT) = ([h_HAT / h_f]_0^1)^2 (sec:pilotcontrol)."""

import pytest

from tiltwing_fcs.command_filter.funnel import funnel_eta


@pytest.mark.parametrize(
    "h, eta", [(0.0, 0.0), (-1.0, 0.0), (7.5, 0.0625), (15.0, 0.25), (30.0, 1.0), (30.0001, 1.0), (500.0, 1.0)]
)
def test_funnel_values_with_h_f_30(h, eta):
    assert funnel_eta(h, 30.0) == pytest.approx(eta)


def test_funnel_is_continuous_at_h_f_and_at_zero():
    assert funnel_eta(30.0 - 1e-9, 30.0) == pytest.approx(1.0, abs=1e-9)
    assert funnel_eta(1e-9, 30.0) == pytest.approx(0.0, abs=1e-9)
