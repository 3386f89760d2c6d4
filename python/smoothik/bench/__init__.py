"""``smoothik bench``: the thesis's experiments (section 6 and the figures of
section 5) as one command that writes a report folder.

Modules: :mod:`~smoothik.bench.goals` (seeded goals and starts),
:mod:`~smoothik.bench.run` (timed solves with an independent FK check),
:mod:`~smoothik.bench.tables` (Tables 1-4 beside the thesis's numbers in
:mod:`~smoothik.bench.thesis_data`), :mod:`~smoothik.bench.figures`,
:mod:`~smoothik.bench.trajectory` (the WAM trajectory of section 6.2),
:mod:`~smoothik.bench.claims` (the thesis's conclusions as checks) and
:mod:`~smoothik.bench.report` (report.md, results.json, results.csv, PNGs).
"""
