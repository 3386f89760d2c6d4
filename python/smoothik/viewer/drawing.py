"""Drawing a robot into a viser scene and moving it to a configuration.

Two drawings share one interface (``update(q)``, ``remove()``):

- :class:`KinematicDrawing`: the joint cylinders and link capsules of
  :mod:`smoothik.viewer.geometry`, one scene frame per body
  (``ROOT/body{k}``, posed at ``fk_frames(q)[k]``) with its meshes as children
  in body coordinates. Used for every DH robot, for ghost arms, and for a URDF
  without visuals or with missing meshes.
- :class:`UrdfDrawing`: the URDF's own visual meshes through
  ``viser.extras.ViserUrdf``, under ``ROOT`` placed at ``root_pose``
  (:mod:`smoothik.viewer.urdf_scene`).

Poses sent to viser are a quaternion ``wxyz`` and a position [m], parent to
child, world frame at the root.
"""

from __future__ import annotations

import numpy as np

from smoothik.viewer.geometry import capsule_mesh, cylinder_mesh, kinematic_geometry
from smoothik.viewer.session import wxyz_from_matrix

#: Link and joint colours (RGB 0-255) of the main arm.
LINK_COLOUR = (70, 130, 200)
JOINT_COLOUR = (235, 140, 40)
PRISMATIC_COLOUR = (150, 90, 200)


def set_pose(handle, T: np.ndarray) -> None:
    """Pose a viser scene node at the (4, 4) transform ``T``."""
    handle.wxyz = wxyz_from_matrix(T[:3, :3])
    handle.position = np.asarray(T[:3, 3], dtype=float)


class KinematicDrawing:
    """The stick-and-cylinder model of ``robot`` under scene name ``root``.
    ``colour`` (RGB) overrides both link and joint colours (ghost arms);
    ``opacity`` in (0, 1]; ``geometry`` may be shared between drawings."""

    def __init__(self, scene, robot, root: str, q, colour=None, opacity=None, geometry=None):
        self.robot = robot
        self.root = root
        self.geometry = geometry if geometry is not None else kinematic_geometry(robot, q)
        self.frames = [
            scene.add_frame(f"{root}/body{k}", show_axes=False) for k in range(robot.dof + 1)
        ]
        for i, capsule in enumerate(self.geometry.capsules):
            vertices, faces = capsule_mesh(capsule)
            scene.add_mesh_simple(
                f"{root}/body{capsule.body}/link{i}",
                vertices,
                faces,
                color=colour or LINK_COLOUR,
                opacity=opacity,
            )
        for cylinder in self.geometry.cylinders:
            vertices, faces = cylinder_mesh(cylinder)
            default = JOINT_COLOUR if cylinder.kind == "R" else PRISMATIC_COLOUR
            scene.add_mesh_simple(
                f"{root}/body{cylinder.body}/joint{cylinder.joint}",
                vertices,
                faces,
                color=colour or default,
                opacity=opacity,
            )
        self.update(q)

    def update(self, q) -> None:
        """Move every body to its pose at ``q`` (dof,)."""
        for frame, T in zip(
            self.frames, self.robot.fk_frames(np.asarray(q, dtype=float)), strict=False
        ):
            set_pose(frame, T)

    def set_visible(self, visible: bool) -> None:
        """Show or hide the whole arm."""
        for frame in self.frames:
            frame.visible = visible

    def remove(self) -> None:
        """Remove the arm from the scene."""
        for frame in self.frames:
            frame.remove()


class UrdfDrawing:
    """The URDF's visual meshes (``model``: a
    :class:`~smoothik.viewer.urdf_scene.UrdfModel` with no missing mesh)."""

    def __init__(self, server, model, root: str, q):
        from viser.extras import ViserUrdf

        self.model = model
        self.base = server.scene.add_frame(root, show_axes=False)
        set_pose(self.base, model.root_pose)
        self.urdf = ViserUrdf(server, model.urdf, root_node_name=root)
        self.update(q)

    def update(self, q) -> None:
        """Move the links to ``q`` (dof,)."""
        self.urdf.update_cfg(self.model.cfg(q))

    def set_visible(self, visible: bool) -> None:
        """Show or hide the robot."""
        self.base.visible = visible

    def remove(self) -> None:
        """Remove the robot from the scene."""
        self.urdf.remove()
        self.base.remove()
