"""``gp arms A B [C …]``: gp multirun directories compared by their runs' champions on
fresh trials, paired by seed where they share seeds (gp.experiments.arms)."""

from __future__ import annotations

from pathlib import Path

import click

from gp.errors import GPError, reported_on_the_command_line
from gp.experiments.arms import arms_table, compare_arms, read_arm
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text
from primitives.streams import write_stdout

FIELDS = ("arm", "runs", "judged_by", "median", "mean", "best", "worst", "test", "pairs",
          "better_in", "median_difference", "a12", "p", "p_holm", "detectable")  # fmt: skip


@click.command("arms")
@click.argument(
    "folders", nargs=-1, required=True, type=click.Path(file_okay=False, path_type=Path)
)
@click.option("--label", "labels", multiple=True, help="Each arm's label, in order "
              "(default: the directory's name).")  # fmt: skip
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Also write the table as CSV here.")  # fmt: skip
def arms(folders: tuple[Path, ...], labels: tuple[str, ...], csv_path: Path | None) -> None:
    """Compare gp multirun directories (arms) by their runs' champions on fresh trials,
    each with the first: paired by seed (Wilcoxon signed-rank) where they share seeds,
    else Mann–Whitney U; Holm over the arms. Lower fitness is better.

    \b
    Example:  gp arms runs/default runs/tworst --label default --label tworst
    """
    with reported_on_the_command_line():
        if labels and len(labels) != len(folders):
            raise GPError(f"expected one --label per directory ({len(folders)}), got "
                          f"{len(labels)}")  # fmt: skip
        seen = [folder.resolve() for folder in folders]
        if len(set(seen)) < len(seen):
            raise GPError("expected each multirun directory once, got one twice: "
                          f"{' '.join(map(str, folders))}")  # fmt: skip
        names = labels or tuple(folder.resolve().name for folder in folders)
        if any("|" in name for name in names):
            raise GPError(f"labels: expected no '|' (a table's column mark), got {names}")
        rows = compare_arms([read_arm(f, n) for f, n in zip(folders, names, strict=True)])
        if csv_path is not None:
            rows_out = [{k: r.get(k, "") for k in FIELDS} for r in rows]
            write_atomically(csv_path, csv_text(FIELDS, rows_out))
        write_stdout(arms_table(rows))
