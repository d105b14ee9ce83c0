"""A one-line progress display for a terminal: simulated time of the total, real-time factor, events."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from typing import TextIO

REFRESH_INTERVAL_S = 0.2
"""Wall seconds between redraws, so that drawing never slows a fast run."""


@dataclass
class Progress:
    total_s: float
    stream: TextIO = field(default_factory=lambda: sys.stderr)
    enabled: bool | None = None
    """None: draw only when the stream is a terminal."""
    _started: float = field(default_factory=time.monotonic, init=False)
    _last_draw: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        if self.enabled is None:
            self.enabled = self.stream.isatty()

    def line(self, simulated_s: float, events: int) -> str:
        elapsed = max(time.monotonic() - self._started, 1e-9)
        percent = 100.0 * simulated_s / self.total_s if self.total_s else 100.0
        return (
            f"t = {simulated_s:,.0f} / {self.total_s:,.0f} s ({percent:5.1f} %)  "
            f"real-time factor {simulated_s / elapsed:,.0f}x  events {events}"
        )

    def update(self, simulated_s: float, events: int, *, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if force or now - self._last_draw >= REFRESH_INTERVAL_S:
            self._last_draw = now
            self.stream.write("\r" + self.line(simulated_s, events) + "\033[K")
            self.stream.flush()

    def finish(self, simulated_s: float, events: int) -> None:
        if self.enabled:
            self.update(simulated_s, events, force=True)
            self.stream.write("\n")
            self.stream.flush()
