"""A URDF's visual model (through ``yourdfpy``) aligned with a smoothik robot.

smoothik's :class:`~smoothik.Robot` holds the joint chain only; the URDF's
tree (fixed links, fingers, mimic joints) and its meshes come from
``yourdfpy``. The two are tied together by joint name: smoothik's
``joint_names`` are the URDF's joint names, so a configuration ``q`` (dof,)
maps to ``yourdfpy``'s actuated joints by name (joints off the chain stay at
0). The URDF's root is placed in smoothik's world frame by the constant
``root_pose`` (4, 4), measured once so that the child link of the chain's last
joint sits at smoothik's last joint frame (``fk_frames(q)[-1]``).
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence

import numpy as np

from smoothik.viewer.meshes import mesh_refs, missing_meshes, read_urdf_text, resolve_mesh_path


class UrdfModel:
    """``yourdfpy`` model of the URDF ``path_or_xml`` for ``robot`` (built from
    the same file). ``package_dirs`` resolve ``package://`` meshes
    (:mod:`smoothik.viewer.meshes`). ``missing`` lists the mesh files not
    found; meshes are loaded only when none is missing."""

    def __init__(self, robot, path_or_xml: str | os.PathLike[str], package_dirs: Sequence = ()):
        import yourdfpy

        text, urdf_dir = read_urdf_text(path_or_xml)
        self.refs = mesh_refs(path_or_xml, package_dirs)
        self.missing = missing_meshes(self.refs)
        dirs = list(package_dirs)

        def handler(fname: str) -> str:
            found = resolve_mesh_path(fname, urdf_dir, dirs)
            return str(found) if found is not None else fname

        self.urdf = yourdfpy.URDF.load(
            io.BytesIO(text.encode("utf-8")),
            filename_handler=handler,
            load_meshes=not self.missing,
            build_scene_graph=True,
            mesh_dir=str(urdf_dir),
        )
        self.robot = robot
        unknown = [n for n in robot.joint_names if n not in self.urdf.joint_map]
        if unknown:
            raise ValueError(f"joints {unknown} of the robot are not in the URDF")
        self._slot = {name: i for i, name in enumerate(robot.joint_names)}
        self.root_pose = self._alignment()

    def cfg(self, q) -> np.ndarray:
        """``yourdfpy``'s actuated-joint vector for smoothik's ``q`` (dof,)."""
        q = np.asarray(q, dtype=float)
        names = self.urdf.actuated_joint_names
        return np.array([q[self._slot[n]] if n in self._slot else 0.0 for n in names])

    def link_poses(self, q) -> dict[str, np.ndarray]:
        """World pose (4, 4) of every URDF link at ``q``, by link name."""
        self.urdf.update_cfg(self.cfg(q))
        return {name: self.root_pose @ self.urdf.get_transform(name) for name in self.urdf.link_map}

    def chain_links(self) -> list[str]:
        """The child link of each chain joint, in chain order."""
        return [self.urdf.joint_map[n].child for n in self.robot.joint_names]

    def _alignment(self) -> np.ndarray:
        q = self.robot.middle()
        self.urdf.update_cfg(self.cfg(q))
        last = self.chain_links()[-1]
        return self.robot.fk_frames(q)[-1] @ np.linalg.inv(self.urdf.get_transform(last))
