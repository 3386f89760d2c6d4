"""A progress line for map runs on stderr: samples done, rate and time left."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class RateProgress:
    """Draws ``label [####....] done/total samples  rate/s  ETA`` on one line,
    at most every 0.5 s; ``initial`` samples (resumed shards) count as done but
    not toward the rate. Silent when ``enabled`` is False."""

    def __init__(
        self,
        total: int,
        label: str = "reach",
        initial: int = 0,
        enabled: bool = True,
        stream: TextIO | None = None,
    ):
        self.total = max(int(total), 1)
        self.label = label
        self.initial = int(initial)
        self.done = int(initial)
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()
        self._last = 0.0

    @property
    def rate(self) -> float:
        """Samples per second solved by this run so far."""
        dt = time.perf_counter() - self.start
        return (self.done - self.initial) / dt if dt > 0 else 0.0

    def step(self, count: int) -> None:
        """Advance by ``count`` samples and redraw if due."""
        self.done += int(count)
        now = time.perf_counter()
        if now - self._last > 0.5 or self.done >= self.total:
            self._last = now
            self.draw()

    def draw(self) -> None:
        """Redraw the line now."""
        if not self.enabled:
            return
        width = 24
        filled = int(width * min(self.done, self.total) / self.total)
        rate = self.rate
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta = f"{left:6.0f} s left" if left == left else "   ? s left"
        self.stream.write(
            f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
            f"{self.done}/{self.total} samples {rate:9.0f}/s {eta}"
        )
        self.stream.flush()

    def close(self) -> None:
        """Final redraw and newline."""
        if self.enabled:
            self.draw()
            self.stream.write("\n")
            self.stream.flush()
