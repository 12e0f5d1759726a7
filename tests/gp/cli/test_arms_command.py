import csv

import pytest
from click.testing import CliRunner

from gp.cli import main
from tests.gp.experiments.test_arms import SEEDS, multirun


def gp(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def test_the_table_compares_each_arm_with_the_first_and_the_csv_holds_it(tmp_path):
    a = multirun(tmp_path / "default", {s: 100.0 + s for s in SEEDS})
    b = multirun(tmp_path / "tworst", {s: 90.0 + s for s in SEEDS})
    result = gp("arms", a, b, "--label", "thesis", "--label", "tw", "--csv", tmp_path / "t.csv")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].startswith("| arm | runs | judged by | median |")
    assert lines[2].startswith("| thesis | 10 | champion |") and "reference" in lines[2]
    assert (
        lines[3].startswith("| tw | 10 | champion |")
        and "Wilcoxon signed-rank | 10 | 10 |" in lines[3]
    )
    with open(tmp_path / "t.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["arm"] for r in rows] == ["thesis", "tw"] and rows[1]["better_in"] == "10"


def test_bad_requests_are_one_line_and_exit_1(tmp_path):
    a = multirun(tmp_path / "a", {4357: 1.0})
    for args, message in [
        ((a, a, "--label", "x"), "expected one --label per directory (2), got 1"),
        ((a, tmp_path / "nothing"), "expected a gp multirun directory"),
        ((a,), "at least two multirun directories to compare, got 1"),
        ((a, tmp_path / "a" / ".." / "a"), "expected each multirun directory once, got one twice"),
        (
            (a, multirun(tmp_path / "b", {4357: 2.0}), "--label", "x|y", "--label", "z"),
            "labels: expected no '|'",
        ),
    ]:
        result = gp("arms", *args)
        assert result.exit_code == 1 and message in result.output, result.output
        assert "Traceback" not in result.output


TOO_FEW = "an arm of fewer than 6 pairs with the first is not tested (no result could be "
UNPAIRED = "an arm that shares no seed with the first is tested only with 2 runs or more in each"


@pytest.mark.parametrize(
    ("arms", "note"),
    [
        ([SEEDS, SEEDS], None),  # every arm tested: nothing to say
        ([range(2), range(2)], f"p, Holm p and detectable –: {TOO_FEW}significant at 5 %)"),
        ([range(2), [100]], f"p, Holm p and detectable –: {UNPAIRED}"),
        ([range(2), range(2), [100]],
         f"p, Holm p and detectable –: {TOO_FEW}significant at 5 %); {UNPAIRED}"),
    ],
)  # fmt: skip
def test_an_arm_not_tested_is_told_why_in_one_line(tmp_path, arms, note):
    folders = [multirun(tmp_path / f"arm{i}", {s: float(s + i) for s in seeds})
               for i, seeds in enumerate(arms)]  # fmt: skip
    result = gp("arms", *folders)
    assert result.exit_code == 0, result.output
    after = result.output.split("\n\n")[1:]  # what follows the table
    assert after == ([f"{note}\n"] if note else [])
