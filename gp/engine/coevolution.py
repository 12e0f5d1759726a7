"""Two populations coevolving, steady state (docs/model.md §9, Coevolution).

Raiders (side 0) and guards (side 1) take turns: one evaluation of side 0, one of side 1,
and so on, each side's ``(evaluations + 1 - side) // 2`` of them in all. Each side is a
:class:`gp.engine.population.State` bred, copied and replaced by the single-swarm loop's own
rules (:func:`gp.engine.steady_state.breed_allowed` and :func:`~gp.engine.steady_state.insert`,
one child at a time: ``breed_ahead = 1``), so coevolution adds only whom a child meets
(:mod:`gp.engine.opponents`) and the mean over those encounters. The encounters of one
evaluation fly at once on the workers; the sides' turns stay in a fixed order, so a run is
a function of its parameters and seed only.

A side's generation is every ``population`` of its evaluations; at each generation's end
(and at the side's last evaluation) its population's best is recorded as that
generation's champion: the hall of fame the other side meets, and the master tournament's
entrants.
"""

from __future__ import annotations

import dataclasses
import random
import traceback
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Protocol

from gp.engine import opponents, selection
from gp.engine.jobs import Job, Result
from gp.engine.opponents import Opponent
from gp.engine.population import Member, Row, State
from gp.engine.steady_state import breed_allowed, insert, start, unflown
from gp.engine.tree import Trees
from gp.errors import GPError
from gp.params import Params


@dataclass(frozen=True)
class Encounter:
    """One flight of a raider's tree and a guard's tree as one swarm of two roles."""

    trees: Trees  # (the raider's tree, the guard's tree): roles 0 and 1
    seed: int  # simulate --seed
    trials: int
    folder: str  # where its files go, under the run's directory
    number: int  # its files' number there (ind-NNNNNN)
    judged: int | None = None  # the side it is flown for (only its figure read); None: both


# a side's objectives (its evolution.csv's columns, its members' in the checkpoint): its
# team's crashes, C and D, and what it scored (strikes for the raiders, interceptions for
# the guards), each the mean over its encounters of the means over their trials
TEAM_OBJECTIVES = ("crashes", "center_dist", "target_dist", "scored")


@dataclass(frozen=True)
class Flight:
    """The teams' fitness in one encounter (the mean over its trials), or a failure. Only
    the judged side's figure is read (:attr:`Encounter.judged`): the other's is NaN, so an
    evaluation of one side never carries, nor fails on, the other's figure."""

    fitness: tuple[float, float]
    seconds: float = 0.0
    sim_seconds: float = 0.0
    failure: str = ""
    objectives: tuple[float, ...] = ()  # the judged team's TEAM_OBJECTIVES; () if none is

    @property
    def ok(self) -> bool:
        return not self.failure


class EncounterEvaluator(Protocol):
    threads: int | None  # encounters flown at once; None: one per worker of the run

    def fly(self, encounter: Encounter) -> Flight:
        """Never raises: a failure is a Flight with a message."""

    def close(self, now: bool = False) -> None:
        """Release what it holds (``now``: kill programs still at work)."""


@dataclass
class CoState:
    """Everything a coevolution run needs to go on: a checkpoint holds exactly this."""

    sides: list[State]  # the raiders', the guards'
    champions: list[list[Member]] = field(default_factory=lambda: [[], []])
    rng_state: tuple = ()
    elapsed: float = 0.0

    @property
    def inserted(self) -> int:
        return sum(s.inserted for s in self.sides)


def side_params(params: Params, side: int) -> Params:
    """The parameters one side's population runs by: its share of the evaluations, its
    own seed, one child at a time."""
    return params.replace(
        seed=opponents.side_seed(params.seed, side),
        evaluations=(params.evaluations + 1 - side) // 2,
        breed_ahead=1,
    )


def begin(params: Params, rng: random.Random) -> CoState:
    """Both initial populations, all pending evaluation (the raiders' drawn first)."""
    sides = [start(side_params(params, side), rng) for side in (0, 1)]
    return CoState(sides, rng_state=rng.getstate())


def next_side(params: Params, state: CoState) -> int | None:
    """The side whose evaluation comes next (they alternate); None when both are done."""
    done = [s.inserted >= side_params(params, k).evaluations for k, s in enumerate(state.sides)]
    if all(done):
        return None
    first = 0 if state.sides[0].inserted <= state.sides[1].inserted else 1
    return first if not done[first] else 1 - first


OnInsert = Callable[[int, Row, Result, CoState], None]


def run(
    params: Params,
    evaluator: EncounterEvaluator,
    rng: random.Random,
    state: CoState,
    on_insert: OnInsert = lambda side, row, result, state: None,
) -> CoState:
    """Go on from ``state`` until both sides have done their evaluations."""
    with ThreadPoolExecutor(evaluator.threads or params.worker_count) as executor:
        while (side := next_side(params, state)) is not None:
            row, result = step(params, evaluator, executor, rng, state, side)
            on_insert(side, row, result, state)
    return state


def step(
    params: Params,
    evaluator: EncounterEvaluator,
    executor: ThreadPoolExecutor,
    rng: random.Random,
    state: CoState,
    side: int,
) -> tuple[Row, Result]:
    """One evaluation of ``side``: breed, meet the opponents, insert; its row."""
    own, rules = state.sides[side], side_params(params, side)
    breed_allowed(rules, rng, own)
    job = own.pending.pop(0)
    if job.flies:
        met = met_by(params, state, side, job.evaluation)
        result = encounters(params, evaluator, executor, side, job, met)
    else:
        result = unflown(job, own)
    row = insert(rules, rng, own, job, result)
    state.rng_state = rng.getstate()
    if opponents.generation_end(own.inserted, params.population) or (
        own.inserted == rules.evaluations
    ):
        best = selection.best_first(own.population, rules)[0]
        state.champions[side].append(dataclasses.replace(own.population[best]))
    return row, result


def met_by(params: Params, state: CoState, side: int, evaluation: int) -> list[Opponent]:
    """The opponents of ``side``'s evaluation ``evaluation``, as the other side stands."""
    other = state.sides[1 - side]
    judged = other.inserted >= params.population
    if judged:
        others = [(m.trees, m.fitness, m.evaluation) for m in other.population]
    else:  # its initial population, part of it not flown yet
        members = [(m.trees, m.fitness, m.evaluation) for m in other.population]
        others = members + [(j.trees, float("inf"), j.evaluation) for j in other.pending]
    champions, size = state.champions[1 - side], params.hall_of_fame
    hall = [Opponent(m.trees, "hall", m.evaluation) for m in champions[-size:]] if size else []
    rng = opponents.opponent_rng(params.seed, side, evaluation)
    return opponents.choose(params.opponents, params.opponent_k, others, hall, rng, judged)


def encounters(
    params: Params,
    evaluator: EncounterEvaluator,
    executor: ThreadPoolExecutor,
    side: int,
    job: Job,
    met: list[Opponent],
) -> Result:
    """``job`` flown against each of ``met``: its fitness the mean of its team's figures;
    a failure if any encounter failed (the opponents' records are never touched)."""
    folder = f"{opponents.SIDES[side]}/encounters/e{job.evaluation:06d}"
    futures = []
    for slot, opponent in enumerate(met):
        pair = (job.trees[0], opponent.trees[0])
        trees = pair if side == 0 else pair[::-1]
        encounter = Encounter(trees, job.seed, params.trials, folder, slot, judged=side)
        futures.append(executor.submit(evaluator.fly, encounter))
    flights = [flight_of(future) for future in futures]
    seconds = sum(f.seconds for f in flights)
    sim_seconds = sum(f.sim_seconds for f in flights)
    for slot, (flight, opponent) in enumerate(zip(flights, met, strict=True)):
        if not flight.ok:
            why = f"encounter {slot} (against the {opponent.kind} {opponent.evaluation}): "
            return Result(params.worst_fitness, seconds, sim_seconds, why + flight.failure)
    mean = sum(f.fitness[side] for f in flights) / len(flights)
    given = all(len(f.objectives) == len(TEAM_OBJECTIVES) for f in flights)
    objectives = tuple(sum(values) / len(flights) for values in zip(*(f.objectives
                       for f in flights), strict=True)) if given else ()  # fmt: skip
    return Result(mean, seconds, sim_seconds, objectives=objectives)


def flight_of(future: Future) -> Flight:
    """The evaluator's flight; an exception it should not have raised is a failure."""
    try:
        return future.result()
    except GPError:
        raise  # the run cannot go on: not the individual's doing
    except Exception as exc:  # noqa: BLE001 - a run must survive a broken encounter
        trace = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        return Flight((0.0, 0.0), failure=f"the evaluator raised:\n{trace}")
