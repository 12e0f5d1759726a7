"""Flying an encounter through the real programs: a raider's tree and a guard's tree as one
individual of two trees, ``convert`` to one module of two roles, ``simulate`` on the guard
map; the judged team's fitness read from the report's ``teams`` (docs/model.md §7).

The sequence is the single-swarm run's own (:func:`gp.evaluation.individual.evaluate_in`),
in the encounter's folder; only the reading of the teams' figures is added
(:func:`fly_in`). A local run calls it in the run's directory (:class:`FileEncounters`), a
cluster's worker in a folder of its own (:mod:`gp.cluster.worker`): one copy of the code.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from gp.engine.coevolution import TEAM_OBJECTIVES, Encounter, Flight
from gp.engine.jobs import Job
from gp.evaluation.individual import Call, FileEvaluator, evaluate_in, individual_files
from gp.params import Params

TEAMS = (0, 1)  # raiders, guards: the guard mission's roles


class AtTrials:
    """A run's parameters at an encounter's trials (the master tournament flies its own),
    each made once."""

    def __init__(self, params: Params) -> None:
        self._by_trials: dict[int, Params] = {params.trials: params}
        self.params = params

    def __call__(self, trials: int) -> Params:
        if trials not in self._by_trials:
            self._by_trials[trials] = self.params.replace(trials=trials)
        return self._by_trials[trials]


class FileEncounters:
    """The :class:`gp.engine.coevolution.EncounterEvaluator` of a local run: the run's
    convert and simulate servers, files under the run's directory."""

    def __init__(
        self, directory: Path, params: Params, programs: tuple[str, str] = ("convert", "simulate")
    ) -> None:
        self.directory = directory.absolute()
        self.params = params
        self.programs = FileEvaluator(self.directory, params, programs)
        self.threads: int | None = self.programs.threads
        self._params = AtTrials(params)

    def fly(self, encounter: Encounter) -> Flight:
        folder = self.directory / encounter.folder
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            return Flight((0.0, 0.0), failure=f"cannot make {folder}: {exc.strerror}")
        params = self._params(encounter.trials)
        return fly_in(folder, encounter, params, self.programs.convert.run,
                      self.programs.simulate.run)  # fmt: skip

    def close(self, now: bool = False) -> None:
        self.programs.close(now)


def fly_in(
    folder: Path, encounter: Encounter, params: Params, convert: Call, simulate: Call
) -> Flight:
    """An encounter in ``folder`` (which exists), ``params`` at its trials: the trees
    written, converted, simulated, the judged team's figure read. Never raises."""
    job = Job(encounter.number, encounter.trees, encounter.seed)
    result = evaluate_in(folder, job, params, convert, simulate)
    if not result.ok:
        return Flight((0.0, 0.0), result.seconds, result.sim_seconds, result.failure)
    report = individual_files(folder, encounter.number)[2]
    try:
        read = json.loads(report.read_text())
        teams = team_fitness(read, encounter.judged)
        objectives = () if encounter.judged is None else team_objectives(read, encounter.judged)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as exc:
        failure = f"simulate wrote no teams' fitness in {report.name}: {exc}"
        return Flight((0.0, 0.0), result.seconds, result.sim_seconds, failure)
    return Flight(teams, result.seconds, result.sim_seconds, objectives=objectives)


def team_fitness(report: dict, judged: int | None = None) -> tuple[float, float]:
    """The raiders' and the guards' fitness in a guard mission's report: each the mean of
    its team's figure over the trials; only team ``judged``'s (the other NaN, never read),
    unless None. ValueError if a figure read is not a finite number."""
    trials = report["trials"]
    means = [math.nan, math.nan]
    for team in TEAMS if judged is None else (judged,):
        mean = sum(float(trial["teams"][team]["fitness"]) for trial in trials) / len(trials)
        if not math.isfinite(mean):
            raise ValueError(f"team {team}'s fitness is {mean}")
        means[team] = mean
    return means[0], means[1]


def team_objectives(report: dict, team: int) -> tuple[float, ...]:
    """Team ``team``'s TEAM_OBJECTIVES in a guard mission's report, each the mean over the
    trials; ValueError if one is not a finite number."""
    trials = report["trials"]
    means = []
    for name in TEAM_OBJECTIVES:
        mean = sum(float(trial["teams"][team][name]) for trial in trials) / len(trials)
        if not math.isfinite(mean):
            raise ValueError(f"team {team}'s {name} is {mean}")
        means.append(mean)
    return tuple(means)
