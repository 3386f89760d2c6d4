"""Sweep over every URDF that example-robot-data and pybullet_data ship (issue 12).

For each file, each root-to-leaf serial chain with at least 3 movable joints
(every one: about 570 chains, under 30 s) either imports, or fails with an
error that names its cause. Nothing is rejected only for non-kinematic
elements: a chain that fails must fail the same way once the document is
reduced to its kinematic elements. Every chain that imports gets
its FK checked against an independent URDF FK written here from the XML
(xml.etree and numpy), and a few ``auto`` solves are checked by that FK.

The packages are test dependencies (pyproject's ``test`` extra, installed by
scripts/test.sh); without them the sweep is skipped, saying so.
"""

from __future__ import annotations

import re
import sys
import warnings
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

SOLVES_PER_CHAIN = 2
MOVABLE = {"revolute", "continuous", "prismatic", "floating", "planar", "spherical"}
KINEMATIC_CHILDREN = {"origin", "parent", "child", "axis", "limit", "mimic"}


def data_roots() -> list[Path]:
    roots = []
    try:
        import pybullet_data

        roots.append(Path(pybullet_data.getDataPath()))
    except ImportError:
        pass
    for entry in sys.path:
        candidate = Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            roots.append(candidate)
            break
    return roots


def rot(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation about a unit axis."""
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def floats(text: str | None, default: list[float]) -> np.ndarray:
    return np.array([float(v) for v in text.split()] if text else default)


def origin(joint: ET.Element) -> np.ndarray:
    """The URDF origin: translation xyz, then rotation Rz(yaw) Ry(pitch) Rx(roll)."""
    t = np.eye(4)
    o = joint.find("origin")
    if o is None:
        return t
    r, p, y = floats(o.get("rpy"), [0, 0, 0])
    t[:3, :3] = (
        rot(np.array([0, 0, 1.0]), y)
        @ rot(np.array([0, 1.0, 0]), p)
        @ rot(np.array([1.0, 0, 0]), r)
    )
    t[:3, 3] = floats(o.get("xyz"), [0, 0, 0])
    return t


def motion(joint: ET.Element, value: float) -> np.ndarray:
    t = np.eye(4)
    axis = floats(
        joint.find("axis").get("xyz") if joint.find("axis") is not None else None, [1, 0, 0]
    )
    axis = axis / np.linalg.norm(axis)
    if joint.get("type") == "prismatic":
        t[:3, 3] = axis * value
    elif joint.get("type") in ("revolute", "continuous"):
        t[:3, :3] = rot(axis, value)
    return t


class Document:
    """The link tree of a URDF file, read with xml.etree (independent of smoothik)."""

    def __init__(self, path: Path):
        self.path = path
        # As TinyXML (urdfdom, pybullet): trailing NUL bytes and a late XML
        # declaration are tolerated.
        text = re.sub(r"<\?xml\s[^>]*\?>", "", path.read_text().rstrip("\0 \r\n\t"))
        self.root = ET.fromstring(text)
        self.version = self.root.get("version", "1.0")
        self.joints = {j.get("name"): j for j in self.root.findall("joint")}
        self.parent_joint = {j.find("child").get("link"): j for j in self.root.findall("joint")}
        children: dict[str, list[ET.Element]] = {}
        for j in self.root.findall("joint"):
            children.setdefault(j.find("parent").get("link"), []).append(j)
        self.children = children
        links = [link.get("name") for link in self.root.findall("link")]
        self.roots = [link for link in links if link not in self.parent_joint]
        self.leaves = [link for link in links if link not in children]

    def chain(self, root: str, leaf: str) -> list[ET.Element] | None:
        path, link = [], leaf
        while link != root:
            joint = self.parent_joint.get(link)
            if joint is None or len(path) > len(self.joints):
                return None
            path.append(joint)
            link = joint.find("parent").get("link")
        return path[::-1]

    def chains(self) -> list[tuple[str, str, list[ET.Element]]]:
        found = []
        for root in self.roots:
            for leaf in self.leaves:
                path = self.chain(root, leaf)
                if path and sum(j.get("type") in MOVABLE for j in path) >= 3:
                    found.append((root, leaf, path))
        return found

    def kinematic_xml(self) -> str:
        """The document with every non-kinematic element removed."""
        robot = ET.Element(
            "robot", {k: v for k, v in self.root.attrib.items() if k in ("name", "version")}
        )
        for link in self.root.findall("link"):
            ET.SubElement(robot, "link", {"name": link.get("name", "")})
        for joint in self.root.findall("joint"):
            kept = ET.SubElement(robot, "joint", dict(joint.attrib))
            for child in joint:
                if child.tag in KINEMATIC_CHILDREN:
                    kept.append(child)
        return ET.tostring(robot, encoding="unicode")


def joint_value(
    doc: Document, chain: list[ET.Element], joint: ET.Element, values: dict[str, float]
) -> float | None:
    """The joint's value in the reference FK.

    Its variable, its leader's relation, or its locked value (lower == upper).
    """
    limit = joint.find("limit")
    if joint.get("type") in ("revolute", "prismatic") and limit is not None:
        omitted = "inf" if doc.version == "1.2" else "0"
        lo, hi = float(limit.get("lower", "-" + omitted)), float(limit.get("upper", omitted))
        if lo == hi:
            return lo
    mimic = joint.find("mimic")
    name = joint.get("name")
    if name in values:
        return values[name]
    if mimic is not None:
        leader = doc.joints.get(mimic.get("joint"))
        if leader is not None and leader in chain:
            lead = joint_value(doc, chain, leader, values)
            if lead is not None:
                return float(mimic.get("multiplier", "1")) * lead + float(mimic.get("offset", "0"))
    return None


def reference_fk(
    doc: Document, chain: list[ET.Element], names: list[str], q: np.ndarray
) -> np.ndarray:
    values = dict(zip(names, q, strict=True))
    t = np.eye(4)
    for joint in chain:
        t = t @ origin(joint)
        if joint.get("type") != "fixed":
            value = joint_value(doc, chain, joint, values)
            assert value is not None, f"{joint.get('name')} has no value"
            t = t @ motion(joint, value)
    return t


def pinocchio_fk(doc: Document, root: str, leaf: str, chain, names, q):
    """The chain's FK by Pinocchio (urdfdom), when it is installed and loads the file.

    Pinocchio is not a test dependency (its wheels weigh hundreds of MB); the
    numpy reference above is always run. Returns None when not available.
    """
    try:
        import pinocchio as pin
    except ImportError:
        return None
    if not hasattr(doc, "pin_model"):
        try:
            doc.pin_model = pin.buildModelFromXML(ET.tostring(doc.root, encoding="unicode"))
        except (RuntimeError, ValueError):
            doc.pin_model = None
    model = doc.pin_model
    if model is None:
        return None
    data = model.createData()
    values = dict(zip(names, q, strict=True))
    qp = pin.neutral(model)
    for joint in chain:
        if joint.get("type") == "fixed" or not model.existJointName(joint.get("name")):
            continue
        value = joint_value(doc, chain, joint, values)
        jm = model.joints[model.getJointId(joint.get("name"))]
        if jm.nq == 2:  # continuous joints are (cos, sin) in Pinocchio
            qp[jm.idx_q : jm.idx_q + 2] = [np.cos(value), np.sin(value)]
        else:
            qp[jm.idx_q] = value
    pin.framesForwardKinematics(model, data, qp)
    return (
        data.oMf[model.getFrameId(root)].inverse() * data.oMf[model.getFrameId(leaf)]
    ).homogeneous


def cause(message: str) -> str:
    """A short label of the cause an error names."""
    for pattern, label in [
        (r"mimic", "mimic leader missing, fixed or looped"),
        (r"is of type", "joint type a chain cannot hold"),
        (r"is not a number|is not \d numbers", "number that does not parse"),
        (r"lower > upper", "lower > upper"),
        (r"no <limit", "revolute/prismatic without <limit>"),
        (r"malformed", "malformed XML"),
        (r"finite", "non-finite number"),
        (r"axis", "zero axis"),
    ]:
        if re.search(pattern, message):
            return label
    return "other: " + message[:60]


def random_q(robot: sik.Robot, rng: np.random.Generator) -> np.ndarray:
    lo, hi = robot.limits.T
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi)


def test_every_chain_in_the_wild_imports_or_names_its_cause():
    roots = data_roots()
    if not roots:
        pytest.skip(
            "neither pybullet_data nor example-robot-data is installed (pyproject's test extra)"
        )
    rng = np.random.default_rng(12)
    files = sorted(p for r in roots for p in r.rglob("*.urdf"))
    stats: Counter[str] = Counter()
    failures: Counter[str] = Counter()
    fk_error = pin_error = 0.0
    problems = []
    for path in files:
        stats["files"] += 1
        try:
            doc = Document(path)
        except (ET.ParseError, AttributeError):
            stats["files ElementTree cannot read"] += 1
            continue
        for root, leaf, chain in doc.chains():
            stats["chains"] += 1
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    # The sweep is about kinematics: no mesh fitting (collision=False).
                    robot = sik.Robot.from_urdf(
                        path, base_link=root, tip_link=leaf, collision=False
                    )
                except sik.SmoothikError as err:
                    failures[cause(str(err))] += 1
                    try:
                        sik.Robot.from_urdf(doc.kinematic_xml(), base_link=root, tip_link=leaf)
                        problems.append(
                            f"{path}: {root}->{leaf} fails only with non-kinematic elements: {err}"
                        )
                    except sik.SmoothikError:
                        pass
                    continue
            stats["imported"] += 1
            names = robot.joint_names
            for _ in range(3):
                q = random_q(robot, rng)
                fk_error = max(
                    fk_error, float(np.abs(robot.fk(q) - reference_fk(doc, chain, names, q)).max())
                )
                pin_fk = pinocchio_fk(doc, root, leaf, chain, names, q)
                if pin_fk is not None:
                    stats["configurations checked by Pinocchio"] += 1
                    pin_error = max(pin_error, float(np.abs(robot.fk(q) - pin_fk).max()))
            for _ in range(SOLVES_PER_CHAIN):
                q = random_q(robot, rng)
                goal = robot.fk(q)
                result = robot.ik(goal if robot.dof >= 6 else goal[:3, 3], method="auto")
                stats["solves"] += 1
                if result.converged:
                    stats["solves converged"] += 1
                    reached = reference_fk(doc, chain, names, np.asarray(result.q))
                    if np.linalg.norm(reached[:3, 3] - goal[:3, 3]) > 1e-4:
                        problems.append(f"{path}: {root}->{leaf}: converged but FK misses the goal")
    print(
        f"\nURDF sweep: {dict(stats)}; failed by cause: {dict(failures)};"
        f" FK max error {fk_error:.2e} (numpy reference), {pin_error:.2e} (Pinocchio)"
    )
    assert not problems, "\n".join(problems[:20])
    assert stats["imported"] > 0
    assert fk_error < 1e-9
    assert pin_error < 1e-9
    assert not [c for c in failures if c.startswith("other")], failures
