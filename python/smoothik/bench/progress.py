"""A tiny progress bar on stderr (no dependency): ``with Progress(total, label) as p: p.step()``."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Draws ``label [#####.....] done/total elapsed`` on one stderr line,
    redrawn at most every 0.2 s; silent when ``enabled`` is False."""

    def __init__(self, total: int, label: str, enabled: bool = True, stream: TextIO | None = None):
        self.total = max(int(total), 1)
        self.label = label
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0
        self.start = time.perf_counter()
        self._last = 0.0

    def step(self, count: int = 1) -> None:
        """Advance by ``count`` and redraw if due."""
        self.done += count
        now = time.perf_counter()
        if now - self._last > 0.2 or self.done >= self.total:
            self._last = now
            self._draw(now)

    def _draw(self, now: float) -> None:
        if not self.enabled:
            return
        width = 30
        filled = int(width * min(self.done, self.total) / self.total)
        bar = "#" * filled + "." * (width - filled)
        self.stream.write(
            f"\r{self.label:<28} [{bar}] {self.done}/{self.total} {now - self.start:6.1f} s"
        )
        self.stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.enabled:
            if self.done < self.total:
                self._draw(time.perf_counter())
            self.stream.write("\n")
            self.stream.flush()
