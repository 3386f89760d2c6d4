"""Progress of long runs (``smoothik bench``, ``smoothik reach``) on stderr, drawn by tqdm.

On a terminal, a live bar redrawn in place (done/total, rate, time left). On
anything else (a file, a pipe, a CI log) no bar is drawn, so no ``\\r`` frames:
one line when the stage ends (done/total, seconds, rate), and while it runs at
most one line every :data:`HEARTBEAT_S` seconds. ``enabled=False`` (the
commands' ``--no-progress``/``--quiet``) writes nothing.

>>> import io
>>> log = io.StringIO()
>>> with Progress(3, "stage", stream=log) as bar:
...     bar.step(3)
>>> log.getvalue().startswith("stage: 3/3 in ")
True
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from tqdm import tqdm

#: Seconds between two progress lines when the output is not a terminal.
HEARTBEAT_S = 60.0


def is_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is an interactive terminal (False when it cannot say)."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


class Progress:
    """Progress of ``total`` units of work named ``label``.

    ``unit``: the work's unit in the lines ("samples"; empty: none).
    ``initial``: units already done before this run (resumed work): counted as
    done, not toward the rate. ``stream``: where to write (default stderr).
    A context manager; :meth:`close` ends the stage (idempotent).
    """

    def __init__(
        self,
        total: int,
        label: str,
        enabled: bool = True,
        stream: TextIO | None = None,
        unit: str = "",
        initial: int = 0,
    ):
        self.total = max(int(total), 1)
        self.label = label
        self.unit = unit
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.initial = int(initial)
        self.done = self.initial
        self.start = time.perf_counter()
        self._last_line = self.start
        self._closed = False
        self._bar: tqdm | None = None
        if enabled and is_terminal(self.stream):
            self._bar = tqdm(
                total=self.total,
                initial=self.initial,
                desc=label,
                unit=f" {unit}" if unit else "it",
                file=self.stream,
                mininterval=0.2,
                dynamic_ncols=True,
                leave=True,
            )

    @property
    def elapsed(self) -> float:
        """Seconds since the start."""
        return time.perf_counter() - self.start

    @property
    def rate(self) -> float:
        """Units per second done by this run (``initial`` excluded)."""
        dt = self.elapsed
        return (self.done - self.initial) / dt if dt > 0 else 0.0

    def step(self, count: int = 1) -> None:
        """Advance by ``count`` units."""
        self.done += int(count)
        if self._bar is not None:
            self._bar.update(int(count))
        elif self.enabled and time.perf_counter() - self._last_line >= HEARTBEAT_S:
            self._line(f"{self._count()}, {self.elapsed:.0f} s so far")

    def _count(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"{min(self.done, self.total)}/{self.total}{unit}"

    def _line(self, text: str) -> None:
        self._last_line = time.perf_counter()
        self.stream.write(f"{self.label}: {text}\n")
        self.stream.flush()

    def close(self) -> None:
        """End the stage: the bar's last frame on a terminal, else one summary line."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif self.enabled:
            unit = self.unit or "steps"
            self._line(f"{self._count()} in {self.elapsed:.1f} s ({self.rate:.3g} {unit}/s)")

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
