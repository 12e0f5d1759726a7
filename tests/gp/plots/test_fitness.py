"""fitness.png: drawn as the run goes, with pseudo-generation marks and the bloat panel."""

import pytest

from gp.plots.fitness import plot_fitness, trailing_mean
from gp.run import runner as evolve_module
from gp.run.runner import execute, new_run
from tests.gp.fakes import CountingEvaluator, small_params


class Watching(CountingEvaluator):
    """Notes whether fitness.png existed when each evaluation started."""

    def __init__(self, png):
        super().__init__()
        self.png, self.seen = png, {}

    def evaluate(self, job):
        self.seen[job.evaluation] = self.png.exists()
        return super().evaluate(job)


def test_fitness_png_is_redrawn_while_the_run_goes(tmp_path, monkeypatch):
    monkeypatch.setattr(evolve_module, "PLOT_SECONDS", 0.0)
    monkeypatch.setattr(evolve_module, "PLOT_SHARE", float("inf"))
    drawn = []
    real = evolve_module._redraw
    monkeypatch.setattr(evolve_module, "_redraw", lambda *a: drawn.append(len(drawn) or real(*a)))
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    watching = Watching(run_dir.path / "fitness.png")
    execute(run_dir, params, state, watching, show_progress=False)
    assert not watching.seen[0] and watching.seen[40]  # before the end of the run
    assert len(drawn) == params.evaluations  # asked at every insertion when 0 s apart


class Clock:
    """time.monotonic for gp.run.runner (its main thread alone reads it, about once an
    insertion): 0.1 s pass between two readings, and a redraw takes 1 s."""

    def __init__(self):
        self.now = 0.0

    def monotonic(self):
        self.now += 0.1
        return self.now


@pytest.mark.parametrize(
    ("seconds", "share", "redraws"), [(0.0, 0.1, 1), (0.0, 0.5, 4), (5.0, 0.5, 1)]
)
def test_redraws_take_at_most_their_share_of_the_time(tmp_path, monkeypatch, seconds, share,
                                                      redraws):  # fmt: skip
    """80 insertions 0.1 s apart, redraws of 1 s: the first once ``seconds`` have passed,
    each next one once the wait since the last one's end is both ``seconds`` and
    1 s / ``share``."""
    clock = Clock()
    monkeypatch.setattr(evolve_module, "time", clock)
    monkeypatch.setattr(evolve_module, "PLOT_SECONDS", seconds)
    monkeypatch.setattr(evolve_module, "PLOT_SHARE", share)
    drawn = []

    def redraw(*args):
        drawn.append(clock.now)
        clock.now += 1.0

    monkeypatch.setattr(evolve_module, "_redraw", redraw)

    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    gaps = [b - a for a, b in zip(drawn, drawn[1:], strict=False)]
    assert drawn[0] >= seconds and all(gap >= 1.0 + max(seconds, 1.0 / share) for gap in gaps)
    assert len(drawn) == redraws


def test_the_picture_is_a_png_of_both_panels(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    png = plot_fitness(run_dir.csv, params.population, "run")
    assert png[:4] == b"\x89PNG" and png == (run_dir.path / "fitness.png").read_bytes()


def test_the_bloat_curve_is_the_mean_of_the_last_population():
    assert trailing_mean([1.0, 3.0, 5.0, 7.0], 2).tolist() == [1.0, 2.0, 4.0, 6.0]
