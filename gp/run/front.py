"""The end of an NSGA-II run: the non-dominated front of its final population.

Over every island's final members together (a member that migrated counts once):

- ``front.csv``: one row per member of the front, best fitness first — its evaluation,
  island (of its evaluation), objectives (:data:`gp.engine.objectives.NAMES`), fitness, size,
  depth and s-expression;
- ``front/ind-NNNNNN.sexpr``: each one's tree, ready for ``convert`` (its module is
  ``individuals/ind-NNNNNN.py``);
- ``front.png``: every pair of objectives, the population in grey, the front highlighted
  and the best fitness marked (:mod:`gp.plots.front`).
"""

from __future__ import annotations

from gp.engine.islands import island_of
from gp.engine.nsga2 import non_dominated
from gp.engine.objectives import NAMES, weights_of
from gp.engine.population import Member, State
from gp.engine.tree import text_of, trees_depth, trees_size
from gp.errors import naming_the_file
from gp.evaluation.individual import individual_files
from gp.params import Params
from gp.run.rundir import RunDir
from primitives.atomic_write import write_atomically
from primitives.csv_text import csv_text
from primitives.individual import individual_text


def front_fields(objectives: tuple[str, ...] = NAMES) -> tuple[str, ...]:
    """front.csv's columns for a run of these objectives (Params.objective_names)."""
    return ("evaluation", "island", *objectives, "fitness", "size", "depth", "sexpr")


FIELDS = front_fields()  # a run's of the default objectives


def final_members(state: State) -> list[Member]:
    """The final population, each evaluation once (a migrant lives on two islands)."""
    seen: dict[int, Member] = {}
    for member in state.population:
        seen.setdefault(member.evaluation, member)
    return list(seen.values())


def front_of(members: list[Member], objectives: tuple[str, ...] = NAMES) -> list[Member]:
    """The non-dominated members, best fitness first (then evaluation)."""
    weights = weights_of(objectives)
    chosen = [members[i] for i in non_dominated([m.objectives for m in members], weights)]
    return sorted(chosen, key=lambda m: (m.fitness, m.evaluation))


def write_front(run_dir: RunDir, state: State, params: Params) -> int:
    """front.csv, front/ and front.png; the number of members of the front."""
    members = final_members(state)
    front = front_of(members, params.objective_names)
    folder = run_dir.path / "front"
    with naming_the_file():
        folder.mkdir(exist_ok=True)
        names = {individual_files(folder, m.evaluation)[0].name for m in front}
        for stale in folder.glob("ind-*.sexpr"):  # from the end of a run since extended
            if stale.name not in names:
                stale.unlink()
        for member in front:
            write_atomically(individual_files(folder, member.evaluation)[0], _sexpr(member))
        rows = [_row(m, params) for m in front]
        fields = front_fields(params.objective_names)
        write_atomically(run_dir.path / "front.csv", csv_text(fields, rows))
        from gp.plots.front import plot_front  # matplotlib: only when drawing

        population, failed = len(state.population), params.worst_fitness
        png = plot_front(
            members, front, run_dir.path, failed, population, params.islands,
            params.objective_names,
        )  # fmt: skip
        write_atomically(run_dir.path / "front.png", png)
    return len(front)


def _sexpr(member: Member) -> str:
    return individual_text(member.trees)


def _row(member: Member, params: Params) -> dict:
    row: dict[str, object] = {"evaluation": member.evaluation}
    row["island"] = island_of(member.evaluation, params)
    row |= dict(zip(params.objective_names, member.objectives, strict=True))
    return row | {
        "fitness": member.fitness,
        "size": trees_size(member.trees),
        "depth": trees_depth(member.trees),
        "sexpr": text_of(member.trees),
    }
