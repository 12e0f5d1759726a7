"""Progress lines: done/total, the caller's detail, rate and time left; short in logs."""

import io

import pytest

from primitives.progress import Progress, duration


class Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize(("total", "lines"), [(100, 10), (4, 4), (25, 10), (1, 1)])
def test_a_log_gets_a_line_per_tenth_of_the_job_and_one_at_the_end(total, lines):
    log = io.StringIO()
    progress = Progress(total, "evaluations", log)
    for done in range(1, total + 1):
        progress.update(done, "best 1.5  mean 2.25")
    progress.update(total, "best 1.5  mean 2.25")  # once more at the end: no new line
    progress.close()
    shown = log.getvalue().splitlines()
    assert len(shown) == lines
    assert shown[-1].startswith(f"{total}/{total} evaluations  best 1.5  mean 2.25  ")
    assert shown[-1].endswith("left 0:00")


def test_a_log_gets_the_end_again_when_its_detail_changed():
    log = io.StringIO()
    progress = Progress(10, "evaluations", log)
    progress.update(10, "1/2 runs finished")
    progress.update(10, "1/2 runs finished")
    progress.update(10, "2/2 runs finished")
    shown = log.getvalue().splitlines()
    assert [line.split("  ")[1] for line in shown] == ["1/2 runs finished", "2/2 runs finished"]


def test_a_resumed_job_counts_from_where_it_was():
    log = io.StringIO()
    progress = Progress(100, "evaluations", log, done=55)
    for done in range(56, 60):
        progress.update(done)
    assert log.getvalue() == ""  # no tenth passed since 55
    progress.update(60)
    assert log.getvalue().startswith("60/100 evaluations  ")


def test_a_terminal_gets_one_redrawn_line_ended_on_close():
    terminal = Terminal()
    progress = Progress(10, "chunks", terminal, prefix="compare: ")
    progress.update(3)
    progress.update(4)  # within the redraw interval: not drawn
    progress.update(10)  # the end is always drawn
    progress.close()
    text = terminal.getvalue()
    assert text.startswith("\rcompare: 3/10 chunks  ")
    assert "4/10" not in text and "\rcompare: 10/10 chunks  " in text
    assert text.endswith("\033[K\n")


def test_nothing_drawn_means_nothing_to_end():
    terminal = Terminal()
    Progress(10, "runs", terminal).close()
    assert terminal.getvalue() == ""


@pytest.mark.parametrize(
    ("done", "seconds", "shown"),
    [(51, 60.0, "51/100 runs  0.83/s  left 0:59"), (1, 60.0, "1/100 runs  ?/s  left ?")],
)
def test_rate_and_time_left_follow_the_work_done_since_the_first_unit(done, seconds, shown):
    # the first unit took 100 s (a compile, say): the rate is measured from it on
    progress = Progress(100, "runs", io.StringIO())
    assert progress.line(0, now=0.0).endswith("?/s  left ?")
    assert progress.line(1, now=100.0) == "1/100 runs  ?/s  left ?"
    assert progress.line(done, now=100.0 + seconds) == shown


def test_the_end_is_left_0_whatever_the_rate():
    progress = Progress(1, "runs", io.StringIO())
    assert progress.line(1, now=5.0) == "1/1 runs  ?/s  left 0:00"


@pytest.mark.parametrize(
    ("seconds", "shown"),
    [(0, "0:00"), (59.6, "1:00"), (3599, "59:59"), (3600, "1:00:00"), (float("inf"), "?")],
)
def test_durations(seconds, shown):
    assert duration(seconds) == shown
