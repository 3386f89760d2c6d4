"""Run one solver on one robot's goal set, in a process of its own (so a crash stays contained).

Usage: ``python -m harness.worker SPEC.json``. The spec names the adapter, the URDF, base, tip,
the goal file (npz: goals, seed_<mode>, fk_configs), the per-solve budget and the time cap of the
run. The worker writes the solver's raw answers (NaN rows for 'no answer') and timings to the
spec's ``out`` npz; it checks nothing: the parent process checks every answer with its own FK.
"""

from __future__ import annotations

import importlib
import json
import sys
import time
import traceback
from importlib import metadata

import numpy as np
from adapters import ADAPTERS, UnavailableError

WARMUP = 3


def package_versions(packages: tuple[str, ...]) -> dict[str, str]:
    versions = {}
    for name in packages:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def run_mode(solver, goals, seeds, prepared, cap_s: float) -> dict:
    """Solve each goal from its seed, timing each call; stop once `cap_s` of solve time is spent."""
    n, dof = seeds.shape
    q_out = np.full((n, dof), np.nan)
    times = np.zeros(n, dtype=np.int64)
    errors: list[str] = []
    spent = 0
    done = 0
    for i in range(n):
        seed = seeds[i].copy()
        start = time.perf_counter_ns()
        try:
            q = solver.solve(prepared[i], seed)
        except Exception as err:  # a solver error is a failed solve, reported once
            q = None
            if not errors:
                errors.append(f"{type(err).__name__}: {err}")
        times[i] = time.perf_counter_ns() - start
        spent += times[i]
        if q is not None:
            q = np.asarray(q, dtype=float).reshape(-1)
            if q.shape[0] == dof:
                q_out[i] = q
        done = i + 1
        if spent > cap_s * 1e9:
            break
    return {"q": q_out[:done], "times": times[:done], "errors": errors, "goals": len(goals)}


def run_batch(solver, goals, seeds) -> tuple[np.ndarray, int]:
    start = time.perf_counter_ns()
    q = np.asarray(solver.solve_batch(goals, seeds), dtype=float)
    return q, time.perf_counter_ns() - start


def main(spec_path: str) -> int:
    with open(spec_path, encoding="utf-8") as f:
        spec = json.load(f)
    data = np.load(spec["goals"])
    arrays: dict[str, np.ndarray] = {}
    try:
        module = importlib.import_module(f"adapters.{ADAPTERS[spec['solver']]}")
    except ImportError as err:
        meta = {"name": spec["solver"], "status": "unavailable", "reason": f"import failed: {err}"}
        return write(spec["out"], meta, arrays)
    meta = {"name": module.NAME, "versions": package_versions(module.PACKAGES)}
    try:
        solver = module.setup(spec["urdf"], spec["base"], spec["tip"], spec["budget_s"])
    except (UnavailableError, ImportError) as err:
        meta.update(status="unavailable", reason=str(err))
        return write(spec["out"], meta, arrays)
    except Exception as err:
        meta.update(status="unavailable", reason=f"setup failed: {type(err).__name__}: {err}")
        traceback.print_exc()
        return write(spec["out"], meta, arrays)
    meta.update(status="ok", settings=solver.settings, modes={})
    if hasattr(solver, "fk"):
        arrays["fk"] = np.stack([solver.fk(q) for q in data["fk_configs"]])
    goals = data["goals"]
    prepare = getattr(solver, "prepare", lambda goal: goal)
    prepared = [prepare(g) for g in goals]
    for i in range(min(WARMUP, len(goals))):  # untimed: first-call costs stay out of the times
        try:
            solver.solve(prepared[i], data["seed_mid"][i].copy())
        except Exception:
            break  # the timed runs record the error
    for mode in spec["modes"]:
        seeds = data[f"seed_{mode}"]
        result = run_mode(solver, goals, seeds, prepared, spec["cap_s"])
        arrays[f"q_{mode}"] = result["q"]
        arrays[f"times_{mode}"] = result["times"]
        info = {"errors": result["errors"]}
        if hasattr(solver, "solve_batch"):
            try:
                q_batch, total_ns = run_batch(solver, goals, seeds)
            except Exception as err:
                info["errors"].append(f"batch: {type(err).__name__}: {err}")
            else:
                if q_batch.shape == seeds.shape:
                    arrays[f"batch_{mode}"] = q_batch
                    info["batch_ns"] = int(total_ns)
                else:
                    info["errors"].append(f"batch: q has shape {q_batch.shape}, not {seeds.shape}")
        meta["modes"][mode] = info
    return write(spec["out"], meta, arrays)


def write(out: str, meta: dict, arrays: dict[str, np.ndarray]) -> int:
    np.savez(out, meta=np.array(json.dumps(meta)), **arrays)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
