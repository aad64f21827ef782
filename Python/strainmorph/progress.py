"""A one-line progress bar for terminals."""
from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


class ProgressBar:
    """Redraws ``label [#####.....] k/total  note  elapsed/left`` in place on a terminal.

    ``update(done, note)`` after each unit of work; ``close()`` ends the line. Nothing is drawn
    when the stream is not a terminal (logs and pipes get no carriage returns).
    """

    def __init__(self, total: int, label: str, stream: Optional[TextIO] = None, width: int = 30) -> None:
        self.total, self.label, self.width = max(total, 1), label, width
        self.stream = stream if stream is not None else sys.stdout
        self.enabled = self.stream.isatty()
        self.start = time.monotonic()
        self._last_length = 0

    def update(self, done: int, note: str = "") -> None:
        """Shows that ``done`` of ``total`` units are finished."""
        if not self.enabled:
            return
        fraction = min(max(done / self.total, 0.0), 1.0)
        filled = int(round(fraction * self.width))
        elapsed = time.monotonic() - self.start
        left = elapsed * (1 - fraction) / fraction if fraction > 0 else float("nan")
        timing = f"{elapsed:5.1f}s" + (f", {left:.0f}s left" if 0 < fraction < 1 else "")
        line = f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {done}/{self.total}  {note}  {timing}"
        self.stream.write("\r" + line.ljust(self._last_length))
        self.stream.flush()
        self._last_length = len(line)

    def close(self) -> None:
        """Ends the bar's line."""
        if self.enabled and self._last_length:
            self.stream.write("\n")
            self.stream.flush()
