"""Progress of a long job on a stream (stderr): done/total, what the caller adds, the rate
(units per second of wall time) and the time left.

On a terminal one line is redrawn, at most five times a second; anywhere else (a log file,
CI) a line is written at every tenth of the job, so logs stay short, and once more at the
end if what it says changed (say, the last run of several finished after its last row):

>>> import io
>>> log = io.StringIO()
>>> progress = Progress(4, "trials", log, prefix="compare: ")
>>> for done in range(1, 5):
...     progress.update(done)
>>> len(log.getvalue().splitlines())
4
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TextIO

REDRAW_SECONDS = 0.2  # a terminal's line is redrawn at most this often
# Units done within this of the first were worked on beside it (parallel workers' results
# arrive together) and count with it; a rate is measured over at least this long.
MEASURABLE_SECONDS = 1.0


class Progress:
    """The progress of ``total`` units of work, ``done`` of them done before it started."""

    def __init__(
        self,
        total: int,
        unit: str,
        stream: TextIO,
        done: int = 0,
        prefix: str = "",
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.stream, self.tty = stream, stream.isatty()
        self.total, self.unit, self.prefix = total, unit, prefix
        self.first, self.clock = done, clock
        self.first_done: float | None = None  # when the first unit was done
        self.warm: tuple[int, float] | None = None  # units done, and when, the rate starts from
        self.last_draw = -math.inf
        self.last_tenth = self._tenth(done)
        self.last_written: tuple[int, str] | None = None
        self.drawn = False

    def update(self, done: int, detail: str = "") -> None:
        """Show that ``done`` units are done; ``detail`` (e.g. the best fitness) follows."""
        now = self.clock()
        if self.tty and (now - self.last_draw >= REDRAW_SECONDS or done >= self.total):
            self.stream.write("\r" + self.line(done, detail, now) + "\033[K")
            self.last_draw, self.drawn = now, True
        elif not self.tty and self._worth_a_line(done, detail):
            self.stream.write(self.line(done, detail, now) + "\n")
            self.last_tenth, self.last_written = self._tenth(done), (done, detail)
        self.stream.flush()

    def line(self, done: int, detail: str = "", now: float | None = None) -> str:
        """``30/100 trials  DETAIL  0.50 trials/s  left 2:20``."""
        now = self.clock() if now is None else now
        rate = self._rate(done, now)
        left = (self.total - done) / rate if rate > 0 else math.nan  # (NaN > 0 is False)
        left = 0.0 if done >= self.total else left
        shown = f"{self.prefix}{done}/{self.total} {self.unit}"
        shown += f"  {detail}" if detail else ""
        shown_rate = f"{rate:.2f}" if math.isfinite(rate) else "?"
        return shown + f"  {shown_rate} {self.unit}/s  left {duration(left)}"

    def _rate(self, done: int, now: float) -> float:
        """Units a second of wall time since the first was done, with those done beside it
        (the wait for the first, a compile or a start-up, would make the rest look slow);
        NaN until a unit is done after them, MEASURABLE_SECONDS or more on."""
        if done > self.first and self.first_done is None:
            self.first_done = now
        if self.first_done is not None and now - self.first_done < MEASURABLE_SECONDS:
            self.warm = (done, now)  # done beside the first: not a rate yet
        if self.warm is None or done == self.warm[0] or now - self.warm[1] < MEASURABLE_SECONDS:
            return math.nan
        return (done - self.warm[0]) / (now - self.warm[1])

    def close(self) -> None:
        """End a terminal's redrawn line."""
        if self.tty and self.drawn:
            self.stream.write("\n")
            self.stream.flush()

    def _worth_a_line(self, done: int, detail: str) -> bool:
        finished_anew = done >= self.total and self.last_written != (done, detail)
        return self._tenth(done) > self.last_tenth or finished_anew

    def _tenth(self, done: int) -> int:
        return done * 10 // max(self.total, 1)


def duration(seconds: float) -> str:
    """``M:SS`` or ``H:MM:SS``; ``?`` when unknown (no rate yet).

    >>> duration(75.4), duration(3 * 3600 + 5), duration(float("nan"))
    ('1:15', '3:00:05', '?')
    """
    if not math.isfinite(seconds):
        return "?"
    minutes, secs = divmod(int(seconds + 0.5), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"
