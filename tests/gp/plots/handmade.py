"""evolution.csv's rows written by hand: a run's diversity spelled as a string of 0 and 1."""

import csv

from gp.plots.diversity import COLUMNS as DIVERSITY
from gp.run.rundir import columns


def rows(novel, distinct=None, flew=None, diversity=True):
    """One row per digit of ``novel`` ("1": novel, "0": not; spaces are for the eye), as
    csv.DictReader gives them; ``distinct`` and ``flew`` per row (default: ``100 + i``, and
    flown when novel); ``diversity=False``: a run older than those columns."""
    novel = novel.replace(" ", "")
    distinct = distinct or [100 + i for i in range(len(novel))]
    flew = (flew or novel).replace(" ", "")
    made = []
    for i, new in enumerate(novel):
        row = dict.fromkeys(header(diversity), "")
        row.update(evaluation=str(i), fitness=str(10.0 - i / 100), best_so_far="1.5",
                   population_mean=str(5.0 + i % 3), depth="4", size=str(9 + i % 5),
                   seed=str(1000 + i), origin="crossover", island="0", seconds="0.1",
                   sim_seconds="0.1")  # fmt: skip
        if diversity:
            row.update(program=f"{i:016x}", novel=new, distinct=str(distinct[i]), flew=flew[i])
        made.append(row)
    return made


def header(diversity=True):
    return [name for name in columns() if diversity or name not in DIVERSITY]


def write(path, made, diversity=True):
    with open(path, "w", newline="") as out:
        writer = csv.DictWriter(out, header(diversity))
        writer.writeheader()
        writer.writerows(made)
    return path
