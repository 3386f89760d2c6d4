"""The operator bindings behind Figures 30 and 34-36 against their closed forms."""

import numpy as np
import pytest

import smoothik as sik
from smoothik._core import activation, operator_gains, smooth_filter


def test_smooth_filter_closed_form():
    """h(0) = sigma0, h(s) > s, and h(s) - s -> 0 (section 5.4.1)."""
    assert smooth_filter(0.0, 10.0, 0.005) == pytest.approx(0.005)
    for s in (1e-4, 1e-2, 0.5):
        h = smooth_filter(s, 10.0, 0.005)
        assert h == pytest.approx((s**3 + 10 * s**2 + 2 * s + 0.01) / (s**2 + 10 * s + 2))
        assert h > s
    assert smooth_filter(1e3, 10.0, 0.005) - 1e3 < 1e-4


def test_activation_shape():
    """0 mid-range, 1 on and beyond the limits, rising inside the band (eq. 28)."""
    assert activation(0.0, -1.0, 1.0, 0.1) == 0.0
    assert activation(1.0, -1.0, 1.0, 0.1) == 1.0 == activation(-1.5, -1.0, 1.0, 0.1)
    inside = [activation(q, -1.0, 1.0, 0.1) for q in np.linspace(0.81, 0.99, 10)]
    assert all(0.0 <= a <= 1.0 for a in inside) and np.all(np.diff(inside) >= 0)


def test_operator_gains_match_closed_forms():
    """pinv 1/s, dls s/(s^2 + l^2), smooth filter 1/h(s), over the 4R's J."""
    robot = sik.robots.planar4r()
    J = robot.task_jacobian([0.3, 0.2, 0.1, 0.05], "planar_position")
    s_np = np.linalg.svd(J, compute_uv=False)
    s, g, cond = operator_gains(J, "pinv")
    np.testing.assert_allclose(s, s_np, rtol=1e-9)
    np.testing.assert_allclose(g, 1 / s, rtol=1e-9)
    assert cond == pytest.approx(s[0] / s[-1])
    _, g, _ = operator_gains(J, "dls", lam=0.01)
    np.testing.assert_allclose(g, s / (s**2 + 1e-4), rtol=1e-9)
    _, g, _ = operator_gains(J, "smooth_filter", nu=10.0, sigma0=0.005)
    np.testing.assert_allclose(g, [1 / smooth_filter(x, 10.0, 0.005) for x in s], rtol=1e-12)


def test_operator_gains_bad_input():
    """Unknown operators and bad shapes raise the library's errors."""
    with pytest.raises(sik.UnknownMethodError):
        operator_gains(np.eye(2), "nope")
    with pytest.raises(sik.WrongShapeError):
        operator_gains(np.ones((7, 3)), "pinv")
    with pytest.raises(sik.NonFiniteError):
        operator_gains([[np.nan, 0.0], [0.0, 1.0]], "pinv")
