"""The steady-state loop (docs/model.md §9): breed a child, evaluate it, insert it.

To keep ``workers`` busy and the run a function of its parameters and seed only, child i
(the evaluation ``population + i``) is bred from the population as it stands once children
``0 .. i - breed_ahead`` have been inserted, and results are inserted strictly in
evaluation order, whatever order the workers finish in. ``breed_ahead = 1`` is the
thesis's pure steady state. The initial population is evaluated all at once.

Parents and the member a child replaces are chosen by the run's ``selection``
(:mod:`gp.engine.selection`: the fitness tournament and uniform replacement, or steady-state
NSGA-II); with ``islands`` > 1 each child is bred on and joins one island in turn, and
migration follows every ``migration_interval`` insertions (:mod:`gp.engine.islands`).

Whether a child flies is decided when it is bred (docs/model.md §9): a copy of its parent
takes the parent's figures (``copy_fitness``, ECJ's way), and under ``program_memory`` a
program with ``memory_trials`` trials takes its mean; every other child flies. The run's
archive of programs (:mod:`gp.engine.memory`) is updated at each insertion.

All the loop's state is a :class:`State`; :mod:`gp.run.checkpoint` saves and restores it.
"""

from __future__ import annotations

import dataclasses
import random
import traceback
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

from gp.engine import islands, selection
from gp.engine.init import initial_population
from gp.engine.jobs import Evaluator, Inherited, Job, Result, evaluation_seed
from gp.engine.memory import ProgramRecord, add_flight
from gp.engine.operators import breed
from gp.engine.population import Member, Row, State
from gp.engine.tree import Trees, program_id, trees_depth, trees_size
from gp.errors import GPError
from gp.params import Params
from primitives import primitive_set


def start(params: Params, rng: random.Random) -> State:
    """The initial population, all pending evaluation."""
    pset = primitive_set(params.primitive_set)
    individuals = initial_population(
        pset, params.total_population, params.init_min_depth, params.init_max_depth, rng,
        params.init_redraws, params.max_size, params.trees,
    )  # fmt: skip
    jobs = [Job(i, trees, evaluation_seed(params.seed, i)) for i, trees in enumerate(individuals)]
    return State(population=[], pending=jobs, next_evaluation=len(jobs))


def run(
    params: Params,
    evaluator: Evaluator,
    rng: random.Random,
    state: State,
    on_insert: Callable[[Row, Result, State], None] = lambda row, result, state: None,
) -> State:
    """Go on from ``state`` until ``params.evaluations`` evaluations are inserted."""
    with ThreadPoolExecutor(evaluator.threads or params.worker_count) as executor:
        futures = {
            job.evaluation: executor.submit(evaluator.evaluate, job)
            for job in state.pending
            if job.flies
        }
        try:
            while state.inserted < params.evaluations:
                for job in breed_allowed(params, rng, state):
                    if job.flies:
                        futures[job.evaluation] = executor.submit(evaluator.evaluate, job)
                job = state.pending.pop(0)
                if job.flies:
                    result = _result(futures.pop(job.evaluation), params)
                else:
                    result = unflown(job, state)
                row = insert(params, rng, state, job, result)
                state.rng_state = rng.getstate()
                on_insert(row, result, state)
        finally:
            for future in futures.values():
                future.cancel()
    return state


def breed_allowed(params: Params, rng: random.Random, state: State) -> list[Job]:
    """Breed every child the breed-ahead rule allows now; add them to ``state.pending``."""
    if state.inserted < params.total_population:
        return []
    pset, rules = primitive_set(params.primitive_set), params.breeding
    sources: dict[int, _Source] = {}  # each island as it stands now
    jobs = []
    while (
        state.next_evaluation < params.evaluations
        and state.next_evaluation - state.inserted < params.breed_ahead
    ):
        number = state.next_evaluation
        island = islands.island_of(number, params)
        if island not in sources:
            sources[island] = _source(
                islands.members(state.population, island, params), params, rng
            )
        source = sources[island]
        for attempt in range(params.clone_retries + 1):  # ECJ's duplicate retries
            trees, origin, copied = breed(
                source.individuals, source.fitnesses, pset, rules, rng, source.choose
            )
            if attempt == params.clone_retries or program_id(trees) not in source.programs:
                break
        parent = source.members[copied] if copied is not None else None
        jobs.append(_job(params, state, number, trees, origin, parent))
        state.next_evaluation += 1
    state.pending.extend(jobs)
    return jobs


@dataclass(frozen=True)
class _Source:
    """What breeding on one island reads: its members, their trees, fitnesses and programs,
    and the parent chooser."""

    members: list[Member]
    individuals: list[Trees]
    fitnesses: list[float]
    programs: frozenset[str]
    choose: Callable[[], int] | None


def _source(members: list[Member], params: Params, rng: random.Random) -> _Source:
    individuals, fitnesses = [m.trees for m in members], [m.fitness for m in members]
    programs = frozenset(m.program for m in members) if params.clone_retries else frozenset()
    choose = selection.chooser(members, params, rng)
    return _Source(members, individuals, fitnesses, programs, choose)


def _job(
    params: Params, state: State, number: int, trees: Trees, origin: str, parent: Member | None
) -> Job:
    """Child ``number``'s job: it flies, takes its parent's figures (a copy, under
    ``copy_fitness``), or its program's mean (under ``program_memory``, at memory_trials)."""
    seed = evaluation_seed(params.seed, number)
    if params.program_memory:
        record = state.programs.get(program_id(trees))
        known = record.flights * params.trials if record else 0
        flies = not (params.memory_trials and known >= params.memory_trials)
        return Job(number, trees, seed, origin, flies)
    if params.copy_fitness and parent is not None:
        inherited = Inherited(parent.fitness, parent.seed, parent.objectives)
        return Job(number, trees, seed, origin, False, inherited)
    return Job(number, trees, seed, origin)


def unflown(job: Job, state: State) -> Result:
    """The figures of a child that does not fly: its parent's, or its program's mean."""
    if job.inherited is not None:
        return Result(job.inherited.fitness, objectives=job.inherited.objectives)
    record = state.programs[program_id(job.trees)]
    return Result(record.fitness, objectives=record.objectives)


def insert(params: Params, rng: random.Random, state: State, job: Job, result: Result) -> Row:
    """Put an evaluated individual into its island; the row that records it."""
    objectives = selection.member_objectives(params, job, result)
    program = program_id(job.trees)
    record = state.programs.get(program)
    novel = record is None
    if record is None:
        record = state.programs[program] = ProgramRecord(first_evaluation=-1)
    record.evaluations += 1
    fitness, seed = result.fitness, job.seed
    remembered = job.flies and result.ok
    if remembered:
        add_flight(record, job.evaluation, job.seed, result.fitness, objectives)
        if params.program_memory:
            fitness, objectives = record.fitness, record.objectives
    elif not job.flies:
        state.flights_saved += 1
        seed = job.inherited.seed if job.inherited else record.last_seed
    member = Member(job.trees, fitness, job.evaluation, seed, objectives, program)
    island = islands.island_of(job.evaluation, params)
    if len(state.population) < params.total_population:
        state.population.append(member)  # in evaluation order: island by island
    else:
        start = islands.offset(island, params)
        members = islands.members(state.population, island, params)
        index = selection.replaced(members, member, params, rng)
        if index is not None:
            state.population[start + index] = member
    if remembered and params.program_memory:
        _spread(state.population, program, fitness, objectives)
    if job.flies and (state.best is None or member.fitness < state.best.fitness):
        # a member that flew (its files are the best's), as it was inserted: a copy, so that
        # program memory's later means do not move the best of run (nor differ on resume)
        state.best = dataclasses.replace(member)
    state.inserted += 1
    state.failures += not result.ok
    state.sim_seconds += result.sim_seconds
    state.eval_seconds += result.seconds
    if islands.migration_due(state.inserted, params):
        islands.migrate(state.population, params, rng)
    mean = sum(m.fitness for m in state.population) / len(state.population)
    distinct = len({m.program for m in state.population})
    return Row(
        job.evaluation, member.fitness, state.best.fitness if state.best else fitness, mean,
        trees_depth(job.trees), trees_size(job.trees), seed, job.origin, island, objectives,
        program, novel, distinct, job.flies, result.seconds, result.sim_seconds,
    )  # fmt: skip


def _spread(population: list[Member], program: str, fitness: float, objectives: tuple) -> None:
    """Every member holding ``program`` takes its mean over all its trials."""
    for member in population:
        if member.program == program:
            member.fitness, member.objectives = fitness, objectives


def _result(future: Future, params: Params) -> Result:
    """The evaluator's result; an exception it should not have raised counts as a failure."""
    try:
        return future.result()
    except GPError:
        raise  # the run cannot go on (say, its cluster went away): not the individual's doing
    except Exception as exc:  # noqa: BLE001 - a run must survive a broken evaluation
        trace = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        return Result(params.worst_fitness, failure=f"the evaluator raised:\n{trace}")
