"""fitness.png: drawn as the run goes, with pseudo-generation marks, the bloat panel and the
diversity panel."""

import pytest

from gp.plots.fitness import fitness_figure, plot_fitness, trailing_mean
from gp.run import runner as evolve_module
from gp.run.runner import execute, new_run
from tests.gp.fakes import CountingEvaluator, small_params
from tests.gp.plots.handmade import rows, write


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


def test_the_picture_is_a_png_of_all_three_panels(tmp_path):
    params = small_params()
    run_dir, state = new_run(tmp_path / "run", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    png = plot_fitness(run_dir.csv, params.population, "run")
    assert png[:4] == b"\x89PNG" and png == (run_dir.path / "fitness.png").read_bytes()
    assert _height(png) == 850  # a run writes the diversity columns: the third panel


def _height(png):
    return int.from_bytes(png[20:24], "big")  # of the IHDR chunk, the first


P = 4  # the population of the hand-made rows


@pytest.mark.parametrize(
    ("diversity", "height", "axes"),
    [(True, 850, 4), (False, 650, 2)],  # 4: the diversity panel has a second y axis
)
def test_a_run_older_than_the_diversity_columns_keeps_two_panels(tmp_path, diversity, height,
                                                                 axes):  # fmt: skip
    made = rows("1111 1100 0000 00", diversity=diversity)
    png = plot_fitness(write(tmp_path / "evolution.csv", made, diversity), P, "hand-made")
    assert png[:4] == b"\x89PNG" and _height(png) == height
    assert len(fitness_figure(made, P).axes) == axes


def _marks(figure):
    """The convergence line's evaluation, on each panel."""
    return [[line.get_xdata()[0] for line in panel.lines if line.get_color() == "tab:red"]
            for panel in figure.axes[:3]]  # fmt: skip


@pytest.mark.parametrize(
    ("novel", "marks"),
    [("1111 1100 0000 00", [[9], [9], [9]]), ("1111 1000 1000 1000", [[], [], []])],
)
def test_the_convergence_is_marked_on_every_panel_if_there_is_one(novel, marks):
    figure = fitness_figure(rows(novel), P)
    assert _marks(figure) == marks
    legend = [text.get_text() for text in figure.axes[2].get_legend().get_texts()]
    assert ("converged (evaluation 9)" in legend) == bool(marks[0])


def test_the_diversity_panel_draws_distinct_programs_and_the_novel_share():
    figure = fitness_figure(rows("0000 1100 00"), P)
    distinct, share = figure.axes[2].lines[0], figure.axes[3].lines[0]
    assert distinct.get_ydata().tolist() == list(range(100, 110))
    assert share.get_xdata().tolist() == list(range(4, 10))  # bred children only
    assert share.get_ydata().tolist() == [1.0, 1.0, 2 / 3, 2 / 4, 1 / 4, 0.0]


def test_the_bloat_curve_is_the_mean_of_the_last_population():
    assert trailing_mean([1.0, 3.0, 5.0, 7.0], 2).tolist() == [1.0, 2.0, 4.0, 6.0]
