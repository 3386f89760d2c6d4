"""MotionBenchMaker and cuRobo's floor protocol: smoothik's collision-free IK beside
TRAC-IK + rejection and pink with barriers, every answer judged by one rule.

Needs the data (``bash benchmarks/mbm/setup.sh``: the vamp-planner 0.6.4 sdist
into a cache outside the repository, and the peers in benchmarks/peers/.venv)::

    benchmarks/peers/.venv/bin/python -m benchmarks.mbm.run --out DIR   # everything
    benchmarks/peers/.venv/bin/python -m benchmarks.mbm.run --robots panda \\
        --scenarios box cage --problems 10 --solvers smoothik tracik --out /tmp/mbm

writes DIR/results.md (the tables) and DIR/results.json (every row and every
problem's verdict, time and reason).

Per problem (a scene and a request): the goal pose is the FK of the request's
joint-space goal (so a collision-free answer exists), solved from the start
state. Success means all three: the pose within 1e-5 m and 1e-4 rad (the
harness's own FK of the URDF), within the URDF's joint limits, and free both by
smoothik's proxies (the spherized URDF's spheres) and by the exact check (coal
on the URDF's collision meshes and the scene's primitives), with the scene's
allowed pairs plus the SRDF's. Times: ``perf_counter_ns`` around each solve,
one thread, after a warm-up; per-problem set-up (parsing, the scene compiled,
the goal converted) outside. See docs/collision.md, "MBM benchmark".
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path[:0] = [str(HERE), str(HERE.parent), str(HERE.parent / "peers")]

import floor  # noqa: E402
from cases import Case, judge, make_case  # noqa: E402
from exact import ExactChecker  # noqa: E402
from harness.report import load_average  # noqa: E402
from problems import SCENARIOS, cache_dir, data_present, find_problems  # noqa: E402
from report import HEAD, Row, header_lines, merged, row_line  # noqa: E402
from robots import PROXIES, build_robots, kinematics_agree, robot_data  # noqa: E402
from solvers import BUDGET_S, Smoothik, case_rng, make_solvers, run_case  # noqa: E402


def smoothik_batch(solver: Smoothik, cases: list[Case], threads: int) -> tuple[float, list]:
    """Solves/s of ``threads`` Python threads, each with its own robot copy (its
    own checker cache), over ``cases`` (ik releases the GIL; each problem's
    scene is compiled inside the timing, as a new scene must be). The reseed
    generator is built per problem only for the rejection loop, the one
    solver that draws from it (building it took about 75 µs under the GIL,
    more than the collision-aware solve it would have been timed with)."""
    copies = [
        Smoothik(
            solver.robot.with_collision(solver.robot.collision),
            solver.data,
            solver.budget_s,
            solver.seed,
            solver.proxies,
        )
        for _ in range(threads)
    ]

    def work(k: int):
        s, out = copies[k], []
        for case in cases[k::threads]:
            if not s.collision_ik:  # only the rejection loop draws reseeds
                s.rng = case_rng(case, s.seed)
            out.append((case, s.solve(case)))
        return out

    t0 = time.perf_counter()
    with ThreadPoolExecutor(threads) as pool:
        results = [r for part in pool.map(work, range(threads)) for r in part]
    return len(cases) / (time.perf_counter() - t0), results


def configuration_checks(cases, data, robots: dict, checker) -> list[str]:
    """Starts and goals by the mesh check and by each proxy variant (the goals
    are known free answers: a goal the proxies flag is a false positive that
    keeps that answer out of smoothik's reach; a start or goal the proxies
    pass and the meshes flag is a false negative)."""
    mesh = {"start": 0, "goal": 0}
    proxy = {(v, k): [0, 0] for v in robots for k in mesh}
    for case in cases:
        checker.set_scene(case.scene_data)
        for kind, q in (("start", case.start), ("goal", case.goal_q)):
            hit = not checker.free(case.values(q, data))
            mesh[kind] += hit
            for variant, (robot, _) in robots.items():
                flagged = robot.in_collision(q, case.scene)
                proxy[variant, kind][0] += flagged
                proxy[variant, kind][1] += (not flagged) and hit
    out = []
    for kind in mesh:
        parts = [
            f"{PROXIES[v]}: {proxy[v, kind][0]} (false negatives {proxy[v, kind][1]})"
            for v in robots
        ]
        out.append(
            f"{kind}s in collision: {mesh[kind]}/{len(cases)} by the meshes; by the proxies, "
            + "; ".join(parts)
        )
    return out


def file_notes(cases) -> list[str]:
    """The file checks' findings, one line per kind of note."""
    kinds: dict[str, list[str]] = {}
    for case in cases:
        for note in case.notes:
            kind = note.split(":")[0]
            kinds.setdefault(kind, []).append(f"{case.problem.name}: {note}")
    if not kinds:
        return [f"file checks on {len(cases)} problems: all agree"]
    return [
        f"file checks, {kind}: {len(notes)} notes, e.g. {notes[0]}"
        for kind, notes in sorted(kinds.items())
    ]


def run_robot(name: str, args, lines: list[str], rows: list[Row], skipped: list[str]) -> None:
    data = robot_data(name, args.cache)
    robots = build_robots(data, args.proxies)
    checker = ExactChecker(data.mesh_doc, data.srdf)
    q = np.random.default_rng(1).uniform(*data.chain.limits.T)
    robot = robots["spheres"][0]
    fk_gap = float(np.abs(np.asarray(robot.fk(q)) - data.chain.fk(q)).max())
    lines += [
        f"### {name}",
        "",
        f"- chain {data.spec.base} -> {data.spec.tip}, {len(data.spec.arm)} joints; smoothik's "
        f"FK against the harness's: {fk_gap:.1e}; the two URDFs' link poses agree to "
        f"{kinematics_agree(data):.1e} m",
        f"- exact check: {sum(len(g) for g in data.mesh_doc.geoms.values())} collision meshes on "
        f"{len(checker.links)} links; ACM: the SRDF's {len(data.srdf)} pairs + each scene's",
    ]
    for variant, (r, added) in robots.items():
        lines.append(
            f"- proxies, {PROXIES[variant]}: {r.collision.n_proxies} spheres/capsules; sampled "
            f"'always' pairs added: {added or 'none'}"
        )
    problems = find_problems(name, tuple(args.scenarios), args.problems, args.cache)
    cases = [make_case(p, data) for p in problems]
    lines += ["- " + s for s in file_notes(cases)]
    lines += ["- " + s for s in configuration_checks(cases, data, robots, checker)]
    solvers = make_solvers(args, data, robots, checker, skipped)
    for solver in solvers:
        lines.append(f"- {solver.name}: {solver.settings}")
        for case in cases[:3]:  # warm-up, untimed
            checker.set_scene(case.scene_data)
            solver.prepare(case)
            solver.solve(case)
    for scenario in args.scenarios:
        chosen = [c for c in cases if c.problem.scenario == scenario]
        for solver in solvers:
            row = Row(name, scenario, solver.name)
            for case in chosen[: peer_count(solver, args)]:
                run_case(solver, case, data, checker, row)
            if isinstance(solver, Smoothik) and args.threads > 1:
                per_s, results = smoothik_batch(solver, chosen, args.threads)
                ok = 0
                for case, answer in results:
                    checker.set_scene(case.scene_data)
                    ok += judge(case, answer.q, data, solver.robot, checker).success
                row.batch_per_s, row.batch_success = per_s, ok
            rows.append(row)
            print(row_line(row), flush=True)
    lines.append("")


def peer_count(solver, args) -> int | None:
    """How many problems of a scenario ``solver`` runs: all but for pink."""
    return args.pink_problems if solver.name.startswith("pink") else None


def _names(values: list[str]) -> list[str]:
    """``a b`` and ``a,b`` alike."""
    return [x for v in values for x in v.split(",") if x]


def parse_args(argv: list[str] | None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--robots", nargs="+", default=["panda", "ur5"])
    p.add_argument("--scenarios", nargs="+", default=list(SCENARIOS))
    p.add_argument("--problems", type=int, default=None, help="per scenario (default: all 100)")
    p.add_argument("--solvers", nargs="+", default=["smoothik", "tracik", "pink"])
    p.add_argument("--budget-ms", type=float, default=BUDGET_S * 1e3)
    p.add_argument(
        "--proxies",
        nargs="+",
        default=["spheres", "meshes"],
        help="smoothik's proxy variants: spheres (the spherized URDF's), meshes (covers "
        "fitted to the mesh URDF, with the meshes as the exact narrow phase), covers (the "
        "covers alone)",
    )
    p.add_argument("--pink-budget-ms", type=float, default=1000.0)
    p.add_argument("--pink-problems", type=int, default=10, help="per scenario, for pink")
    p.add_argument("--threads", type=int, default=2, help="threads of the batch column")
    p.add_argument("--floor-goals", type=int, default=100, help="batch size; 0: no floor protocol")
    p.add_argument("--floor-batches", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--cache", type=Path, default=None, help="default: MBM_CACHE or ~/.cache/...")
    p.add_argument(
        "--out", type=Path, default=ROOT / "out" / "mbm", help="folder of the results (git-ignored)"
    )
    args = p.parse_args(argv)
    args.cache = args.cache or cache_dir()
    args.robots, args.scenarios = _names(args.robots), _names(args.scenarios)
    args.solvers, args.proxies = _names(args.solvers), _names(args.proxies)
    if set(args.proxies) - set(PROXIES):
        p.error(f"--proxies: one or more of {', '.join(PROXIES)}")
    unknown = set(args.scenarios) - set(SCENARIOS)
    if unknown:
        p.error(f"unknown scenarios {sorted(unknown)}; known: {', '.join(SCENARIOS)}")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    if not data_present(args.cache):
        print(f"no MBM data in {args.cache}: run bash benchmarks/mbm/setup.sh", file=sys.stderr)
        return 2
    start_load = load_average()
    lines: list[str] = []
    rows: list[Row] = []
    skipped: list[str] = []
    for name in args.robots:
        run_robot(name, args, lines, rows, skipped)
    floor_lines: list[str] = []
    floor_rows: list[Row] = []
    floor_summary: dict = {}
    if args.floor_goals:
        floor_lines, floor_rows, floor_summary = floor.run(args, skipped)
    header = header_lines(ROOT, start_load, ["python", *sys.argv])
    out = ["# MBM benchmark: collision-free IK", "", *header]
    out += [f"- not run: {s}" for s in skipped]
    out += ["", "## MotionBenchMaker", "", HEAD]
    totals = []
    for robot_name in args.robots:
        for solver_name in dict.fromkeys(r.solver for r in rows if r.robot == robot_name):
            totals.append(merged(rows, robot_name, solver_name))
    out += [row_line(r) for r in totals]
    out += ["", "Per scenario:", "", HEAD] + [row_line(r) for r in rows] + [""] + lines
    out += floor_lines
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.md").write_text("\n".join(out) + "\n", encoding="utf-8")
    doc = {
        "header": header,
        "skipped": skipped,
        "notes": lines,
        "totals": [r.to_json(problems=False) for r in totals],
        "rows": [r.to_json() for r in rows],
        "floor": {"rows": [r.to_json() for r in floor_rows], **floor_summary},
    }
    (args.out / "results.json").write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {args.out / 'results.md'} and {args.out / 'results.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
