"""Collision proxies and scene objects in the viewer, coloured by distance.

:func:`proxy_capsules` turns the robot's ``CollisionModel`` into capsules in
each link's frame; :func:`link_poses` places the links at ``q`` (world frame,
(4, 4) each); :func:`link_distances` gives each link's least signed distance
[m] to the scene and the other links (``robot.contacts``), and
:func:`distance_colour` maps it to a colour: red when overlapping, orange to
green up to the influence distance, grey beyond. :class:`CollisionDrawing`
draws it all under ``/collision`` (a toggle in the viewer's "Collision"
panel): one frame per link with its proxies, the scene's objects, and the
colliding pairs named in the panel.
"""

from __future__ import annotations

import numpy as np

from smoothik.viewer.geometry import Capsule, capsule_mesh

#: Colours (RGB 0-255): overlapping, close, far.
COLLIDING = (220, 40, 40)
CLOSE = (240, 170, 40)
FAR = (60, 180, 90)
IDLE = (170, 170, 170)
OBJECT = (120, 120, 140)


def proxy_capsules(model) -> dict[str, list[Capsule]]:
    """Each link's proxies as capsules in the link's frame (a sphere is a
    capsule of zero length); ``body`` is the link's kinematic frame."""
    out = {}
    for link in model.links:
        frame, _ = model.link_frame(link)
        out[link] = [
            Capsule(frame, np.asarray(a), np.asarray(b), float(r))
            for _, a, b, r in model.proxies(link)
        ]
    return out


def proxy_mesh(capsule: Capsule) -> tuple[np.ndarray, np.ndarray]:
    """A proxy's triangle mesh in its link's frame (a sphere for zero length)."""
    if np.linalg.norm(capsule.end - capsule.start) < 1e-9:
        import trimesh

        mesh = trimesh.creation.icosphere(subdivisions=2, radius=capsule.radius)
        mesh.apply_translation(capsule.start)
        return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int32)
    return capsule_mesh(capsule)


def link_poses(robot, q) -> dict[str, np.ndarray]:
    """World pose (4, 4) of every collision link at ``q`` (dof,)."""
    frames = robot.fk_frames(np.asarray(q, dtype=float))
    model = robot.collision
    poses = {}
    for link in model.links:
        frame, offset = model.link_frame(link)
        poses[link] = frames[frame] @ offset
    return poses


def link_distances(robot, q, scene=None, influence: float = 0.1):
    """Each link's least signed distance [m] within ``influence`` (links
    farther from everything are absent), and the pairs closer than 0, as a
    dict and a list of ``(name, name, distance)``."""
    nearest: dict[str, float] = {}
    colliding = []
    for contact in robot.contacts(q, scene, influence):
        a, b = contact.pair
        for name in (a, b):
            nearest[name] = min(nearest.get(name, np.inf), contact.distance)
        if contact.distance < 0.0:
            colliding.append((a, b, contact.distance))
    return nearest, colliding


def distance_colour(distance: float, influence: float = 0.1) -> tuple[int, int, int]:
    """Red below 0, orange to green from 0 to ``influence``, grey beyond."""
    if distance < 0.0:
        return COLLIDING
    if not np.isfinite(distance) or distance >= influence:
        return IDLE
    t = distance / influence
    return tuple(round((1 - t) * c + t * f) for c, f in zip(CLOSE, FAR, strict=False))


def shape_mesh(shape) -> tuple[np.ndarray, np.ndarray] | None:
    """A triangle mesh of a scene shape in its frame (None for a half-space,
    drawn as a large thin box instead by the caller)."""
    import trimesh

    from smoothik import collision as c

    if isinstance(shape, c.Sphere):
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=shape.radius)
    elif isinstance(shape, c.Capsule):
        mesh = trimesh.creation.capsule(height=shape.length, radius=shape.radius)
        mesh.apply_translation([0.0, 0.0, -0.5 * shape.length])
    elif isinstance(shape, c.Box):
        mesh = trimesh.creation.box(extents=shape.size)
    elif isinstance(shape, c.Cylinder):
        mesh = trimesh.creation.cylinder(radius=shape.radius, height=shape.length)
    else:
        return None
    return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int32)


class CollisionDrawing:
    """The proxies of ``robot`` and the objects of ``scene`` in a viser
    scene, under ``root``; :meth:`update` poses and recolours them."""

    def __init__(self, scene_api, robot, scene=None, root: str = "/collision", influence=0.1):
        from smoothik.viewer.drawing import set_pose

        self.robot, self.scene, self.influence = robot, scene, influence
        self.frames = {}
        self.meshes: dict[str, list] = {}
        for link, capsules in proxy_capsules(robot.collision).items():
            self.frames[link] = scene_api.add_frame(f"{root}/{link}", show_axes=False)
            self.meshes[link] = []
            for i, capsule in enumerate(capsules):
                vertices, faces = proxy_mesh(capsule)
                handle = scene_api.add_mesh_simple(
                    f"{root}/{link}/proxy{i}", vertices, faces, color=IDLE, opacity=0.5
                )
                self.meshes[link].append(handle)
        self.objects = []
        for name in scene.names if scene is not None else []:
            self.objects.extend(self._add_object(scene_api, f"{root}/world/{name}", name, set_pose))
        self.colliding: list = []

    def _add_object(self, scene_api, path, name, set_pose):
        shape = self.scene.shape(name)
        pose = self.scene.pose(name)
        if isinstance(shape, np.ndarray):  # a point cloud: its (k, 3) points
            import trimesh

            ball = trimesh.creation.icosphere(subdivisions=1, radius=0.01)
            handles = []
            for k, p in enumerate(shape):
                handle = scene_api.add_mesh_simple(
                    f"{path}/p{k}", ball.vertices + p, ball.faces, color=OBJECT
                )
                set_pose(handle, pose)
                handles.append(handle)
            return handles
        parts = shape if isinstance(shape, list) else [(np.eye(4), shape)]
        handles = []
        for k, (T, part) in enumerate(parts):
            mesh = shape_mesh(part)
            if mesh is None:
                continue
            handle = scene_api.add_mesh_simple(f"{path}/{k}", *mesh, color=OBJECT, opacity=0.6)
            set_pose(handle, pose @ T)
            handles.append(handle)
        return handles

    def update(self, q) -> None:
        """Pose the links at ``q`` and colour each by its least distance."""
        from smoothik.viewer.drawing import set_pose

        for link, T in link_poses(self.robot, q).items():
            set_pose(self.frames[link], T)
        nearest, self.colliding = link_distances(self.robot, q, self.scene, self.influence)
        for link, handles in self.meshes.items():
            colour = distance_colour(nearest.get(link, np.inf), self.influence)
            for handle in handles:
                handle.color = colour

    def set_visible(self, visible: bool) -> None:
        """Show or hide the proxies and the scene's objects."""
        for handle in [*self.frames.values(), *self.objects]:
            handle.visible = visible

    def remove(self) -> None:
        """Remove everything drawn."""
        for handle in [*self.frames.values(), *self.objects]:
            handle.remove()

    def summary(self) -> str:
        """The colliding pairs, for the panel (markdown)."""
        if not self.colliding:
            return "no collision"
        return "colliding: " + ", ".join(
            f"{a} / {b} ({d * 1000:.1f} mm)" for a, b, d in self.colliding
        )
