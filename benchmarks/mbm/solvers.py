"""The solvers side by side on MBM: smoothik, TRAC-IK + rejection, pink with barriers.

Each solver has ``name``, ``settings`` (for the report), ``prepare(case)``
(per-problem set-up outside the timing: the scene compiled, the goal
converted) and ``solve(case) -> Answer``, timed by the caller around
``solve`` alone. Answers are judged by cases.judge, never by the solver's own
flag.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from cases import Case, judge
from robots import PROXIES, RobotData

BUDGET_S = 0.050  # per problem, every solver


@dataclass
class Answer:
    """A solver's answer: ``q`` (the arm's joints) or None, the solver calls it
    made (restarts included), the answers it rejected for collision, and why
    it stopped without one."""

    q: np.ndarray | None
    calls: int = 1
    rejected: int = 0
    reason: str = ""
    distance: float | None = (
        None  # the solver's own minimum signed distance [m], where it gives one
    )


def _reseed(rng: np.random.Generator, limits: np.ndarray) -> np.ndarray:
    return rng.uniform(limits[:, 0], limits[:, 1])


def case_rng(case: Case, seed: int) -> np.random.Generator:
    """The same reseeds for a problem in every run and for every solver."""
    scenario = sum(map(ord, case.problem.scenario))
    return np.random.default_rng([seed, scenario, case.problem.index])


def accepts(call, **kwargs) -> bool:
    """Whether ``call(**kwargs)`` is accepted by this build: False only for a
    TypeError that names one of the keywords (an unknown argument); any other
    outcome, a result or another error, means the keywords exist."""
    try:
        call(**kwargs)
    except TypeError as e:
        return not any(k in str(e) for k in kwargs)
    except Exception:  # a ValueError on the probe's input: the keywords were taken
        return True
    return True


def collision_support(robot) -> tuple[bool, bool, bool]:
    """Which collision-aware signatures this smoothik build takes, found by
    trying them on the robot's middle configuration with an empty scene:
    ``robot.ik(goal, scene=, self_collision=None, margin=0.0)`` and
    ``robot.ik_batch(goals, scene=)`` and ``bases=`` there (issue 29, branch
    collision-ik)."""
    import smoothik as sik

    q = np.asarray(robot.middle())
    goal = np.asarray(robot.fk(q))
    empty = sik.Scene()
    ik = accepts(
        lambda **kw: robot.ik(goal, q0=q, max_iter=1, **kw),
        scene=empty,
        self_collision=None,
        margin=0.0,
    )

    def batch(**kw):
        return robot.ik_batch(goal[None], q0=q[None], max_iter=1, threads=1, **kw)

    scene_batch = accepts(batch, scene=empty)
    bases = scene_batch and accepts(batch, scene=empty, bases=np.eye(4)[None])
    return ik, scene_batch, bases


class Smoothik:
    """smoothik's IK, behind one function. With a build whose ``ik`` takes
    ``scene=`` (the collision-free IK of issue 29) it is one call,
    ``robot.ik(goal, q0=start, scene=scene, self_collision=None, margin=0.0)``,
    converged meaning collision-free by the proxies. Without it: ``ik``
    without the scene, then rejection by ``robot.in_collision`` with random
    reseeds within the budget (labelled "smoothik (rejection)")."""

    def __init__(
        self,
        robot,
        data: RobotData,
        budget_s: float = BUDGET_S,
        seed: int = 0,
        proxies: str = "spheres",
    ):
        self.robot = robot
        self.proxies = proxies
        self.data = data
        self.budget_s = budget_s
        self.seed = seed
        self.collision_ik, self.collision_batch, self.batch_bases = collision_support(robot)
        self.limits = np.asarray(robot.limits)
        label = PROXIES[proxies]
        if self.collision_ik:
            self.name = f"smoothik, {label}"
            self.settings = (
                "robot.ik(goal, q0=start, scene=scene, self_collision=None, margin=0.0): "
                "collision-free IK, defaults otherwise; the Rust column: the same problem "
                "in an ik_batch(scene=) of repeats, 1 thread"
            )
        else:
            self.name = f"smoothik (rejection), {label}"
            self.settings = (
                "this build has no ik(scene=): ik without the scene, answers rejected by "
                f"robot.in_collision, random reseeds, budget {budget_s * 1e3:g} ms "
                "(the loop runs in Python: no Rust column)"
            )

    def prepare(self, case: Case) -> None:
        self.rng = case_rng(case, self.seed)
        self.robot.in_collision(case.start, case.scene)  # compiles the scene's checker once

    def solve(self, case: Case) -> Answer:
        if self.collision_ik:
            res = self.robot.ik(
                case.goal, q0=case.start, scene=case.scene, self_collision=None, margin=0.0
            )
            # res.distance is measured on first read: read_distance reads it after the timing
            self.last = res
            return Answer(
                np.asarray(res.q) if res.converged else None,
                reason="" if res.converged else res.status,
            )
        t0 = time.perf_counter()
        seed, calls, rejected = case.start, 0, 0
        while True:
            res = self.robot.ik(case.goal, q0=seed)
            calls += 1
            if res.converged:
                if not self.robot.in_collision(res.q, case.scene):
                    return Answer(np.asarray(res.q), calls, rejected)
                rejected += 1
            if time.perf_counter() - t0 > self.budget_s:
                return Answer(None, calls, rejected, "budget")
            seed = _reseed(self.rng, self.limits)

    def read_distance(self, answer: Answer) -> None:
        """The last solve's distance into ``answer`` (outside the timing: the
        binding measures it on first read)."""
        last = getattr(self, "last", None)
        answer.distance = getattr(last, "distance", None)

    def rust_ns(self, case: Case, repeats: int = 20) -> float | None:
        """Time per solve inside the Rust batch loop (no Python call per solve):
        one ik_batch(scene=) of ``repeats`` copies of the problem, 1 thread,
        divided by ``repeats`` (enough copies that the hand-over to the batch's
        worker thread, milliseconds on a loaded machine, is spread thin). None
        on a build without ik_batch(scene=)."""
        if not self.collision_batch:
            return None
        goals = np.repeat(case.goal[None], repeats, axis=0)
        starts = np.repeat(case.start[None], repeats, axis=0)
        t0 = time.perf_counter_ns()
        self.robot.ik_batch(goals, q0=starts, scene=case.scene, threads=1)
        return (time.perf_counter_ns() - t0) / repeats


class TracikRejection:
    """TRAC-IK (pytracik, Speed mode, 5 ms per call) seeded by the start,
    reseeded at random until an answer passes the exact mesh check, within
    the budget: what users do today."""

    name = "TRAC-IK + rejection"

    def __init__(
        self,
        data: RobotData,
        checker,
        budget_s: float = BUDGET_S,
        per_call_s: float = 5e-3,
        seed: int = 0,
    ):
        from adapters import tracik

        self._tmp = tempfile.TemporaryDirectory()
        from harness.urdf_chain import chain_copy

        copy = chain_copy(
            data.meshes_path, data.spec.base, data.spec.tip, Path(self._tmp.name) / "chain.urdf"
        )
        self.solver = tracik.Solver(str(copy), data.spec.base, data.spec.tip, per_call_s)
        self.data = data
        self.checker = checker
        self.budget_s = budget_s
        self.seed = seed
        self.limits = data.chain.limits
        self.settings = (
            f"pytracik {self.solver.settings}; exact check (coal, meshes) of every answer; "
            f"random reseeds; budget {budget_s * 1e3:g} ms"
        )

    def prepare(self, case: Case) -> None:
        self.rng = case_rng(case, self.seed)
        self.native = self.solver.prepare(case.goal)

    def solve(self, case: Case) -> Answer:
        t0 = time.perf_counter()
        seed, calls, rejected = case.start, 0, 0
        while True:
            q = self.solver.solve(self.native, seed)
            calls += 1
            if q is not None:
                if self.checker.free(case.values(q, self.data)):
                    return Answer(q, calls, rejected)
                rejected += 1
            if time.perf_counter() - t0 > self.budget_s:
                return Answer(None, calls, rejected, "budget")
            seed = _reseed(self.rng, self.limits)


def make_solvers(args, data, robots: dict, checker, skipped):
    """The solvers ``args.solvers`` names that can run here (budgets and seed
    from ``args``), smoothik once per proxy variant of ``robots`` (variant ->
    (robot, sampled pairs added), "spheres" always among them); the others go
    to ``skipped``. Each solver's ``robot`` is the smoothik robot whose
    proxies judge its answers: its own for smoothik, the spheres' (the
    spherized URDF, which pink reads too) for the peers."""
    budget_s, seed = args.budget_ms / 1e3, args.seed
    spheres, added = robots["spheres"]
    out = []
    for name in args.solvers:
        try:
            if name == "smoothik":
                for variant in args.proxies:
                    out.append(Smoothik(robots[variant][0], data, budget_s, seed, variant))
                continue
            if name == "tracik":
                solver = TracikRejection(data, checker, budget_s, seed=seed)
            elif name == "pink":
                from pink_peer import PinkBarriers

                allowed = {frozenset(p) for p in added}
                solver = PinkBarriers(data, allowed, args.pink_budget_ms / 1e3)
            else:
                raise ValueError(f"unknown solver {name!r}")
            solver.robot = spheres
            out.append(solver)
        except ImportError as e:
            skipped.append(f"{name} on {data.spec.name}: not installed here ({e})")
    return out


def run_case(solver, case: Case, data, checker, row) -> None:
    """Solves ``case`` with ``solver`` (timed around solve alone), judges the
    answer (by ``solver.robot``'s proxies and the meshes) and adds both to
    ``row`` (report.Row); smoothik also in Rust."""
    checker.set_scene(case.scene_data)
    # The Rust column first: a batch hands over to a worker thread, and the
    # Python solve right after such a hand-over measured several times its
    # own time on a loaded machine. prepare compiles the scene's checker
    # (outside both timings) and warms it again for the Python solve.
    solver.prepare(case)
    if isinstance(solver, Smoothik):
        rust = solver.rust_ns(case)
        if rust is not None:
            row.rust_ns = (row.rust_ns or []) + [int(rust)]
    solver.prepare(case)
    t0 = time.perf_counter_ns()
    answer = solver.solve(case)
    ns = time.perf_counter_ns() - t0
    if isinstance(solver, Smoothik):
        solver.read_distance(answer)
    row.add(case.problem.name, judge(case, answer.q, data, solver.robot, checker), ns, answer)
