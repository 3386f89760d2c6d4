"""Analytic inverse kinematics (thesis section 4).

Closed-form solvers for the 3R planar arm, the redundant 3R, the Barrett WAM
(with the swivel-angle family, its optimisation and the feasible bands) and the
laparoscopic arm. Every solver returns a list of :class:`AnalyticSolution`,
best first (within limits first, then by cost); an unreachable goal gives an
empty list, not an error. A robot of another family raises
:class:`smoothik.AnalyticNotApplicableError`.

>>> import numpy as np, smoothik as sik
>>> robot = sik.robots.wam()
>>> goal = robot.fk([0.1, 0.5, 0.2, 1.2, 0.3, 0.4, 0.1])
>>> best = sik.analytic.wam(robot, goal)[0]
>>> bool(np.allclose(robot.fk(best.q), goal, atol=1e-9))
True

The 6R families are recognised from the joint axes (``robot.analytic_family``:
``"ur"`` for axes 2-4 parallel, ``"spherical_wrist"`` for a spherical wrist with
intersecting shoulder axes, else None) and :func:`solve` gives every solution:

>>> ur5 = sik.robots.ur5()
>>> ur5.analytic_family
'ur'
>>> pose = ur5.fk([0.3, -1.1, 1.4, -0.6, 1.2, 0.4])
>>> solutions = sik.analytic.solve(ur5, pose)
>>> len(solutions), all(np.allclose(ur5.fk(s.q), pose, atol=1e-9) for s in solutions)
(8, True)
"""

from smoothik._core import AnalyticSolution
from smoothik._core import analytic_laparoscopic as laparoscopic
from smoothik._core import analytic_planar3r as planar3r
from smoothik._core import analytic_redundant3r as redundant3r
from smoothik._core import analytic_redundant3r_interval as redundant3r_interval
from smoothik._core import analytic_solve as solve
from smoothik._core import analytic_solve_singular as solve_singular
from smoothik._core import analytic_wam as wam
from smoothik._core import analytic_wam_at_swivel as wam_at_swivel
from smoothik._core import analytic_wam_continuous as wam_continuous
from smoothik._core import analytic_wam_feasible_bands as wam_feasible_bands
from smoothik._core import analytic_wam_fixed as wam_fixed
from smoothik._core import analytic_wam_search as wam_search
from smoothik._core import analytic_wam_self_motion as wam_self_motion
from smoothik._core import analytic_wam_swivel_angle as wam_swivel_angle

__all__ = [
    "AnalyticSolution",
    "laparoscopic",
    "planar3r",
    "redundant3r",
    "redundant3r_interval",
    "solve",
    "solve_singular",
    "wam",
    "wam_at_swivel",
    "wam_continuous",
    "wam_feasible_bands",
    "wam_fixed",
    "wam_search",
    "wam_self_motion",
    "wam_swivel_angle",
]
