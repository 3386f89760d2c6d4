"""Fits the built-in robots' proxies to public collision meshes and writes
``crates/smoothik/src/collision/robots/{panda,ur5,iiwa14}.yaml``.

For each robot: every ``<collision><mesh>`` of the links of the arm (as the
URDF names them) is covered by ``smoothik._core.fit_mesh`` (``K`` spheres
per mesh, ``MARGIN`` padding; every point within the margin of the mesh
surface lies in the union, proven per triangle: docs/collision.md), moved by
the collision element's ``<origin>`` into the link's frame, and the link is
placed on the built-in's DH frame by the offset that FK comparison finds
(:mod:`builtin_frames`; checked constant over random configurations).

Sources (test dependencies, scripts/setup-venv.sh):

- panda: example-robot-data, ``panda_description/urdf/panda.urdf``,
  ``meshes/collision/link{0..7}.stl`` (the arm; the built-in has no hand);
- ur5: example-robot-data, ``ur_description/urdf/ur5_robot.urdf``,
  ``meshes/ur5/collision/*.stl``;
- iiwa14: pybullet_data, ``kuka_iiwa/model.urdf`` (LBR iiwa 14 R820),
  ``meshes/link_{0..7}.stl``.

Run: ``python benchmarks/fit_builtin_proxies.py`` (about a minute); the
shipped UR5 file is ``--k 24 ur5`` (with k = 10 its base and upper-arm
covers overlap in nearly every configuration; its forearm and wrists take
k = 48, ``Source.link_k``). The files say what they were fitted from
(package, version, file, k per link, margin).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from builtin_frames import LinkPlacement, chain_joints, link_offsets
from collision_oracle import example_robot_data, read_urdf_collision
from never_pairs import NeverPair, certify_never

import smoothik as sik
from smoothik import _core

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "crates" / "smoothik" / "src" / "collision" / "robots"
K = 10
MARGIN = 0.0


@dataclass
class Source:
    """Where a built-in robot's meshes come from."""

    robot: str
    package: str
    urdf: Path
    tip: str
    links: list[str]
    title: str
    link_k: dict[str, int] = field(default_factory=dict)  # spheres per mesh, where not --k


def sources() -> list[Source]:
    """The three robots fitted here."""
    import pybullet_data

    erd = example_robot_data()
    return [
        Source(
            "panda",
            "example-robot-data",
            erd / "panda_description" / "urdf" / "panda.urdf",
            "panda_link8",
            [f"panda_link{i}" for i in range(8)],
            "Franka Emika Panda (built-in, modified DH), arm links 0-7 without the hand",
        ),
        Source(
            "ur5",
            "example-robot-data",
            erd / "ur_description" / "urdf" / "ur5_robot.urdf",
            "tool0",
            [
                "base_link",
                "shoulder_link",
                "upper_arm_link",
                "forearm_link",
                "wrist_1_link",
                "wrist_2_link",
                "wrist_3_link",
            ],
            "Universal Robots UR5 (built-in, standard DH)",
            # The forearm and wrist pairs decide most false positives; k = 48
            # halves forearm-wrist_2's (docs/collision.md). The base, shoulder
            # and upper arm keep k = 24 (--k 24).
            {link: 48 for link in ("forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link")},
        ),
        Source(
            "iiwa14",
            "pybullet",
            Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf",
            "lbr_iiwa_link_7",
            [f"lbr_iiwa_link_{i}" for i in range(8)],
            "KUKA LBR iiwa 14 R820 (built-in, standard DH)",
        ),
    ]


def quaternion_xyzw(r: np.ndarray) -> list[float]:
    """The unit quaternion (x, y, z, w) of rotation matrix ``r``."""
    m = r
    t = np.trace(m)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    q = np.array(q) / np.linalg.norm(q)
    return [float(v) for v in (q if q[3] >= 0 else -q)]


def _num(v: float, digits: int = 7) -> str:
    """A number to ``digits`` decimals (``0`` below 1e-9: FK round-off)."""
    if abs(v) < 1e-9:
        return "0"
    text = f"{float(v):.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def fit_link_spheres(geoms, k: int, margin: float) -> tuple[np.ndarray, list[str]]:
    """The spheres (S, 4) covering every mesh of one link, in the link frame,
    and a provenance line per mesh."""
    out, notes = [], []
    for g in geoms:
        if g.kind != "mesh":
            raise ValueError(
                f"{g.link}: a <{g.kind}> collision element; only meshes are fitted here"
            )
        cover = _core.fit_mesh(g.path, k=k, margin=margin, scale=list(g.scale))
        s = cover.spheres.copy()
        s[:, :3] = s[:, :3] @ g.origin[:3, :3].T + g.origin[:3, 3]
        out.append(s)
        notes.append(
            f"{g.path.name}: {len(s)} spheres, spacing {cover.spacing:.4f} m, "
            f"{cover.repairs} repairs"
        )
    return np.vstack(out), notes


def proxy_yaml(
    src: Source,
    placements: list[LinkPlacement],
    spheres: dict[str, np.ndarray],
    notes: list[str],
    k: int,
) -> str:
    """The proxy file, in the format of ``collision/io/spheres.rs``."""
    version = importlib.metadata.version(src.package)
    lines = [
        f"# {src.title}.",
        "# Spheres fitted by benchmarks/fit_builtin_proxies.py to the collision meshes of",
        f"# {src.package} {version}, {src.urdf.relative_to(src.urdf.parents[2])},",
        f"# k = {k} spheres per mesh (or as noted per link), margin = {MARGIN} m. Every",
        "# point within the margin of each mesh surface lies in its spheres (proven per",
        "# triangle); link offsets on the DH frames found by FK comparison with the",
        "# URDF (docs/collision.md).",
        *[f"#   {n}" for n in notes],
        f"robot: {src.robot}",
        "links:",
    ]
    for p in placements:
        entry = f"  - {{name: {p.name}, frame: {p.frame}"
        if p.parent is not None:
            entry += f", parent: {p.parent}"
        if not np.allclose(p.offset, np.eye(4), atol=1e-12):
            t = p.offset[:3, 3]
            q = quaternion_xyzw(p.offset[:3, :3])
            entry += ", offset: [" + ", ".join(_num(v, 12) for v in [*t, *q]) + "]"
        lines.append(entry + "}")
    lines.append("collision_spheres:")
    for p in placements:
        lines.append(f"  {p.name}:")
        for x, y, z, r in spheres[p.name]:
            # Centres rounded to 1e-7 m move by at most 0.09 um; the radius is
            # rounded up to 1 um and grows by 1 um more, which covers it.
            radius = np.ceil(r * 1e6) / 1e6 + 1e-6
            lines.append(
                f"    - {{center: [{_num(x)}, {_num(y)}, {_num(z)}], radius: {radius:.6f}}}"
            )
    return "\n".join(lines) + "\n"


def fit_robot(src: Source, k: int = K, link_k: dict[str, int] | None = None) -> str:
    """The proxy file of one robot: ``k`` spheres per mesh, or ``link_k[link]``
    for the links named there."""
    link_k = {**src.link_k, **(link_k or {})}
    doc = read_urdf_collision(src.urdf)
    robot = sik.robots.load(src.robot)
    _, placements = link_offsets(robot, doc, src.tip, src.links)
    spheres, notes = {}, []
    for link in src.links:
        spheres[link], n = fit_link_spheres(doc.geoms[link], link_k.get(link, k), MARGIN)
        notes += [f"{link}: k = {link_k.get(link, k)}, {x}" for x in n]
    moving = [j for j in chain_joints(doc, src.tip) if j.kind != "fixed"]
    limits = {j.name: tuple(robot.limits[i]) for i, j in enumerate(moving)}
    never = certify_never(doc, src.links, {p.name: p.parent for p in placements}, limits)
    return proxy_yaml(src, placements, spheres, notes, k) + ignore_yaml(never)


def ignore_yaml(never: list[NeverPair]) -> str:
    """The ``self_collision_ignore`` section of the certified pairs."""
    if not never:
        return ""
    lines = ["# Pairs whose meshes provably never meet (benchmarks/never_pairs.py): least mesh"]
    lines.append("# distance on a 3-degree grid of the two joints between them > the bound.")
    for p in never:
        lines.append(f"#   {p.a} - {p.b}: {p.min_distance * 1e3:.1f} mm > {p.bound * 1e3:.1f} mm")
    lines.append("self_collision_ignore:")
    lines += [f"  {p.a}: [{p.b}]" for p in never]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help="folder of the proxy files")
    parser.add_argument("--k", type=int, default=K, help="spheres per mesh")
    parser.add_argument("robots", nargs="*", help="robots to fit (default: all)")
    args = parser.parse_args()
    for src in sources():
        if args.robots and src.robot not in args.robots:
            continue
        text = fit_robot(src, args.k)
        path = args.out / f"{src.robot}.yaml"
        path.write_text(text)
        print(f"{path}: {text.count('center:')} spheres")


if __name__ == "__main__":
    main()
