"""The runs of a multirun: run r (r = 0 .. R − 1) of base seed S has the seed S + r and the
directory ``run-RRR/`` (see :mod:`gp.experiments.multirun`)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gp.run.lock import DirectoryLock


def run_seeds(base_seed: int, runs: int) -> list[int]:
    """The seed of every run: S + r."""
    return [base_seed + r for r in range(runs)]


@dataclass(frozen=True)
class Run:
    """One run of a multirun: its number, seed and directory."""

    index: int
    seed: int
    path: Path

    @property
    def finished(self) -> bool:
        return (self.path / "summary.json").is_file()

    def summary(self) -> dict[str, Any]:
        return json.loads((self.path / "summary.json").read_text())

    def holder(self) -> int | None:
        """The pid of a process writing this run now, if any."""
        return DirectoryLock(self.path, "run").holder() if self.path.is_dir() else None


def plan_runs(multidir: Path, base_seed: int, runs: int) -> list[Run]:
    return [Run(r, s, multidir / f"run-{r:03d}") for r, s in enumerate(run_seeds(base_seed, runs))]
