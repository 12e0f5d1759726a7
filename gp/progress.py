"""Progress on the terminal (stderr): evaluations done, best and mean fitness, time left.

On a terminal one line is redrawn a few times a second; otherwise (a log file, CI) a line is
written at every tenth of the run, so logs stay short.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty()
        self.total, self.first = total, done
        self.started = time.monotonic()
        self.last_draw = 0.0
        self.last_tenth = done * 10 // max(total, 1)

    def update(self, done: int, best: float, mean: float) -> None:
        now = time.monotonic()
        tenth = done * 10 // max(self.total, 1)
        if self.tty and (now - self.last_draw > 0.2 or done == self.total):
            self.stream.write("\r" + self.line(done, best, mean, now) + "\033[K")
            self.last_draw = now
        elif not self.tty and (tenth > self.last_tenth or done == self.total):
            self.stream.write(self.line(done, best, mean, now) + "\n")
            self.last_tenth = tenth
        self.stream.flush()

    def line(self, done: int, best: float, mean: float, now: float) -> str:
        rate = (done - self.first) / max(now - self.started, 1e-9)
        left = (self.total - done) / rate if rate > 0 else float("nan")
        return (
            f"{done}/{self.total} evaluations  best {best:.6g}  mean {mean:.6g}  "
            f"{rate:.2f}/s  left {_duration(left)}"
        )

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _duration(seconds: float) -> str:
    if seconds != seconds:  # NaN: no rate yet
        return "?"
    minutes, secs = divmod(int(seconds + 0.5), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"
