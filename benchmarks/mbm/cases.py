"""One MBM problem made ready to solve and to judge.

A :class:`Case` holds the parsed files, the scene smoothik solves in (built
from the parsed objects with ``Scene.add``, its ``allowed`` from the scene's
ACM), the start (arm joints), the joint-space goal and its pose (the FK of
the goal, by the harness's own URDF chain, in the root link's frame).

:func:`judge` applies the success rule to an answer: the pose within 1e-5 m
and 1e-4 rad (the harness's FK), every joint within the URDF limits, free by
smoothik's proxies and free by the exact mesh check.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from exact import ExactChecker
from harness.urdf_chain import pose_error
from problems import Problem, Request, SceneData
from robots import RobotData, fixed_joint_mismatches

POSITION_TOL = 1e-5  # m
ORIENTATION_TOL = 1e-4  # rad
LIMIT_SLACK = (
    1e-6  # rad: pytracik reads the limits in single precision (benchmarks/peers/README.md)
)


def smoothik_scene(scene: SceneData):
    """A smoothik Scene with the parsed objects and allowed pairs (an object
    of k > 1 primitives becomes ``id#0 .. id#k-1``, its pairs expanded)."""
    import smoothik as sik
    from smoothik.collision import Box, Cylinder, Sphere

    out = sik.Scene()
    names: dict[str, list[str]] = {}
    for name, prims in scene.objects.items():
        names[name] = [name] if len(prims) == 1 else [f"{name}#{k}" for k in range(len(prims))]
        for part, p in zip(names[name], prims, strict=False):
            if p.kind == "box":
                shape = Box(list(p.size))
            elif p.kind == "cylinder":
                shape = Cylinder(p.size[0], p.size[1])
            else:
                shape = Sphere(p.size[0])
            out.add(part, shape, p.pose)
    pairs = []
    for pair in scene.allowed:
        a, b = sorted(pair)
        pairs += [(x, y) for x in names.get(a, [a]) for y in names.get(b, [b])]
    out.allowed = sorted(pairs)
    return out


def scene_differences(read, scene: SceneData, tol: float = 1e-9) -> list[str]:
    """How a smoothik Scene ``read`` (Scene.from_yaml of the same file)
    differs from the parsed ``scene``: missing or extra objects, poses (max
    entry difference), shapes, allowed pairs. Empty when they agree."""
    out = []
    want = {n for n, prims in scene.objects.items() if len(prims) == 1}
    got = set(read.names)
    if want != got:
        out.append(f"objects: missing {sorted(want - got)}, extra {sorted(got - want)}")
    for name in sorted(want & got):
        p = scene.objects[name][0]
        diff = float(np.abs(np.asarray(read.pose(name)) - p.pose).max())
        if diff > tol:
            out.append(f"{name}: pose differs by {diff:.3g}")
        shape = read.shape(name)
        size = (
            tuple(np.asarray(shape.size))
            if p.kind == "box"
            else (shape.radius, shape.length)
            if p.kind == "cylinder"
            else (shape.radius,)
        )
        if not np.allclose(size, p.size, atol=tol):
            out.append(f"{name}: {p.kind} {size} instead of {p.size}")
    allowed = {frozenset(pair) for pair in read.allowed}
    if allowed != scene.allowed:
        out.append(
            f"allowed: {len(scene.allowed - allowed)} pairs missing, "
            f"{len(allowed - scene.allowed)} extra"
        )
    return out


@dataclass
class Case:
    """A problem ready to solve: ``start`` and ``goal_q`` (the arm's joints,
    in the chain's order), ``goal`` (4, 4), ``extra`` (the request's other
    joints: the fingers, fixed in these URDFs), the scenes."""

    problem: Problem
    scene_data: SceneData
    request: Request
    scene: object
    start: np.ndarray
    goal_q: np.ndarray
    goal: np.ndarray
    extra: dict[str, float]
    notes: list[str] = field(default_factory=list)

    def values(self, q: np.ndarray, data: RobotData) -> dict[str, float]:
        """Every joint's value for the exact check: the arm at ``q``, the rest
        as the request's start state names them."""
        return {**self.extra, **data.arm_values(q)}


def make_case(problem: Problem, data: RobotData, compare_reader: bool = True) -> Case:
    scene_data = problem.scene()
    request = problem.request()
    start = data.arm_vector(request.start)
    goal_q = data.arm_vector(request.goal)
    extra = {k: v for k, v in request.start.items() if k not in data.spec.arm}
    case = Case(
        problem,
        scene_data,
        request,
        smoothik_scene(scene_data),
        start,
        goal_q,
        data.goal_pose(goal_q),
        extra,
    )
    case.notes += fixed_joint_mismatches(data.mesh_doc, extra)
    if compare_reader:
        import smoothik as sik

        try:
            read = sik.Scene.from_yaml(problem.scene_path)
            case.notes += [f"Scene.from_yaml: {d}" for d in scene_differences(read, scene_data)]
        except ValueError as e:
            case.notes.append(f"Scene.from_yaml: {type(e).__name__}: {e}")
    return case


@dataclass
class Verdict:
    """The success rule's parts for one answer (None: no answer)."""

    answered: bool
    position_error: float = np.inf
    orientation_error: float = np.inf
    within_limits: bool = False
    proxy_free: bool = False
    exact_free: bool = False
    exact_hits: list[tuple[str, str]] = field(default_factory=list)

    @property
    def reached(self) -> bool:
        return self.position_error <= POSITION_TOL and self.orientation_error <= ORIENTATION_TOL

    @property
    def success(self) -> bool:
        return self.reached and self.within_limits and self.proxy_free and self.exact_free

    @property
    def proxy_false_negative(self) -> bool:
        return self.answered and self.proxy_free and not self.exact_free


def judge(
    case: Case, q: np.ndarray | None, data: RobotData, robot, checker: ExactChecker
) -> Verdict:
    """The success rule applied to ``q`` (``checker`` set to the case's scene)."""
    if q is None or not np.all(np.isfinite(q)):
        return Verdict(False)
    q = np.asarray(q, dtype=float)
    p_err, o_err = pose_error(data.chain.fk(q), case.goal)
    lo, hi = data.chain.limits.T
    hits = checker.collisions(case.values(q, data))
    return Verdict(
        True,
        p_err,
        o_err,
        bool(np.all(q >= lo - LIMIT_SLACK) and np.all(q <= hi + LIMIT_SLACK)),
        not robot.in_collision(q, case.scene),
        not hits,
        hits,
    )
