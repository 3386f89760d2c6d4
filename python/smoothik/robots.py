"""The built-in robots: one function per robot, plus `names()` and `load()`.

Each function returns a fresh :class:`smoothik.Robot`; the numbers and their
sources are documented on each function (and in the Rust crate's
``model::robots`` module).
"""

from __future__ import annotations

from smoothik._core import Robot, robot_names

__all__ = [
    "iiwa14",
    "laparoscopic",
    "load",
    "names",
    "panda",
    "planar3r",
    "planar4r",
    "puma560",
    "ur5",
    "wam",
    "wam_barrett",
]


def names() -> list[str]:
    """Names of every built-in robot, sorted."""
    return list(robot_names())


def load(name: str) -> Robot:
    """Load a built-in robot by name; an unknown name raises
    :class:`smoothik.UnknownRobotError` listing the valid names."""
    return Robot.builtin(name)


def planar3r() -> Robot:
    """3R planar arm, links 0.4, 0.3, 0.2 m, limits [-pi, pi] (thesis section 4.1.1;
    the thesis gives no lengths, these continue the 4R arm of section 5.3)."""
    return load("planar3r")


def planar4r() -> Robot:
    """4R planar arm of thesis section 5.3: links 0.4, 0.3, 0.2, 0.1 m, every joint
    limited to [-pi/2, pi/2]."""
    return load("planar4r")


def wam() -> Robot:
    """Barrett WAM, DH table and limits of thesis section 4.4.3 (a3 = 0.045, a4 = -0.045,
    d3 = 0.55, d5 = 0.3, d7 = 0.06 m; limits ±2.6, ±2.0, ±2.8, [-0.9, 3.1], [-4.8, 1.3],
    ±1.6, ±2.2 rad). At q = 0 the tool is at (0, 0, 0.91) m."""
    return load("wam")


def wam_barrett() -> Robot:
    """Barrett WAM with the manufacturer's limits (WAM user manual): as :func:`wam` but
    J5 in [-4.76, 1.24] and J7 in [-3.0, 3.0] rad."""
    return load("wam_barrett")


def laparoscopic() -> Robot:
    """The 10-joint laparoscopic arm of thesis section 4.4.2 (prismatic joint 1, passive
    joints 6 and 7, spherical wrist 8-10). The thesis gives no numbers for a, l2, l3, l4:
    we chose 0.05, 0.3, 0.35, 0.3 m, and [-0.2, 0.2] m for the prismatic joint."""
    return load("laparoscopic")


def panda() -> Robot:
    """Franka Emika Panda, modified DH with the 0.107 m flange and the published joint
    limits (Franka Control Interface documentation)."""
    return load("panda")


def iiwa14() -> Robot:
    """KUKA LBR iiwa 14 R820, standard DH (d = 0.36, 0.42, 0.40, 0.126 m) and limits
    ±170°, ±120°, ±170°, ±120°, ±170°, ±120°, ±175° (KUKA specification)."""
    return load("iiwa14")


def ur5() -> Robot:
    """Universal Robots UR5 (CB3), standard DH from Universal Robots' published table,
    joint range ±360° on every joint."""
    return load("ur5")


def puma560() -> Robot:
    """Unimation PUMA 560, standard DH and joint limits of Corke's Robotics Toolbox model."""
    return load("puma560")
