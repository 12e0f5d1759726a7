"""What a finished run's summary.json says, read by today's names whenever it was written."""

import pytest

from gp.run.finish import champion_line, summary_fields

CHAMPION = {"champion_fitness": 12.5, "champion_rank": 2, "champion_candidates": 10,
            "champion_size": 7, "champion_selection_trials": 20}  # fmt: skip
LINE = (
    "champion (program 2 of the run's 10 best, size 7, chosen on 20 fresh trials): mean 12.5 "
    "on the same 100 trials; champion.sexpr, champion.py"
)


@pytest.mark.parametrize(
    ("written", "line"),
    [
        (CHAMPION | {"champion_fitness_trials": 100}, LINE),
        # a run written before the field was renamed
        (CHAMPION | {"champion_trials": 100}, LINE),
        ({"champion_fitness": None, "champion_failure": "no program flew"}, None),
    ],
)
def test_the_champion_line_reads_summaries_old_and_new(written, line):
    assert champion_line(written) == line


@pytest.mark.parametrize(
    ("written", "read"),
    [
        ({"champion_trials": 100, "trials": 5}, {"champion_fitness_trials": 100, "trials": 5}),
        ({"champion_fitness_trials": 100}, {"champion_fitness_trials": 100}),
        ({"best_fitness": 3.0}, {"best_fitness": 3.0}),
    ],
)
def test_a_summary_is_read_by_todays_names_and_left_as_written(written, read):
    before = dict(written)
    assert summary_fields(written) == read
    assert written == before  # the caller's (the file's) object is not changed
