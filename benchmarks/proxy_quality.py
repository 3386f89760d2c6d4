"""Proxy quality against the exact mesh oracle: false negatives and false
positives of the built-in robots' sphere proxies (and of spheres fitted to
any URDF's collision meshes) over random configurations, with a floor and
self-collision.

A configuration is *in collision by the meshes* when two checked links'
collision meshes meet (coal 3, triangle BVHs: their surfaces intersect) or a
checked link's mesh reaches below the floor (exact: its lowest vertex is
below ``z = 0``); *in collision by the proxies* when two checked links'
spheres overlap or a sphere reaches below the floor. Both sides check the
same pairs: every pair of links except adjacent ones (joined by a joint), the
pairs a proxy file's ``self_collision_ignore`` disables (the built-ins': pairs
proven never to meet on the meshes, benchmarks/never_pairs.py), and
pairs in collision by the proxies in every one of ``ACM_SAMPLES`` seeded
samples (MoveIt's *Always*, as the built-ins' ACM is sampled; removed from
both sides alike, link-floor pairs too); links on the base frame are not
checked against the floor (they stand on it). A false negative is a configuration free by the
proxies and in collision by the meshes; a false positive the reverse.

Run: ``python benchmarks/proxy_quality.py --configs 100000`` (minutes per
robot on 2 cores; ``--no-floor``: self-collision alone, what a plain
``robot.ik`` checks by default); the figures go to docs/collision.md by hand. The fast
guard is tests/test_collision_mesh_builtin.py (a few hundred configurations).
"""

from __future__ import annotations

import argparse
import itertools
import platform
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from builtin_frames import link_offsets
from collision_oracle import CoalWorld, UrdfCollision, read_urdf_collision

import smoothik as sik

ACM_SAMPLES = 1000


@dataclass
class Arm:
    """A robot for the measurement: FK of its links (world poses per
    configuration), the proxies per link (spheres (S, 4) in the link frame),
    and the URDF collision geometry of the same links for the oracle."""

    name: str
    robot: sik.Robot
    doc: UrdfCollision
    links: list[str]
    parents: dict[str, str | None]
    frames: dict[str, int]
    spheres: dict[str, np.ndarray]
    world: np.ndarray  # URDF root in the robot's world
    offsets: dict[str, np.ndarray]  # link frame in its robot frame
    ignored: frozenset = frozenset()  # pairs the proxy file's ACM disables

    def link_poses(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World poses of the links at ``q``, from the robot's own FK."""
        frames = self.robot.fk_frames(q)
        return {n: frames[self.frames[n]] @ self.offsets[n] for n in self.links}


def builtin_arm(name: str, proxy_file: Path, urdf: Path, tip: str) -> Arm:
    """A built-in robot with the spheres of its proxy file."""
    import yaml

    data = yaml.safe_load(proxy_file.read_text())
    links = [entry["name"] for entry in data["links"]]
    robot = sik.robots.load(name)
    doc = read_urdf_collision(urdf)
    world, placements = link_offsets(robot, doc, tip, links)
    spheres = {
        link: np.array(
            [[*s["center"], s["radius"]] for s in data["collision_spheres"].get(link, [])]
        )
        for link in links
    }
    ignore = data.get("self_collision_ignore") or {}
    return Arm(
        name,
        robot,
        doc,
        links,
        {p.name: p.parent for p in placements},
        {p.name: p.frame for p in placements},
        spheres,
        world,
        {p.name: p.offset for p in placements},
        frozenset(frozenset((a, b)) for a, bs in ignore.items() for b in bs),
    )


def urdf_arm(name: str, urdf: Path, tip: str, links: list[str], k: int) -> Arm:
    """A URDF's chain to ``tip`` (imported by smoothik) with ``k`` spheres
    fitted to each collision mesh of ``links``, as the URDF reader's mesh
    hook fits them (``fit_mesh``, padding 0)."""
    from fit_builtin_proxies import fit_link_spheres

    robot = sik.Robot.from_urdf(str(urdf), tip_link=tip)
    doc = read_urdf_collision(urdf)
    world, placements = link_offsets(robot, doc, tip, links)
    spheres = {link: fit_link_spheres(doc.geoms[link], k, 0.0)[0] for link in links}
    return Arm(
        name,
        robot,
        doc,
        links,
        {p.name: p.parent for p in placements},
        {p.name: p.frame for p in placements},
        spheres,
        world,
        {p.name: p.offset for p in placements},
    )


def urdf_sources() -> list[tuple[str, Path, str, list[str]]]:
    """(name, URDF, tip, links) of the URDFs with collision meshes measured."""
    import pybullet_data
    from collision_oracle import example_robot_data

    erd = example_robot_data()
    ur = ["base_link", "shoulder_link", "upper_arm_link", "forearm_link"]
    ur += ["wrist_1_link", "wrist_2_link", "wrist_3_link"]
    return [
        (
            "panda.urdf (arm and hand)",
            erd / "panda_description" / "urdf" / "panda.urdf",
            "panda_hand",
            [f"panda_link{i}" for i in range(8)] + ["panda_hand"],
        ),
        ("ur5_robot.urdf", erd / "ur_description" / "urdf" / "ur5_robot.urdf", "tool0", ur),
        (
            "kuka_iiwa/model.urdf",
            Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf",
            "lbr_iiwa_link_7",
            [f"lbr_iiwa_link_{i}" for i in range(8)],
        ),
        (
            "xarm7.urdf",
            erd / "xarm_description" / "urdf" / "xarm7.urdf",
            "link7",
            ["link_base"] + [f"link{i}" for i in range(1, 8)],
        ),
    ]


def world_spheres(arm: Arm, poses: dict[str, np.ndarray], link: str) -> np.ndarray:
    s = arm.spheres[link]
    if len(s) == 0:
        return s
    t = poses[link]
    return np.column_stack([s[:, :3] @ t[:3, :3].T + t[:3, 3], s[:, 3]])


def proxy_hits(arm: Arm, poses: dict[str, np.ndarray], pairs, floor_links) -> set:
    """The pairs (and ``(link, "floor")``) whose spheres overlap at ``poses``."""
    ws = {n: world_spheres(arm, poses, n) for n in arm.links}
    hits = set()
    for a, b in pairs:
        sa, sb = ws[a], ws[b]
        if len(sa) == 0 or len(sb) == 0:
            continue
        d = np.linalg.norm(sa[:, None, :3] - sb[None, :, :3], axis=2)
        if np.any(d < sa[:, None, 3] + sb[None, :, 3]):
            hits.add((a, b))
    for a in floor_links:
        s = ws[a]
        if len(s) and np.any(s[:, 2] - s[:, 3] < 0.0):
            hits.add((a, "floor"))
    return hits


def mesh_floor_hits(arm: Arm, poses: dict[str, np.ndarray], floor_links) -> set:
    """Exact: a mesh meets the floor ``z <= 0`` when its lowest vertex does."""
    hits = set()
    for a in floor_links:
        for g in arm.doc.geoms.get(a, []):
            t = poses[a] @ g.origin
            if g.vertices is not None and np.min(g.vertices @ t[2, :3] + t[2, 3]) < 0.0:
                hits.add((a, "floor"))
    return hits


class MeshOracle:
    """The meshes' collisions, with a sound bounding-sphere pre-filter."""

    def __init__(self, arm: Arm):
        self.arm = arm
        self.world = CoalWorld(arm.doc, floor_z=None)
        self.bounds = {}
        for link in arm.links:
            pts = [
                g.vertices @ g.origin[:3, :3].T + g.origin[:3, 3]
                for g in arm.doc.geoms.get(link, [])
            ]
            if pts:
                p = np.vstack(pts)
                c = 0.5 * (p.min(axis=0) + p.max(axis=0))
                self.bounds[link] = (c, float(np.linalg.norm(p - c, axis=1).max()))

    def hits(self, poses: dict[str, np.ndarray], pairs, floor_links) -> set:
        near = []
        for a, b in pairs:
            if a not in self.bounds or b not in self.bounds:
                continue
            (ca, ra), (cb, rb) = self.bounds[a], self.bounds[b]
            wa = poses[a][:3, :3] @ ca + poses[a][:3, 3]
            wb = poses[b][:3, :3] @ cb + poses[b][:3, 3]
            if np.linalg.norm(wa - wb) <= ra + rb:
                near.append((a, b))
        return self.world.colliding_pairs(poses, near, []) | mesh_floor_hits(
            self.arm, poses, floor_links
        )


def checked_pairs(
    arm: Arm, oracle: MeshOracle, seed: int, floor_on: bool = True
) -> tuple[list, list, list]:
    """Pairs checked (not adjacent, not in collision by the proxies in every
    sample, as the built-ins' ACM is sampled), the always-colliding pairs
    removed (the floor's too), and the links checked against the floor (none
    without ``floor_on``: self-collision alone)."""
    adjacent = {frozenset((n, p)) for n, p in arm.parents.items() if p is not None}
    skip = adjacent | arm.ignored
    candidates = [
        (a, b) for a, b in itertools.combinations(arm.links, 2) if frozenset((a, b)) not in skip
    ]
    floor = [n for n in arm.links if arm.frames[n] > 0] if floor_on else []
    rng = np.random.default_rng(seed)
    lo, hi = arm.robot.limits[:, 0], arm.robot.limits[:, 1]
    counts = dict.fromkeys([*candidates, *((n, "floor") for n in floor)], 0)
    for _ in range(ACM_SAMPLES):
        poses = arm.link_poses(rng.uniform(lo, hi))
        for pair in proxy_hits(arm, poses, candidates, floor):
            counts[pair] += 1
    always = [p for p, c in counts.items() if c == ACM_SAMPLES]
    pairs = [p for p in candidates if p not in always]
    return pairs, always, [n for n in floor if (n, "floor") not in always]


def measure(arm: Arm, configs: int, seed: int = 1, floor_on: bool = True) -> dict:
    """False negatives and positives over ``configs`` random configurations
    (with the floor, or self-collision alone)."""
    oracle = MeshOracle(arm)
    pairs, always, floor = checked_pairs(arm, oracle, seed + 1000, floor_on)
    rng = np.random.default_rng(seed)
    lo, hi = arm.robot.limits[:, 0], arm.robot.limits[:, 1]
    fn = fp = mesh = proxy = 0
    fn_examples = []
    pair_fp: dict = {}
    pair_free: dict = {}
    start = time.perf_counter()
    for _ in range(configs):
        q = rng.uniform(lo, hi)
        poses = arm.link_poses(q)
        m = oracle.hits(poses, pairs, floor)
        p = proxy_hits(arm, poses, pairs, floor)
        mesh += bool(m)
        proxy += bool(p)
        for pair in [*pairs, *((n, "floor") for n in floor)]:
            if pair not in m:
                pair_free[pair] = pair_free.get(pair, 0) + 1
                if pair in p:
                    pair_fp[pair] = pair_fp.get(pair, 0) + 1
        if m and not p:
            fn += 1
            fn_examples.append((q, sorted(m)))
        if p and not m:
            fp += 1
    return {
        "robot": arm.name,
        "configs": configs,
        "pairs": len(pairs),
        "always": always,
        "spheres": sum(len(s) for s in arm.spheres.values()),
        "mesh_collisions": mesh,
        "proxy_collisions": proxy,
        "false_negatives": fn,
        "false_positives": fp,
        "fn_examples": fn_examples[:5],
        "worst_pairs": sorted(
            ((pair, pair_fp[pair] / pair_free[pair]) for pair in pair_fp), key=lambda t: -t[1]
        )[:3],
        "mean_pair_fp": float(np.mean([pair_fp.get(x, 0) / n for x, n in pair_free.items()])),
        "seconds": time.perf_counter() - start,
    }


def builtin_sources() -> list[tuple[str, Path, str]]:
    """(robot, URDF, tip) of the built-ins whose proxies were fitted."""
    from fit_builtin_proxies import sources

    return [(s.robot, s.urdf, s.tip) for s in sources()]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--proxies", type=Path, default=None, help="folder of proxy files")
    parser.add_argument("--k", type=int, default=10, help="spheres per mesh for the URDFs")
    parser.add_argument("--no-urdfs", action="store_true", help="only the built-in robots")
    parser.add_argument(
        "--no-floor", action="store_true", help="self-collision alone (no floor at z = 0)"
    )
    parser.add_argument("robots", nargs="*")
    args = parser.parse_args()
    robots_dir = (
        args.proxies
        or Path(__file__).resolve().parents[1]
        / "crates"
        / "smoothik"
        / "src"
        / "collision"
        / "robots"
    )
    machine = platform.processor() or platform.machine()
    print(f"# {platform.node()} {machine}, smoothik {sik.__version__}")
    print(
        "| robot | spheres | pairs | configurations | mesh collisions | proxy collisions "
        "| false negatives | false positives | s |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    arms = [
        (name, lambda n=name, u=urdf, t=tip: builtin_arm(n, robots_dir / f"{n}.yaml", u, t))
        for name, urdf, tip in builtin_sources()
    ]
    if not args.no_urdfs:
        arms += [
            (name, lambda n=name, u=urdf, t=tip, ls=links: urdf_arm(n, u, t, ls, args.k))
            for name, urdf, tip, links in urdf_sources()
        ]
    for name, build in arms:
        if args.robots and not any(r in name for r in args.robots):
            continue
        r = measure(build(), args.configs, args.seed, floor_on=not args.no_floor)
        print(
            f"| {name} | {r['spheres']} | {r['pairs']} | {r['configs']} | {r['mesh_collisions']} | "
            f"{r['proxy_collisions']} | {r['false_negatives']} | {r['false_positives']} | "
            f"{r['seconds']:.0f} |",
            flush=True,
        )
        worst = ", ".join(f"{a}-{b} {rate:.0%}" for (a, b), rate in r["worst_pairs"])
        print(
            f"  always (disabled): {r['always']}; mean false-positive rate per pair "
            f"{r['mean_pair_fp']:.1%}; worst pairs: {worst}",
            flush=True,
        )
        if r["fn_examples"]:
            print("false negatives, first ones:", r["fn_examples"], flush=True)


if __name__ == "__main__":
    main()
