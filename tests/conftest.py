"""The suite runs on both cores (pytest-xdist, ``make test``): before the workers start, the
controller process compiles the simulator's kernels once and caches them, so that two
workers never compile and write the same cache files at once."""

import os

import pytest


def pytest_configure(config):
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return  # a worker, or a run on one process: it compiles on first use, as ever
    if os.environ.get("SWARM_GP_NO_WARMUP"):
        return
    _fly_once()


def _fly_once() -> None:
    """One step of a converted program and of a hand-coded controller, and the grid's pair
    search: the kernels every flight calls, compiled (or read from the cache)."""
    import tempfile
    from pathlib import Path

    from converter import convert_text
    from simulator import SimConfig, load_controller, load_map, run_trials

    world = load_map("baseline")
    with tempfile.TemporaryDirectory() as folder:
        module = Path(folder) / "warm.py"
        module.write_text(convert_text("(vAdd getTargetPosition getClosestObstacle)"))
        for name in (str(module), "handcoded"):
            for search in ("all", "grid"):
                config = SimConfig(time=0.05, pair_search=search)
                run_trials(load_controller(name), world, config, 0, 1)


# A table of cases marked ``@pytest.mark.default_cases(N)`` keeps its first N cases in the
# default suite and leaves the rest to ``-m slow`` (CI runs both): a table of subprocess
# cases costs seconds a row, and its first rows already fail where the rule breaks.
@pytest.hookimpl(tryfirst=True)  # before -m 'not slow' deselects
def pytest_collection_modifyitems(config, items):
    seen: dict[tuple, int] = {}
    for item in items:
        mark = item.get_closest_marker("default_cases")
        if mark is None:
            continue
        if len(mark.args) != 1 or type(mark.args[0]) is not int or mark.args[0] < 1:
            raise pytest.UsageError(
                f"{item.nodeid}: default_cases(N): expected one whole N >= 1, got {mark.args}"
            )
        key = (item.path, item.cls, item.originalname)
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > mark.args[0]:
            item.add_marker(pytest.mark.slow)
