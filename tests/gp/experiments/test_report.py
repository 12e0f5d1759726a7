"""The report's files against their own per-trial CSV, recomputed here independently."""

import csv
import dataclasses
import math
import statistics

import numpy as np
import pytest

from gp.experiments.compare import Comparison, Configuration, Contender, Trial
from gp.experiments.report import num, write_report

CONTROLLERS = (
    Contender("handcoded", "handcoded", "handcoded", max_speed=1.0),
    Contender("evolved", "/tmp/evolved.py", "evolved.sexpr"),
)
CONFIGURATIONS = (
    Configuration("baseline-20", "baseline", 20, 160.0, 4, 115.58),
    Configuration("map3-40", "map3", 40, 260.0, 6, 167.18),
)


def make_trials(comparison: Comparison, rng: np.random.Generator) -> list[Trial]:
    """Made-up trials; the evolved controller never crashes (a zero-variance sample)."""
    trials = []
    for cfg in comparison.configurations:
        for i, ctl in enumerate(comparison.controllers):
            for k in range(comparison.trials):
                trials.append(
                    Trial(
                        controller=ctl.label,
                        configuration=cfg.name,
                        trial=k,
                        seed=comparison.seed + k,
                        fitness=float(rng.gamma(4.0, 500.0 * (i + 1))),
                        targets_reached=int(rng.integers(0, cfg.vehicles * cfg.targets + 1)),
                        crashes=(
                            crashes := 0 if ctl.label == "evolved" else int(rng.integers(0, 5))
                        ),
                        target_dist=float(rng.uniform(1e3, 5e3)),
                        center_dist=float(rng.uniform(1e2, 9e2)),
                        crash_penalty=float(rng.uniform(0, 100)),
                        crashes_ground=crashes // 2,
                        crashes_obstacle=0,
                        crashes_vehicle=crashes - crashes // 2,
                        mean_crash_time=float(rng.uniform(0, 160)) if crashes else None,
                    )
                )
    return trials


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    comparison = Comparison(CONTROLLERS, CONFIGURATIONS, trials=12, seed=7)
    out = tmp_path_factory.mktemp("report")
    write_report(out, comparison, make_trials(comparison, np.random.default_rng(3)))
    return comparison, out


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def samples_from_trials_csv(out):
    cells = {}
    for row in read_csv(out / "trials.csv"):
        cell = cells.setdefault((row["controller"], row["configuration"]), {})
        for measure in ("fitness", "targets_reached", "crashes", "target_dist", "center_dist"):
            cell.setdefault(measure, []).append(float(row[measure]))
    return cells


def markdown_table(text, heading, after=None):
    """The rows (lists of cells) of the first table after ``heading`` (after ``after``)."""
    start = text.index(after) if after else 0
    lines = text[text.index(heading, start) :].splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[first + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


def test_every_file_is_written_and_no_temporary_is_left(written):
    comparison, out = written
    names = {"trials.csv", "summary.csv", "ttests.csv", "report.md"}
    names |= {f"{m}.png" for m in ("fitness", "targets_reached", "crashes")}
    names |= {"target_dist.png", "center_dist.png"}
    assert {p.name for p in out.iterdir()} == names
    assert len(read_csv(out / "trials.csv")) == 2 * 2 * comparison.trials


def test_summary_csv_matches_the_trials_recomputed(written):
    _, out = written
    cells = samples_from_trials_csv(out)
    for row in read_csv(out / "summary.csv"):
        values = cells[row["controller"], row["configuration"]][row["measure"]]
        assert float(row["mean"]) == pytest.approx(statistics.fmean(values), rel=1e-12)
        assert float(row["median"]) == pytest.approx(statistics.median(values), rel=1e-12)
        assert (float(row["min"]), float(row["max"])) == (min(values), max(values))
        assert float(row["variance"]) == pytest.approx(statistics.variance(values), abs=1e-9)
        assert float(row["std"]) == pytest.approx(statistics.stdev(values), abs=1e-9)


def test_report_appendix_f_numbers_match_the_trials(written):
    _, out = written
    cells = samples_from_trials_csv(out)
    text = (out / "report.md").read_text()
    rows = markdown_table(text, "### fitness", after="## Descriptive statistics")
    assert len(rows) == 4
    for config, controller, mean, median, low, high, variance, std in rows:
        values = cells[controller, config]["fitness"]
        expected = (statistics.fmean(values), statistics.median(values), min(values))
        expected += (max(values), statistics.variance(values), statistics.stdev(values))
        shown = (mean, median, low, high, variance, std)
        assert shown == tuple(f"{x:.2f}" for x in expected)


def test_report_table_11_normalises_the_mean_fitness(written):
    comparison, out = written
    cells = samples_from_trials_csv(out)
    rows = markdown_table((out / "report.md").read_text(), "## Normalised mean fitness")
    for label, *shown in rows:
        for cfg, cell in zip(comparison.configurations, shown, strict=True):
            scale = (20 / cfg.vehicles) * (115.58 / cfg.path_length) * (4 / cfg.targets)
            assert cell == f"{scale * statistics.fmean(cells[label, cfg.name]['fitness']):.2f}"


def test_report_table_12_gives_the_share_of_targets_available(written):
    comparison, out = written
    cells = samples_from_trials_csv(out)
    rows = markdown_table((out / "report.md").read_text(), "## Targets reached")
    for label, *shown in rows:
        for cfg, cell in zip(comparison.configurations, shown, strict=True):
            mean = statistics.fmean(cells[label, cfg.name]["targets_reached"])
            share = 100 * mean / (cfg.vehicles * cfg.targets)
            assert cell == f"{mean:.2f} ({share:.1f} %)"


def test_ttests_match_the_welch_formula_on_the_trials(written):
    _, out = written
    cells = samples_from_trials_csv(out)
    rows = read_csv(out / "ttests.csv")
    assert len(rows) == 2 * 5  # configurations × measures, one pair of controllers
    for row in rows:
        x = cells[row["controller_a"], row["configuration"]][row["measure"]]
        y = cells[row["controller_b"], row["configuration"]][row["measure"]]
        se2 = statistics.variance(x) / len(x) + statistics.variance(y) / len(y)
        if se2 == 0:
            continue
        t = (statistics.fmean(x) - statistics.fmean(y)) / math.sqrt(se2)
        assert float(row["t"]) == pytest.approx(t, rel=1e-9)
        assert row["significant"] == ("yes" if float(row["p"]) < 0.05 else "no")
        better = max if row["measure"] == "targets_reached" else min
        winner = better(
            (row["controller_a"], row["controller_b"]),
            key=lambda c: statistics.fmean(cells[c, row["configuration"]][row["measure"]]),
        )
        assert row["verdict"] == (
            f"{winner} better" if row["significant"] == "yes" else "not significant"
        )


def test_zero_variance_crashes_are_reported_without_nan_verdicts(written):
    _, out = written
    text = (out / "report.md").read_text()
    rows = markdown_table(text, "### crashes", after="## Significance")
    assert rows and all(
        row[8] in ("handcoded better", "evolved better", "not significant") for row in rows
    )
    descriptions = read_csv(out / "summary.csv")
    evolved = [
        r for r in descriptions if r["controller"] == "evolved" and r["measure"] == "crashes"
    ]
    assert all(float(r["std"]) == 0.0 for r in evolved)


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_the_same_trials_give_identical_files(written, tmp_path):
    comparison, out = written
    write_report(tmp_path, comparison, make_trials(comparison, np.random.default_rng(3)))
    for path in out.iterdir():
        assert (tmp_path / path.name).read_bytes() == path.read_bytes(), path.name


def test_charts_are_png_images(written):
    _, out = written
    assert (out / "fitness.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("value", "digits", "shown"),
    [(1234.5678, 2, "1234.57"), (None, 2, "—"), (math.nan, 2, "—"), (math.inf, 2, "∞")],
)
def test_num_formats_table_cells(value, digits, shown):
    assert num(value, digits) == shown


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_the_committed_example_report_is_its_trials_csv_summarised(tmp_path):
    from pathlib import Path

    from gp.experiments.configurations import load_configurations

    example = Path(__file__).parents[3] / "examples" / "thesis-comparison"
    integers = {"trial", "seed", "targets_reached", "crashes"}
    integers |= {"crashes_ground", "crashes_obstacle", "crashes_vehicle"}
    texts = {"controller", "configuration"}

    def value(key: str, text: str) -> object:
        if key in texts:
            return text
        if text == "":  # no crash, no mean crash time
            return None
        return (int if key in integers else float)(text)

    trials = [
        Trial(**{k: value(k, v) for k, v in r.items()}) for r in read_csv(example / "trials.csv")
    ]
    shipped = ("handcoded", "handcoded-unit")
    evolved = tuple(f"examples/thesis-comparison/{x}.sexpr" for x in ("test5", "test6"))
    # the hand-coded at the thesis's 1.0 and at the evolved controllers' 2.0 (issue 34)
    contenders = [(name, name, name, 1.0) for name in shipped]
    contenders += [(f"{name}-2.0", name, name, 2.0) for name in shipped]
    contenders += [
        (x, x, source, None) for x, source in zip(("test5", "test6"), evolved, strict=True)
    ]
    controllers = tuple(Contender(*contender) for contender in contenders)
    comparison = Comparison(controllers, load_configurations("thesis").configurations, 100, 0)
    write_report(tmp_path, comparison, trials)
    for name in ("trials.csv", "summary.csv", "ttests.csv", "report.md"):
        assert (tmp_path / name).read_text() == (example / name).read_text(), name


# issue 33: the report says which program of a run directory it flew
@pytest.mark.parametrize(
    ("from_run", "cell", "said"),
    [
        ("champion", "| run7 | `runs/run7` (champion) | default (2.0) |", True),
        ("best of run", "| run7 | `runs/run7/best.py` (best of run) | default (2.0) |", True),
        ("", "| run7 | `mod.py` | default (2.0) |", False),
    ],
)
def test_the_report_names_the_program_each_run_flew(tmp_path, from_run, cell, said):
    source = {"champion": "runs/run7", "best of run": "runs/run7/best.py", "": "mod.py"}
    run7 = Contender("run7", "/tmp/run7.py", source[from_run], from_run=from_run)
    comparison = Comparison((CONTROLLERS[0], run7), CONFIGURATIONS[:1], trials=3, seed=0)
    write_report(tmp_path, comparison, make_trials(comparison, np.random.default_rng(1)))
    report = (tmp_path / "report.md").read_text()
    assert cell in report
    assert "| handcoded | `handcoded` | 1.0 |" in report
    assert ("A run directory flies its champion (champion.py" in report) == said


GUARD = Configuration("guard-20", "guard", 20, 60.0, 1, 40.0, mission="guard")


def guard_trials(comparison: Comparison) -> list[Trial]:
    """A guard configuration's trials with teams, a baseline's without; controller b's
    raiders strike more on every trial (a paired difference, one way)."""
    rng = np.random.default_rng(5)
    trials = make_trials(comparison, rng)
    out = []
    for t in trials:
        if t.configuration != GUARD.name:
            out.append(t)
            continue
        strikes = t.trial % 3 + (4 if t.controller == "b" else 0)
        out.append(dataclasses.replace(
            t, raiders_fitness=float(rng.uniform(1e4, 4e4)), guards_fitness=float(
                rng.uniform(1e3, 4e4)), strikes=strikes, interceptions=10 - strikes,
        ))  # fmt: skip
    return out


@pytest.fixture(scope="module")
def guarded(tmp_path_factory):
    controllers = (Contender("a", "a.py", "a"), Contender("b", "b.py", "b"))
    comparison = Comparison(controllers, (GUARD, CONFIGURATIONS[0]), trials=12, seed=0)
    trials = guard_trials(comparison)
    out = tmp_path_factory.mktemp("guarded")
    write_report(out, comparison, trials)
    return out, trials


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_guard_configuration_reports_its_teams_and_no_other_does(guarded):
    out, trials = guarded
    tests = read_csv(out / "ttests.csv")
    for measure in ("raiders_fitness", "guards_fitness", "strikes", "interceptions"):
        assert {r["configuration"] for r in tests if r["measure"] == measure} == {"guard-20"}
        described = [r for r in read_csv(out / "summary.csv") if r["measure"] == measure]
        assert {(r["configuration"], r["controller"]) for r in described} == {
            ("guard-20", "a"),
            ("guard-20", "b"),
        }
    rows = read_csv(out / "trials.csv")
    by_config = {
        c: [r for r in rows if r["configuration"] == c] for c in ("guard-20", "baseline-20")
    }
    assert all(r["strikes"] == "" and r["raiders_fitness"] == "" for r in by_config["baseline-20"])
    written = [float(r["raiders_fitness"]) for r in by_config["guard-20"]]
    assert written == [t.raiders_fitness for t in trials if t.configuration == "guard-20"]


def test_the_teams_are_paired_by_trial_and_strikes_favour_no_controller(guarded):
    out, trials = guarded
    tests = {
        r["measure"]: r for r in read_csv(out / "ttests.csv") if r["configuration"] == "guard-20"
    }
    assert tests["strikes"]["paired_verdict"] == "b higher"  # b's raiders struck more on each
    assert tests["interceptions"]["paired_verdict"] == "a higher"
    assert tests["strikes"]["verdict"] == "b higher"
    assert float(tests["strikes"]["paired_a12"]) == 0.0
    a = [t.guards_fitness for t in trials if t.configuration == "guard-20" and t.controller == "a"]
    b = [t.guards_fitness for t in trials if t.configuration == "guard-20" and t.controller == "b"]
    assert float(tests["guards_fitness"]["paired_a12"]) == (
        sum(x > y for x, y in zip(a, b, strict=True)) / len(a)
    )


def test_the_report_tables_each_team_of_a_guard_configuration(guarded):
    out, trials = guarded
    report = (out / "report.md").read_text()
    rows = markdown_table(report, "## Teams (guard missions)")
    assert [r[:2] for r in rows] == [["guard-20", "a"], ["guard-20", "b"]]
    mine = [t for t in trials if t.configuration == "guard-20" and t.controller == "b"]
    assert rows[1][2:] == [num(statistics.fmean(getattr(t, m) for t in mine)) for m in (
        "raiders_fitness", "guards_fitness", "strikes", "interceptions")]  # fmt: skip
    assert "### strikes S" in report and "### raiders' fitness F_A" in report


def test_a_comparison_without_a_guard_map_has_no_teams(written):
    out = written[1]
    report = (out / "report.md").read_text()
    assert "## Teams" not in report and "strikes" not in (out / "trials.csv").read_text()
