"""The exact check of an MBM answer: the URDF's collision meshes and the
scene's primitives, by coal 3, with the scene's allowed pairs plus the SRDF's.

The meshes, the link poses (an FK of the URDF by xml.etree and numpy) and the
link-link checks come from the exact mesh oracle, benchmarks/collision_oracle.py
(:class:`CoalWorld`); this module adds the scene's boxes, cylinders and spheres
as coal shapes, the pairs to check (every pair of links with geometry and
every link-object pair, less the allowed ones; MoveIt's rule: nothing is
skipped for adjacency unless the SRDF says so), and a bounding-sphere broad
phase (a pair whose bounding spheres are apart is free; the narrow phase is
coal's BVH collision of the triangles themselves).
"""

from __future__ import annotations

import itertools

import numpy as np
from collision_oracle import CoalWorld, UrdfCollision
from problems import Primitive, SceneData


def _sphere_of_points(points: np.ndarray) -> tuple[np.ndarray, float]:
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    return centre, float(np.linalg.norm(points - centre, axis=1).max())


class ExactChecker:
    """Collisions of a robot at joint values against itself and a scene."""

    def __init__(self, doc: UrdfCollision, srdf: set[frozenset[str]]):
        import coal

        self.coal = coal
        self.doc = doc
        self.world = CoalWorld(doc, floor_z=None)
        self.srdf = srdf
        self.links = sorted(self.world.shapes)
        self.request = coal.CollisionRequest()
        self.request.num_max_contacts = 1
        # Bounding spheres per link (link frame), over every geometry's points.
        self.bounds: dict[str, tuple[np.ndarray, float]] = {}
        for link, geoms in doc.geoms.items():
            pts = np.vstack([self._points(g) for g in geoms])
            self.bounds[link] = _sphere_of_points(pts)
        self.set_scene(None)

    @staticmethod
    def _points(g) -> np.ndarray:
        if g.kind == "mesh":
            local = np.asarray(g.vertices, dtype=float)
        else:
            # a sphere (r), cylinder or capsule (r, length) lies within r + length of its centre
            r = 0.5 * float(np.linalg.norm(g.size)) if g.kind == "box" else float(sum(g.size))
            local = np.array([[0.0, 0.0, 0.0]]) + np.array([[-r, -r, -r], [r, r, r]])
        return local @ g.origin[:3, :3].T + g.origin[:3, 3]

    def _shape(self, p: Primitive):
        if p.kind == "box":
            return self.coal.Box(*p.size)
        if p.kind == "cylinder":
            return self.coal.Cylinder(p.size[0], p.size[1])
        return self.coal.Sphere(p.size[0])

    @staticmethod
    def _radius(p: Primitive) -> float:
        if p.kind == "box":
            return 0.5 * float(np.linalg.norm(p.size))
        if p.kind == "cylinder":
            return float(np.hypot(p.size[0], 0.5 * p.size[1]))
        return p.size[0]

    def set_scene(self, scene: SceneData | None, allowed: set[frozenset[str]] | None = None):
        """Check against ``scene`` (None: self only), honouring the SRDF, the
        scene's own allowed pairs and ``allowed`` (extra pairs)."""
        ok = set(self.srdf) | (scene.allowed if scene else set()) | (allowed or set())
        self.self_pairs = [
            (a, b) for a, b in itertools.combinations(self.links, 2) if frozenset((a, b)) not in ok
        ]
        self.objects = []
        for name, prims in (scene.objects if scene else {}).items():
            for p in prims:
                self.objects.append((name, self._shape(p), self._tf(p.pose), p.pose, p))
        self.object_pairs = [
            (link, i)
            for link in self.links
            for i, (name, *_rest) in enumerate(self.objects)
            if frozenset((link, name)) not in ok
        ]
        # The broad phase's arrays: pair indices into self.links and self.objects.
        index = {link: k for k, link in enumerate(self.links)}
        self._self_idx = np.array([(index[a], index[b]) for a, b in self.self_pairs], dtype=int)
        self._obj_idx = np.array([(index[a], i) for a, i in self.object_pairs], dtype=int)
        self._obj_centres = np.array([o[3][:3, 3] for o in self.objects]).reshape(-1, 3)
        self._obj_radii = np.array([self._radius(o[4]) for o in self.objects])

    def _tf(self, t: np.ndarray):
        return self.coal.Transform3s(t[:3, :3].copy(), t[:3, 3].copy())

    def _hit(self, a, ta, b, tfb) -> bool:
        result = self.coal.CollisionResult()
        self.coal.collide(a, self._tf(ta), b, tfb, self.request, result)
        return result.isCollision()

    def collisions(self, values: dict[str, float], first: bool = False) -> list[tuple[str, str]]:
        """The colliding pairs (link, link or object name) at joint ``values``
        (by name; joints not named sit at 0). ``first``: stop at the first."""
        poses = self.doc.link_poses(values)
        centres = np.array(
            [poses[link][:3, :3] @ self.bounds[link][0] + poses[link][:3, 3] for link in self.links]
        )
        radii = np.array([self.bounds[link][1] for link in self.links])
        hits = []
        if len(self._self_idx):
            i, j = self._self_idx.T
            gap = np.linalg.norm(centres[i] - centres[j], axis=1) - radii[i] - radii[j]
            for k in np.flatnonzero(gap <= 0):
                a, b = self.self_pairs[k]
                if any(
                    self._hit(sa, poses[a] @ oa, sb, self._tf(poses[b] @ ob))
                    for (sa, oa), (sb, ob) in itertools.product(
                        self.world.shapes[a], self.world.shapes[b]
                    )
                ):
                    hits.append((a, b))
                    if first:
                        return hits
        if len(self._obj_idx):
            i, o = self._obj_idx.T
            gap = (
                np.linalg.norm(centres[i] - self._obj_centres[o], axis=1)
                - radii[i]
                - self._obj_radii[o]
            )
            for k in np.flatnonzero(gap <= 0):
                link, n = self.object_pairs[k]
                name, shape, tf, _pose, _prim = self.objects[n]
                if any(
                    self._hit(s, poses[link] @ g, shape, tf) for s, g in self.world.shapes[link]
                ):
                    hits.append((link, name))
                    if first:
                        return hits
        return hits

    def free(self, values: dict[str, float]) -> bool:
        return not self.collisions(values, first=True)
