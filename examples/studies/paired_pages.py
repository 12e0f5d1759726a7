"""The option studies' arms paired by seed, from the runs table each page already holds.

Run r of every arm has seed SEED + r, so the arms share seeds; the pages' generated tables
(run_study.py, before it paired them) test them as independent samples. Until the studies
are flown again, this reads each page's "Each run's best" table and writes, after the
generated part, the Wilcoxon signed-rank test by seed against the default arm (Holm over
the option arms), the paired A12 and the fewest seeds a result needs:

    .venv/bin/python examples/studies/paired_pages.py
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # run as a script

from gp.experiments.paired import paired_against  # noqa: E402
from primitives.atomic_write import write_atomically  # noqa: E402

PAGES = ("noise", "conditional", "bloat", "nsga2", "islands", "physics", "heterogeneous")
BEGIN, END = "<!-- begin paired: paired_pages.py -->", "<!-- end paired -->"
GENERATED_END = "<!-- end generated -->"


def runs_table(text: str) -> tuple[list[str], dict[str, dict[int, list[float]]]]:
    """The flights (validated columns) and, per arm, each run's validated figures."""
    lines = [line for line in text.splitlines() if line.startswith("| ")]
    header = next(line for line in lines if line.startswith("| arm | run |"))
    names = [c.strip() for c in header.strip("|").split("|")]
    columns = [i for i, name in enumerate(names) if name.startswith("validated, ")]
    arms: dict[str, dict[int, list[float]]] = {}
    for line in lines[lines.index(header) + 1 :]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) != len(names) or not cells[1].isdigit():
            continue  # the separator, or the next table
        figures = [float(cells[i].replace(",", "")) for i in columns]
        arms.setdefault(cells[0], {})[int(cells[1])] = figures
    return [names[i].removeprefix("validated, ") for i in columns], arms


def section(text: str) -> str:
    flights, arms = runs_table(text)
    default, *options = arms
    lines = [BEGIN, "", "## The arms paired by seed", "",
             "Read from the runs table above (run r of every arm has seed SEED + r): each "
             "option arm's validated fitness against the default arm's, seed by seed — the "
             "two-sided Wilcoxon signed-rank test, Holm over the option arms, the paired A12 "
             "(the share of seeds where the arm's figure is the higher: below 0.5 the arm is "
             "better) and \"detectable\", the fewest seeds of n that must favour one arm for "
             "any result to reach p < 0.05 after Holm (–: too few seeds for any). This "
             "replaces the unpaired tests above as the page's test; "
             "`examples/studies/paired_pages.py` writes it.", "",
             "| flight | arm | n | better in | median difference | paired A12 | Wilcoxon p | "
             "Holm p | detectable |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for k, flight in enumerate(flights):
        base = {run: figures[k] for run, figures in arms[default].items()}
        by_arm = {arm: {run: f[k] for run, f in arms[arm].items()} for arm in options}
        for p in paired_against(base, by_arm):
            cells = [flight, p.arm, str(p.pairs), str(p.better_in),
                     f"{p.median_difference:,.0f}", f"{p.a12:.2f}", _p(p.p), _p(p.p_holm),
                     str(p.detectable or "–")]  # fmt: skip
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join([*lines, "", END])


def _p(p: float | None) -> str:
    return "–" if p is None else f"{p:.3g}"


def main() -> None:
    for name in PAGES:
        path = ROOT / "docs" / "experiments" / f"{name}.md"
        text = path.read_text()
        if BEGIN in text:  # made before: replace it
            head, _, rest = text.partition(BEGIN)
            text = head.rstrip("\n") + "\n" + rest.partition(END)[2].lstrip("\n")
        head, _, tail = text.partition(GENERATED_END)
        write_atomically(path, f"{head}{GENERATED_END}\n\n{section(text)}\n{tail}")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
