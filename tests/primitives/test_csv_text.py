"""primitives.csv_text: every table of the project written alike, floats exactly."""

import csv
import io

import pytest

from primitives.csv_text import csv_line, csv_text


@pytest.mark.parametrize(
    ("value", "written"),
    [(0.1 + 0.2, "0.30000000000000004"), (None, ""), (True, "yes"), (False, "no"), (7, "7"),
     ("a,b", '"a,b"'), (1e-300, "1e-300"), (-0.0, "-0.0")],
)  # fmt: skip
def test_a_cell_is_written_so_that_it_reads_back_exactly(value, written):
    assert csv_text(["x", "y"], [{"x": value, "y": 1}]).splitlines()[1] == f"{written},1"
    assert csv_line([value, 1]) == f"{written},1\r\n"


def test_floats_round_trip_and_lines_append_to_a_table():
    values = [0.1 * k for k in range(1, 30)]
    text = csv_line(["v"]) + "".join(csv_line([v]) for v in values)
    assert [float(r["v"]) for r in csv.DictReader(io.StringIO(text))] == values


def test_a_row_without_one_of_the_fields_is_refused():
    with pytest.raises(KeyError):
        csv_text(["a", "b"], [{"a": 1}])
