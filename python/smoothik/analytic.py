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
intersecting shoulder axes, else None) and :func:`solve` gives every solution
(``self_collision=False``: every kinematic one; by default a robot with a
collision model gets only those free of self-collision by its proxies, each
with its ``distance``):

>>> ur5 = sik.robots.ur5()
>>> ur5.analytic_family
'ur'
>>> pose = ur5.fk([0.3, -1.1, 1.4, -0.6, 1.2, 0.4])
>>> solutions = sik.analytic.solve(ur5, pose, self_collision=False)
>>> len(solutions), all(np.allclose(ur5.fk(s.q), pose, atol=1e-9) for s in solutions)
(8, True)
>>> free = sik.analytic.solve(ur5, pose)
>>> len(free), all(s.distance >= 0 for s in free)
(7, True)

:func:`solve_array` gives the same solutions as one array, shape (k, n), with
whether each is within the joint limits (one Python object for the whole set):

>>> q, within = sik.analytic.solve_array(ur5, pose)
>>> q.shape, bool(np.allclose(q, [s.q for s in solutions]))
((8, 6), True)

The 7R families have one free parameter: ``"srs"`` (the KUKA iiwa: spherical
shoulder and wrist, elbow axis meeting axes 3 and 5) the swivel angle, and
``"panda"`` (spherical shoulder, axes 5 and 6 meeting) ``q7``. :func:`solve`
gives every solution at ``free`` (the hint's own free value when None),
:func:`free_bands` the values of ``free`` with a solution within limits, per
branch:

>>> iiwa = sik.robots.iiwa14()
>>> iiwa.analytic_family
'srs'
>>> q = np.array([0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.1])
>>> pose = iiwa.fk(q)
>>> psi = sik.analytic.free_value(iiwa, q)
>>> solutions = sik.analytic.solve(iiwa, pose, free=psi)
>>> len(solutions), all(np.allclose(iiwa.fk(s.q), pose, atol=1e-9) for s in solutions)
(8, True)
>>> any(lo <= psi <= hi for _, lo, hi in sik.analytic.free_bands(iiwa, pose, samples=72))
True
"""

from smoothik._core import AnalyticSolution
from smoothik._core import analytic_free_bands as free_bands
from smoothik._core import analytic_free_value as free_value
from smoothik._core import analytic_laparoscopic as laparoscopic
from smoothik._core import analytic_planar3r as planar3r
from smoothik._core import analytic_redundant3r as redundant3r
from smoothik._core import analytic_redundant3r_interval as redundant3r_interval
from smoothik._core import analytic_solve as solve
from smoothik._core import analytic_solve_all as solve_all
from smoothik._core import analytic_solve_array as solve_array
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
    "free_bands",
    "free_value",
    "laparoscopic",
    "planar3r",
    "redundant3r",
    "redundant3r_interval",
    "solve",
    "solve_all",
    "solve_array",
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
