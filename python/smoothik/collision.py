"""Collision geometry: shapes, scenes, link proxies and the allowed-collision matrix.

Shapes are given in their own frame (centred; capsules and cylinders along
``z``), lengths in metres:

- ``Sphere(radius)``, ``Capsule(radius, length)`` (the segment from
  ``(0, 0, -length/2)`` to ``(0, 0, length/2)`` with a radius),
  ``Box(size)`` ((3,) sides), ``Cylinder(radius, length)``,
  ``HalfSpace(normal, offset)`` (the points ``x`` with ``normal . x <= offset``),
  and ``PointCloud(points, radius)`` (a ball about each of the (k, 3) points).

A ``Scene`` holds named objects at (4, 4) world poses (``add``, ``move``,
``remove``; ``Scene.from_yaml`` reads MoveIt planning scenes, as
MotionBenchMaker's ``scene*.yaml``, and cuRobo worlds) and the pairs of names
it allows to touch (``scene.allowed``). A robot's ``CollisionModel`` holds
spheres and capsules per link and its ACM; built-in robots and URDF imports
have one (``robot.collision``). Queries: ``robot.in_collision(q, scene)``,
``robot.distance(q, scene)`` (the nearest pair's signed distance, names and
gradient), ``robot.contacts``, ``robot.in_collision_batch(Q, scene)`` and
``robot.distance_batch`` (in parallel, GIL released), ``robot.certify_edge``.

Meshes: ``read_mesh(path, scale)`` reads STL, OBJ and DAE files;
``fit_mesh(path, k, margin)`` covers one with at most ``k`` spheres (or
capsules) holding every point within ``margin`` [m] of its surface, proven
per triangle (a ``MeshCover``: ``spheres`` (S, 4), ``capsules`` (C, 7)).
``Robot.from_urdf`` fits every ``<mesh>`` collision element that way
(``mesh_spheres``, ``mesh_padding``).

>>> import numpy as np
>>> import smoothik as sik
>>> robot = sik.robots.panda()
>>> scene = sik.Scene()
>>> scene.add("table", sik.collision.Box([1.0, 1.0, 0.05]), np.eye(4))
>>> robot.in_collision(robot.middle(), scene)
True
>>> d, pair, gradient = robot.distance(robot.middle(), scene)
>>> pair
('panda_link0', 'table')
"""

from smoothik._core import (
    Box,
    Capsule,
    CollisionModel,
    Cylinder,
    Distance,
    HalfSpace,
    MeshCover,
    PointCloud,
    Scene,
    Sphere,
    fit_mesh,
    read_mesh,
)

__all__ = [
    "Box",
    "Capsule",
    "CollisionModel",
    "Cylinder",
    "Distance",
    "HalfSpace",
    "MeshCover",
    "PointCloud",
    "Scene",
    "Sphere",
    "fit_mesh",
    "read_mesh",
]
