"""No crash, no hang, the same answer under load, and Ctrl-C that works (issue 11).

Every probe of tests/data/robustness_probes.json runs in a child process, so
that an abort or a panic shows as a failed probe rather than a dead test
runner; a probe that runs past its time limit is killed and fails as a hang.
The other tests start their own child processes too: a SIGINT sent to a long
Rust call, a fork after a batch, and a batch solved while the machine is
loaded. Time limits here only detect hangs (generous multiples of the normal
run time); speed is measured in the benchmarks, never asserted.
"""

from __future__ import annotations

import json
import os
import queue
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import smoothik as sik

PROBE_FILE = Path(__file__).parent / "data" / "robustness_probes.json"
PROBES = json.loads(PROBE_FILE.read_text())["probes"]

RUNNER = textwrap.dedent(
    """
    import builtins, json, sys
    import numpy as np
    import smoothik as sik
    from smoothik import _core

    import atexit, contextlib, io, pathlib, shutil, tempfile

    def cli(*argv):
        # The smoothik command run in this process: (exit code, stderr lines).
        # An exception it lets escape (a traceback) escapes the probe too.
        from smoothik.cli import main
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main([str(a) for a in argv])
            except SystemExit as e:
                code = e.code
        return code, err.getvalue().splitlines()

    def usage_error(*argv):
        # The one line of a usage error (exit code 2) of the smoothik command.
        code, err = cli(*argv)
        assert code == 2 and len(err) == 1 and ": error: " in err[0], (code, err)
        return err[0]

    def tmpdir():
        # A new empty folder, removed when the runner exits.
        path = pathlib.Path(tempfile.mkdtemp(prefix="smoothik-probe-"))
        atexit.register(shutil.rmtree, path, True)
        return path

    wam = sik.robots.wam()
    scope = {
        "np": np, "sik": sik, "_core": _core, "wam": wam,
        "planar3r": sik.robots.planar3r(), "planar4r": sik.robots.planar4r(),
        "g": wam.fk(wam.middle() + 0.2),
        "cli": cli, "usage_error": usage_error, "tmpdir": tmpdir,
    }
    print(json.dumps({"ready": True}), flush=True)
    for line in sys.stdin:
        probe = json.loads(line)
        print(json.dumps({"started": probe["id"]}), flush=True)
        out = {"id": probe["id"], "outcome": "ok"}
        try:
            exec(probe["code"], dict(scope))
        except Exception as e:  # a BaseException (PanicException, KeyboardInterrupt) ends the run
            cls = getattr(sik, probe["expect"], None) or getattr(builtins, probe["expect"], None)
            out = {
                "id": probe["id"],
                "outcome": type(e).__name__,
                "expected": isinstance(cls, type) and isinstance(e, cls),
                "message": str(e),
            }
        print(json.dumps(out), flush=True)
    """
)


class Runner:
    """A child Python process that runs probes one at a time."""

    def __init__(self) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-c", RUNNER],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.lines: queue.Queue[str | None] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self._next(120.0)

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)

    def _next(self, timeout: float) -> dict | None:
        try:
            line = self.lines.get(timeout=timeout)
        except queue.Empty:
            return None
        return None if line is None else json.loads(line)

    def run(self, probe: dict) -> dict:
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps(probe) + "\n")
        self.proc.stdin.flush()
        self._next(60.0)
        result = self._next(float(probe["timeout_s"]))
        if result is not None:
            return result
        alive = self.proc.poll() is None
        self.close()
        assert self.proc.stderr is not None
        stderr = self.proc.stderr.read()[-2000:]
        what = "hang" if alive else f"died (exit {self.proc.returncode})"
        return {"id": probe["id"], "outcome": what, "expected": False, "message": stderr}

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()


@pytest.fixture(scope="module")
def probe_results() -> dict[str, dict]:
    """Every probe's outcome, from as few child processes as the probes allow."""
    results: dict[str, dict] = {}
    runner = Runner()
    for probe in PROBES:
        results[probe["id"]] = out = runner.run(probe)
        if out["outcome"] in ("hang",) or out["outcome"].startswith("died"):
            runner = Runner()
    runner.close()
    return results


def test_probe_ids_are_unique_and_cover_the_issue():
    ids = [p["id"] for p in PROBES]
    assert len(ids) == len(set(ids))
    items = {p.get("issue_item") for p in PROBES}
    assert {1, 4, 7, 8, 9, 10, 11, 12, 15} <= items
    assert None in items  # probes beyond the issue's samples


@pytest.mark.parametrize("probe", PROBES, ids=[p["id"] for p in PROBES])
def test_probe(probe, probe_results):
    """The probe ends normally with its expected outcome and message."""
    out = probe_results[probe["id"]]
    if probe["expect"] == "ok":
        assert out["outcome"] == "ok", out
        return
    assert out["outcome"] != "PanicException", out
    assert out.get("expected"), out
    assert len(out["message"]) < 2000, out
    if "match" in probe:
        assert re.search(probe["match"], out["message"]), out


PRELUDE = (
    "import numpy as np, smoothik as sik\n"
    "wam, panda = sik.robots.wam(), sik.robots.panda()\n"
    # No closed form proves a far goal out of reach for this arm (the Panda's does).
    "lap = sik.robots.laparoscopic()\n"
    "far = np.eye(4)\n"
    "far[0, 3] = 5.0\n"
)

# 400 poses of the WAM on a closed loop in joint space, within its limits.
LOOP = (
    "np.array([wam.fk([0.0, 0.3, 0.0, 1.5, 0.0, 0.5, 0.0] + 0.4 * np.sin(t + np.arange(7))) "
    "for t in np.linspace(0, 2 * np.pi, 400, endpoint=False)])"
)

LONG_CALLS = {
    "ik_transpose_huge_max_iter": "wam.ik([5, 5, 5], method='transpose', max_iter=10**12, "
    "stall_window=0)",
    "batch_of_unreachable_goals": "wam.ik_batch(np.tile([5.0, 5, 5], (10**6, 1)), method='dls', "
    "max_iter=10**6, stall_window=0)",
    "batch_auto_restarts": "lap.ik_batch(np.array([far] * 10**4), method='auto', "
    "params={'max_restarts': 10**6})",
    "auto_restarts": "lap.ik(far, method='auto', params={'max_restarts': 10**6})",
    "trajectory_of_unreachable_goals": "wam.ik_trajectory(np.tile([5.0, 5, 5], (10**5, 1)), "
    "method='dls', max_iter=10**6, stall_window=0)",
    # Issue 26, E12: every stage of path mode asks the hook (a closed loop of
    # 400 poses, 250 times round; with prove_minimum, the continuity graphs).
    "ik_path_long_loop": f"wam.ik_path(np.tile({LOOP}, (250, 1, 1)), threads=2)",
    "ik_path_prove_minimum": f"wam.ik_path(np.tile({LOOP}, (10, 1, 1)), prove_minimum=True)",
    # Issue 29: the certificates of a path in a scene ask the hook too.
    "ik_path_in_a_scene": "s = sik.Scene(); s.add('ball', sik.collision.Sphere(0.05), np.eye(4)); "
    f"wam.ik_path(np.tile({LOOP}, (250, 1, 1)), scene=s, threads=2)",
    # Issue 26, E7: 10**5 rows of three stacked levels (about 1 ms a row).
    "controller_step_batch": "lvl = [sik.control.Frame('tool', far)] + [sik.control.Position("
    "f'j{k}', [0.1 * k, 0.2, 0.3]) for k in range(1, 8)]; c = sik.Controller(wam, [lvl] * 3); "
    "c.step_batch(np.tile(wam.middle(), (10**5, 1)), 0.01)",
}


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_ctrl_c_stops_a_long_rust_call(name):
    """SIGINT during a long Rust call ends the process with KeyboardInterrupt, promptly.

    Printed (not asserted: speed is measured, never asserted): how long after
    the signal the call raised KeyboardInterrupt (the child's own clock,
    CLOCK_MONOTONIC, shared by the processes), and when the process was gone.
    """
    code = (
        PRELUDE
        + "import sys, time\nprint('ready', flush=True)\ntry:\n    "
        + LONG_CALLS[name]
        + "\nexcept KeyboardInterrupt:\n"
        + "    print(f'raised at {time.monotonic()!r}', file=sys.stderr, flush=True)\n"
        + "    raise\nprint('finished')\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)  # inside the Rust call by now
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"{name}: still running 20 s after SIGINT")
    waited = time.monotonic() - sent
    assert "finished" not in out, "the call ended before the signal: make it longer"
    assert "KeyboardInterrupt" in err, err[-2000:]
    assert waited < 20
    raised = re.search(r"raised at ([0-9.e+-]+)", err)
    assert raised is not None, err[-2000:]
    print(
        f"{name}: KeyboardInterrupt {float(raised.group(1)) - sent:.3f} s after SIGINT, "
        f"process gone after {waited:.3f} s"
    )


FORK_CHILD = PRELUDE + textwrap.dedent(
    """
    import multiprocessing as mp
    G = np.array([wam.fk(wam.middle() + 0.05 * k) for k in range(16)])
    parent = wam.ik_batch(G).q
    wam.ik_batch(G, threads=2)

    def child(out):
        out.put((wam.ik_batch(G).q.tolist(), wam.ik_batch(G, threads=2).q.tolist()))

    ctx = mp.get_context("fork")
    out = ctx.Queue()
    p = ctx.Process(target=child, args=(out,))
    p.start()
    a, b = out.get(timeout=60)
    p.join(60)
    assert p.exitcode == 0
    assert np.array_equal(np.array(a), parent) and np.array_equal(np.array(b), parent)
    print("fork ok")
    """
)


@pytest.mark.skipif(sys.platform != "linux", reason="fork start method")
def test_batch_in_a_forked_child_after_the_parent_used_the_pool():
    """A multiprocessing (fork) child solves a batch after its parent did: no deadlock."""
    res = subprocess.run(
        [sys.executable, "-c", FORK_CHILD], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0 and "fork ok" in res.stdout, res.stderr[-2000:]


def mixed_goals(robot: sik.Robot, n: int) -> np.ndarray:
    """Reachable poses (FK of random configurations) and a few far out of reach."""
    rng = np.random.default_rng(7)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    goals = np.array([robot.fk(rng.uniform(lo, hi)) for _ in range(n)])
    goals[::10, :3, 3] += 3.0
    return goals


@pytest.mark.parametrize("name", ["panda", "ur5", "laparoscopic"])
def test_auto_is_bit_identical_across_thread_counts_under_load(name):
    """The default budget of auto counts restarts and iterations, not time: with
    the machine loaded by a busy process, threads=1, 2 and None give the same bits."""
    robot = sik.robots.load(name)
    task = "position" if name == "laparoscopic" else None
    goals = mixed_goals(robot, 60)
    if task == "position":
        goals = goals[:, :3, 3]
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        runs = [robot.ik_batch(goals, method="auto", task=task, threads=t) for t in (1, 2, None)]
    finally:
        busy.kill()
        busy.wait()
    for other in runs[1:]:
        np.testing.assert_array_equal(other.q, runs[0].q)
        assert other.status == runs[0].status
    one = [robot.ik(goal, method="auto", task=task) for goal in goals[:10]]
    np.testing.assert_array_equal(np.array([r.q for r in one]), runs[0].q[:10])
    assert runs[0].converged[1:10].all()


def test_a_long_trace_grows_with_the_steps_taken():
    """max_iter up to the trace cap records only the steps taken (no preallocation of
    max_iter rows), and its memory follows them."""
    wam = sik.robots.wam()
    res = wam.ik([5.0, 5.0, 5.0], method="dls", trace=True, max_iter=20000, stall_window=0)
    assert res.iterations == 20000
    assert len(res.trace) == 20001
    assert res.trace.q.shape == (20001, 7)
    assert np.all(np.isfinite(res.trace.error))
