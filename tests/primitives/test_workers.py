"""Worker counts: the number given, or one per core, never fewer than one."""

import pytest

from primitives import workers
from primitives.workers import worker_count


@pytest.mark.parametrize(
    ("given", "cores", "expected"),
    [(3, 8, 3), (1, 8, 1), (None, 8, 8), (0, 8, 8), (None, None, 1), (0, None, 1), (5, None, 5)],
)
def test_the_number_given_or_one_per_core(monkeypatch, given, cores, expected):
    monkeypatch.setattr(workers.os, "cpu_count", lambda: cores)
    assert worker_count(given) == expected


def test_a_negative_count_is_refused():
    with pytest.raises(ValueError, match="expected 0 .* or more, got -1"):
        worker_count(-1)
