"""The loop's data: a population's :class:`Member`, the whole :class:`State` of a run (a
checkpoint holds exactly this) and the :class:`Row` each insertion adds to evolution.csv.

Apart from the loop (:mod:`gp.engine.steady_state`), so that selection and islands, which
the loop calls, need not import it back.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from gp.engine.jobs import Job
from gp.engine.memory import ProgramRecord
from gp.engine.tree import Trees, program_id


@dataclass
class Member:
    trees: Trees  # one per role (gp.engine.tree.Trees)
    fitness: float
    evaluation: int
    seed: int
    # gp.engine.objectives.NAMES; () if the evaluator gave none
    objectives: tuple[float, ...] = ()
    program: str = ""  # gp.engine.tree.program_id of the trees, filled in when not given

    def __post_init__(self) -> None:
        if not self.program:
            self.program = program_id(self.trees)


@dataclass
class State:
    """Everything the loop needs to go on: a checkpoint holds exactly this."""

    population: list[Member]  # island k's members at k·population … (gp.engine.islands)
    pending: list[Job]  # bred, not yet inserted, in evaluation order
    next_evaluation: int  # the number of the next child to breed
    inserted: int = 0  # evaluations done and inserted
    best: Member | None = None  # best of run so far
    elapsed: float = 0.0  # wall seconds of earlier sessions of this run
    sim_seconds: float = 0.0
    eval_seconds: float = 0.0
    failures: int = 0
    rng_state: tuple = field(default=())
    # every program evaluated in the run, by gp.engine.tree.program_id (gp.engine.memory)
    programs: dict[str, ProgramRecord] = field(default_factory=dict)
    flights_saved: int = 0  # evaluations that took a fitness without flying


@dataclass(frozen=True)
class Row:
    """One line of evolution.csv: an evaluation as it was inserted."""

    evaluation: int
    fitness: float
    best_so_far: float
    population_mean: float
    depth: int
    size: int
    seed: int
    origin: str
    island: int
    objectives: tuple[float, ...]  # gp.engine.objectives.NAMES, or () if none were given
    program: str  # gp.engine.tree.program_id
    novel: bool  # the program's first evaluation in the run
    distinct: int  # distinct programs in the population after the insertion
    flew: bool  # flown for this evaluation (else its fitness was a copy's or the memory's)
    seconds: float
    sim_seconds: float
