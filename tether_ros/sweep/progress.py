"""The progress line of a sweep on a terminal: cases done of the total, failures, estimated time left."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    seconds = max(0, round(seconds))
    hours, rest = divmod(seconds, 3600)
    return f"{hours}:{rest // 60:02d}:{rest % 60:02d}"


class SweepProgress:
    """Rewrites one line (``\\r``) on a terminal; elsewhere (a log file, CI) prints nothing but the end."""

    def __init__(self, total: int, skipped: int = 0, stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.live = self.stream.isatty()
        self.total = total
        self.skipped = skipped
        self.done = skipped
        self.failed = 0
        self.started = time.monotonic()

    def line(self) -> str:
        elapsed = time.monotonic() - self.started
        ran = self.done - self.skipped
        remaining = self.total - self.done
        left = _clock(elapsed / ran * remaining) if ran else "?"
        resumed = f" ({self.skipped} from before)" if self.skipped else ""
        return (
            f"sweep: {self.done}/{self.total} cases{resumed}, {self.failed} failed, "
            f"{_clock(elapsed)} elapsed, {left} left"
        )

    def update(self, failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        if self.live:
            self.stream.write("\r" + self.line() + "\x1b[K")
            self.stream.flush()

    def finish(self) -> None:
        self.stream.write(("\r" if self.live else "") + self.line() + ("\x1b[K\n" if self.live else "\n"))
        self.stream.flush()
