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
    progress = Progress(10, "trials", terminal, prefix="compare: ")
    progress.update(3)
    progress.update(4)  # within the redraw interval: not drawn
    progress.update(10)  # the end is always drawn
    progress.close()
    text = terminal.getvalue()
    assert text.startswith("\rcompare: 3/10 trials  ")
    assert "4/10" not in text and "\rcompare: 10/10 trials  " in text
    assert text.endswith("\033[K\n")


def test_nothing_drawn_means_nothing_to_end():
    terminal = Terminal()
    Progress(10, "runs", terminal).close()
    assert terminal.getvalue() == ""


@pytest.mark.parametrize(
    ("done", "seconds", "shown"),
    [(51, 60.0, "51/100 runs  0.83 runs/s  left 0:59"), (1, 60.0, "1/100 runs  ? runs/s  left ?")],
)
def test_rate_and_time_left_follow_the_work_done_since_the_first_unit(done, seconds, shown):
    # the first unit took 100 s (a compile, say): the rate is measured from it on
    progress = Progress(100, "runs", io.StringIO())
    assert progress.line(0, now=0.0).endswith("? runs/s  left ?")
    assert progress.line(1, now=100.0) == "1/100 runs  ? runs/s  left ?"
    assert progress.line(done, now=100.0 + seconds) == shown


class Clock:
    """A fake time.monotonic: ``now`` seconds, set by the test."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_units_that_arrive_together_make_no_rate_of_an_instant():
    # compare's two workers finish chunks 1 and 2 together after 10 s, 3 and 4 after 20 s;
    # the units arrive a microsecond apart: 1e6 trials/s is the rate of nothing
    clock, log = Clock(), io.StringIO()
    progress = Progress(40, "trials", log, prefix="compare: ", clock=clock)
    for when, done in ((10.0, 10), (10.000001, 20), (20.0, 30), (20.000001, 40)):
        clock.now = when
        progress.update(done)
    shown = log.getvalue().splitlines()
    assert shown[:2] == ["compare: 10/40 trials  ? trials/s  left ?",
                         "compare: 20/40 trials  ? trials/s  left ?"]  # fmt: skip
    assert shown[-1] == "compare: 40/40 trials  2.00 trials/s  left 0:00"  # 20 trials in 10 s


def test_a_rate_is_measured_over_at_least_a_second():
    clock = Clock()
    progress = Progress(1000, "evaluations", io.StringIO(), clock=clock)
    clock.now = 5.0
    assert progress.line(1) == "1/1000 evaluations  ? evaluations/s  left ?"
    clock.now = 5.5  # a unit half a second after the first: beside it, not yet a rate
    assert "? evaluations/s" in progress.line(6)
    clock.now = 6.0  # 0.5 s after the last unit beside the first
    assert "? evaluations/s" in progress.line(7)
    clock.now = 8.5  # 4 units in the 3 s since 5.5
    assert progress.line(10) == "10/1000 evaluations  1.33 evaluations/s  left 12:23"


def test_the_end_is_left_0_whatever_the_rate():
    progress = Progress(1, "runs", io.StringIO())
    assert progress.line(1, now=5.0) == "1/1 runs  ? runs/s  left 0:00"


@pytest.mark.parametrize(
    ("seconds", "shown"),
    [(0, "0:00"), (59.6, "1:00"), (3599, "59:59"), (3600, "1:00:00"), (float("inf"), "?")],
)
def test_durations(seconds, shown):
    assert duration(seconds) == shown
