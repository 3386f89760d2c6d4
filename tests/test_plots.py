"""The figure helpers draw real data without error and save PNGs."""

import numpy as np

import smoothik as sik
from smoothik import plots


def test_scenario_figure_saves_png(tmp_path):
    """The four-panel figure of a (synthetic) trace renders and is written as PNG."""
    robot = sik.robots.planar4r()
    qs = np.linspace(np.zeros(4), [1.2, -0.4, 0.3, 0.2], 12)
    errors = np.geomspace(1.0, 1e-4, 12)
    fig = plots.scenario_figure(robot, qs, errors, np.ones(12), "test", goal=[0.0, 1.0])
    path = tmp_path / "scenario.png"
    fig.savefig(path)
    assert path.stat().st_size > 10_000
    assert len(fig.axes) == 4


def test_arm_points_follow_the_chain():
    """The drawn arm starts at the base and ends at the tool."""
    robot = sik.robots.planar4r()
    q = np.array([0.3, 0.2, -0.1, 0.4])
    pts = plots.arm_points(robot, q)
    np.testing.assert_allclose(pts[0], robot.base[:3, 3])
    np.testing.assert_allclose(pts[-1], robot.fk(q)[:3, 3])
    lengths = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    np.testing.assert_allclose(lengths[lengths > 1e-12], [0.4, 0.3, 0.2, 0.1], atol=1e-12)


def test_potential_and_ellipse_figures(tmp_path):
    """Figures 3 and 2 render; the ellipse figure uses the planar Jacobian."""
    plots.joint_limit_potential_figure().savefig(tmp_path / "potential.png")
    robot = sik.robots.planar4r()
    qs = np.array([[0.2, 0.5, 0.5, 0.5], [0.5, 0.8, -0.4, 0.2], [0.0, 0.1, 0.1, 0.1]])
    fig = plots.manipulability_ellipses_figure(robot, qs)
    fig.savefig(tmp_path / "ellipses.png")
    assert (tmp_path / "ellipses.png").stat().st_size > 10_000
