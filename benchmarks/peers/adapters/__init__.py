"""One adapter module per solver, all with the same small interface.

An adapter module defines:

- ``NAME``: the solver's name in the report; ``PACKAGES``: the PyPI distributions whose versions
  the report records.
- ``setup(urdf_path, base, tip, budget_s) -> solver``: build a solver for the chain ``base`` ->
  ``tip`` of the kinematics-only URDF at ``urdf_path``; ``budget_s`` is the per-solve time budget
  for solvers that take one. Raise ``UnavailableError(reason)`` (or let ImportError through)
  when the solver cannot run in this environment.

The solver object has:

- ``solve(goal, q_seed) -> q or None``: ``goal`` is a (4, 4) pose of ``tip`` in the ``base`` frame
  (or what ``prepare`` made of it), ``q_seed`` the (n,) initial configuration; ``q`` is (n,) in
  the URDF's movable-joint order from base to tip, None when the solver itself reports failure.
  Each call is timed; it runs on one thread.
- ``settings``: a short string of the settings used, for the report.
- optional ``prepare(goal) -> native``: converts a goal to the solver's own input type, outside
  the timed region.
- optional ``solve_batch(goals, seeds) -> (N, n)`` array (NaN rows for failures): a batch API,
  timed as a whole for the throughput column.
- optional ``fk(q) -> (4, 4)``: the solver's own FK, compared with the harness's FK.

No adapter uses the harness's FK or URDF parser: the check stays independent of every solver.
"""

ADAPTERS = {
    "smoothik": "smoothik_adapter",
    "tracik": "tracik",
    "rtb": "rtb",
    "klampt": "klampt_adapter",
    "pinocchio": "pinocchio_clik",
    "ikpy": "ikpy_adapter",
}


class UnavailableError(RuntimeError):
    """The solver cannot run in this environment; the message says why."""
