"""The output directory of a comparison: CSV tables, a Markdown report and the charts.

``trials.csv`` has one row per trial, ``summary.csv`` the descriptive statistics,
``ttests.csv`` the Welch tests and ``report.md`` all of it as the thesis's tables (Tables 11
and 12, Appendix F). Every file is written atomically (a temporary file, then a rename),
and nothing in them depends on timing, so the same seed gives identical files.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict
from pathlib import Path

from gp.experiments.compare import TRIAL_FIELDS, Comparison, Contender, Trial
from gp.experiments.stats import (
    DESCRIPTION_FIELDS,
    LATER_MEASURES,
    TEAM_MEASURES,
    TTEST_FIELDS,
    description_rows,
    measures_in,
    measures_of,
    ttest_rows,
)
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text

STATISTICS = ("mean", "median", "min", "max", "variance", "std")


def write_report(out: Path, comparison: Comparison, trials: list[Trial]) -> None:
    """Every table, the report and the charts of ``trials`` into the directory ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    descriptions, tests = description_rows(comparison, trials), ttest_rows(comparison, trials)
    # trials recorded before issue 21 lack its measures; only a guard map's have teams
    measured = {m for g in comparison.configurations for m in measures_of(
        t for t in trials if t.configuration == g.name)}  # fmt: skip
    names = [f for f in TRIAL_FIELDS if f not in LATER_MEASURES or f in measured]
    rows = ({k: v for k, v in asdict(t).items() if k in names} for t in trials)
    write_atomically(out / "trials.csv", csv_text(tuple(names), rows))
    write_atomically(out / "summary.csv", csv_text(DESCRIPTION_FIELDS, descriptions))
    write_atomically(out / "ttests.csv", csv_text(TTEST_FIELDS, tests))
    write_atomically(out / "report.md", markdown(comparison, descriptions, tests, trials))
    from gp.experiments import charts  # matplotlib is slow to import: only to draw

    for measure, png in charts.bar_charts(comparison, descriptions).items():
        write_atomically(out / f"{measure}.png", png)


def num(value: float | None, digits: int = 2) -> str:
    """A table cell: fixed digits, a dash for a missing value, ±∞ spelled out."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if math.isinf(value):
        return "∞" if value > 0 else "−∞"
    return f"{value:.{digits}f}"


def _p_value(p: float) -> str:
    return "< 0.0001" if p < 0.0001 else num(p, 4)


def _table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows] + [""]


def markdown(
    comparison: Comparison, descriptions: list[dict], tests: list[dict], trials: list[Trial]
) -> str:
    """The report: setup, Tables 11 and 12, the t-tests and Appendix F's statistics."""
    sections = [
        _setup(comparison),
        _table_11(comparison, descriptions),
        _table_12(comparison, descriptions),
    ]
    sections += [_crash_causes(comparison, trials), _teams(comparison, descriptions)]
    sections += [_ttests(tests), _appendix_f(descriptions)]
    return "\n".join(line for section in sections for line in section)


def _setup(c: Comparison) -> list[str]:
    lines = ["# Controller comparison", ""]
    lines += [
        f"{c.trials} trials per controller and configuration. Trial k of every configuration "
        f"starts from simulate's seed {c.seed} + k, the same starts for every controller "
        "(common random numbers). Variances and standard deviations are sample statistics "
        "(divided by n − 1), as in the thesis's Appendix F. Fitness, distances and crashes: "
        "lower is better; targets reached: higher is better.",
        "",
        "## Controllers",
        "",
    ]
    speed = {
        ctl.label: num(ctl.max_speed, 1) if ctl.max_speed else "default (2.0)"
        for ctl in c.controllers
    }
    roles = any(ctl.roles for ctl in c.controllers)  # a column only where one has roles
    lines += _table(
        ("controller", "source", "max speed") + (("roles",) if roles else ()),
        (
            (ctl.label, _source(ctl), speed[ctl.label])
            + (("/".join(map(str, ctl.roles)) or "—",) if roles else ())
            for ctl in c.controllers
        ),
    )
    if any(ctl.from_run for ctl in c.controllers):
        lines += [RUN_PROGRAMS_NOTE, ""]
    lines += ["## Configurations", ""]
    header = ("configuration", "map", "vehicles n", "time T", "targets \\|G\\|", "path length L")
    settings = any(g.settings for g in c.configurations)
    return lines + _table(
        header + (("simulator settings",) if settings else ()),
        (
            (g.name, g.map, str(g.vehicles), num(g.time, 0), str(g.targets), num(g.path_length))
            + ((", ".join(g.settings) or "—",) if settings else ())
            for g in c.configurations
        ),
    )


RUN_PROGRAMS_NOTE = (
    "A run directory flies its champion (champion.py: the best of the run's best programs on "
    "fresh trials) when it has one, else its best of run (best.py); RUN/best.py names the "
    "best of run."
)


def _source(ctl: Contender) -> str:
    """Where a controller came from; for a run's program, which one it is."""
    return f"`{ctl.source}`" + (f" ({ctl.from_run})" if ctl.from_run else "")


def _cells(descriptions: list[dict], measure: str) -> dict[tuple[str, str], dict]:
    return {
        (r["controller"], r["configuration"]): r for r in descriptions if r["measure"] == measure
    }


def _by_configuration(
    c: Comparison, descriptions: list[dict], measure: str, cell: Callable[[dict], str]
) -> list[str]:
    rows = _cells(descriptions, measure)
    header = ("controller", *(g.name for g in c.configurations))
    return _table(
        header,
        (
            (ctl.label, *(cell(rows[ctl.label, g.name]) for g in c.configurations))
            for ctl in c.controllers
        ),
    )


def _table_11(c: Comparison, descriptions: list[dict]) -> list[str]:
    lines = ["## Normalised mean fitness (the thesis's Table 11)", ""]
    lines += [
        "Mean fitness × (20 / n) · (115.58 / L) · (4 / |G|) (docs/model.md §7); lower is better.",
        "",
    ]
    return lines + _by_configuration(
        c, descriptions, "fitness", lambda r: num(r["normalised_mean"])
    )


def _table_12(c: Comparison, descriptions: list[dict]) -> list[str]:
    lines = ["## Targets reached (the thesis's Table 12)", ""]
    lines += ["Mean (vehicle, target) pairs reached per trial, and their share of the n · |G|"]
    lines += ["available.", ""]

    def cell(row: dict) -> str:
        share = row["share_of_available"]  # None on a map without targets (recon)
        return f"{num(row['mean'])} ({num(None if share is None else 100 * share, 1)} %)"

    return lines + _by_configuration(c, descriptions, "targets_reached", cell)


def _crash_causes(c: Comparison, trials: list[Trial]) -> list[str]:
    lines = ["## Crashes by cause", ""]
    lines += ["Mean crashes per trial on the ground, an obstacle and another vehicle, and the"]
    lines += ["mean crash time over the trials with a crash (docs/model.md §6).", ""]
    rows = []
    for g in c.configurations:
        for ctl in c.controllers:
            cell = [t for t in trials if t.configuration == g.name and t.controller == ctl.label]
            times = [t.mean_crash_time for t in cell if t.mean_crash_time is not None]
            causes = [
                sum(getattr(t, f"crashes_{cause}") for t in cell) / len(cell)
                for cause in ("ground", "obstacle", "vehicle")
            ]
            when = num(sum(times) / len(times), 1) if times else "–"
            rows.append((g.name, ctl.label, *(num(x) for x in causes), when))
    header = ("configuration", "controller", "ground", "obstacle", "vehicle", "mean crash time")
    return lines + _table(header, rows)


def _teams(c: Comparison, descriptions: list[dict]) -> list[str]:
    """A guard configuration's teams: each one's mean fitness, the strikes and the
    interceptions per trial (nothing without a guard configuration)."""
    cells = {(r["controller"], r["configuration"], r["measure"]): r["mean"] for r in descriptions}
    guarded = [g for g in c.configurations if (c.controllers[0].label, g.name, "strikes") in cells]
    if not guarded:
        return []
    lines = ["## Teams (guard missions)", ""]
    lines += [
        "Mean per trial of each team's fitness (F_A the raiders', F_B the guards', docs/model.md "
        "§7: lower is better for each team), the strikes S and the interceptions I. A row "
        "judging one team against an opponent (gp compare --opponent) flies that team beside "
        "the opponent's other team.",
        "",
    ]
    rows = [
        (g.name, ctl.label, *(num(cells[ctl.label, g.name, m]) for m in TEAM_MEASURES))
        for g in guarded
        for ctl in c.controllers
    ]
    header: tuple[str, ...] = ("configuration", "controller", "raiders F_A", "guards F_B")
    header += ("strikes S", "interceptions I")
    return lines + _table(header, rows)


def _ttests(tests: list[dict]) -> list[str]:
    lines = ["## Significance of the differences (Welch / Smith–Satterthwaite t-test)", ""]
    lines += [
        "Two-sided, at 95 % (p < 0.05); degrees of freedom by Welch–Satterthwaite; the verdict "
        "is the thesis's, on the Welch p. Beside it: the Mann–Whitney U test (no normality "
        "assumed), both p-values Holm-corrected across the pairs of a configuration (p Holm), "
        "and the Vargha–Delaney effect size A12 = P(A > B) + P(A = B) / 2 (0.5: none). These "
        "treat the controllers' trials as independent; yet every controller flies the same "
        "trials (trial k from the same seed), so the test that fits the design is the paired "
        "one: the Wilcoxon signed-rank test of the trial-by-trial differences (W p Holm), "
        "its verdict (paired verdict, by the side of the larger rank sum), and the paired A12 "
        "(the share of trials where A's value is the higher, ties half).",
        "",
    ]
    header: tuple[str, ...] = ("configuration", "A", "B", "mean A", "mean B", "t", "df", "p")
    header += ("verdict", "p Holm", "U p", "U p Holm", "A12", "W p Holm", "paired A12")
    header += ("paired verdict",)
    for measure, title in measures_in(tests).items():
        rows = [r for r in tests if r["measure"] == measure]
        lines += [f"### {title}", ""]
        lines += _table(
            header,
            (
                (r["configuration"], r["controller_a"], r["controller_b"], num(r["mean_a"]))
                + (num(r["mean_b"]), num(r["t"], 3), num(r["df"], 1), _p_value(r["p"]))
                + (r["verdict"], _p_value(r["p_holm"]), _p_value(r["mw_p"]))
                + (_p_value(r["mw_p_holm"]), f"{num(r['a12'])} ({r['a12_magnitude']})")
                + (_p_value(r["wx_p_holm"]), num(r["paired_a12"]), r["paired_verdict"])
                for r in rows
            ),
        )
    return lines


def _appendix_f(descriptions: list[dict]) -> list[str]:
    lines = ["## Descriptive statistics (the thesis's Appendix F)", ""]
    for measure, title in measures_in(descriptions).items():
        rows = [r for r in descriptions if r["measure"] == measure]
        lines += [f"### {title}", ""]
        lines += _table(
            ("configuration", "controller", *STATISTICS),
            ((r["configuration"], r["controller"], *(num(r[s]) for s in STATISTICS)) for r in rows),
        )
    return lines
