"""Progress lines: done/total, best, mean, time left; short in logs."""

import io

from gp.progress import Progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_a_line_per_tenth_of_the_run():
    log = io.StringIO()
    progress = Progress(100, stream=log)
    for done in range(1, 101):
        progress.update(done, best=1.5, mean=2.25)
    lines = log.getvalue().splitlines()
    assert len(lines) == 10
    assert lines[-1].startswith("100/100 evaluations  best 1.5  mean 2.25")
    assert "left 0:00" in lines[-1]


def test_a_terminal_gets_one_redrawn_line():
    terminal = Terminal()
    progress = Progress(10, stream=terminal)
    progress.update(10, best=3.0, mean=4.0)
    progress.close()
    assert terminal.getvalue().startswith("\r10/10 evaluations  best 3  mean 4")
    assert terminal.getvalue().endswith("\n")


def test_time_left_follows_the_rate():
    progress = Progress(100, done=0, stream=io.StringIO())
    line = progress.line(50, 1.0, 2.0, now=progress.started + 60.0)
    assert "left 1:00" in line
