"""The ``simulate`` command line, built in one place for every caller in gp.

``gp evolve`` flies each individual with it, a run's ``summary.json`` records it as the
``reproduce`` command, ``gp compare`` flies its chunks of trials with it and asks simulate
to describe a map without flying. Floats are written with ``repr``, which reads back as the
very same float (``f"{x:g}"`` keeps six digits: a time of 160.0000001 would fly as 160).

>>> simulate_args("ind.py", map_name="map2", seed=99, trials=3, vehicles=40, time=80.0)
['ind.py', '--map', 'map2', '--trials', '3', '--seed', '99', '--vehicles', '40', '--time', '80.0']
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from pathlib import Path

# simulate's options simulate_args passes on every command line, by the setting they are
OWNED = {"vehicles": "--vehicles", "time": "--time", "max_speed": "--max-speed"}


def exact(value: float) -> str:
    """``value`` as text that reads back as exactly the same float."""
    return repr(float(value))


def simulate_args(
    controller: str | Path | None,
    *,
    map_name: str,
    seed: int | None,
    trials: int,
    vehicles: int | None,
    time: float | None,
    max_speed: float | None = None,
    settings: tuple[str, ...] = (),
    out: str | Path | None = None,
    as_json: bool = False,
) -> list[str]:
    """``simulate``'s arguments (without the program): ``controller`` None asks for
    ``--describe`` (the checks and the map's JSON object, no flight); ``seed``,
    ``vehicles``, ``time`` or ``max_speed`` None keep simulate's defaults, ``settings``
    are passed as ``--set NAME=VALUE``, ``out`` writes the JSON object to a file,
    ``as_json`` prints it."""
    args = ["--describe" if controller is None else str(controller), "--map", map_name]
    args += ["--trials", str(trials)]
    args += ["--seed", str(seed)] if seed is not None else []
    args += ["--vehicles", str(vehicles)] if vehicles is not None else []
    args += ["--time", exact(time)] if time is not None else []
    args += ["--max-speed", exact(max_speed)] if max_speed is not None else []
    for setting in settings:
        args += ["--set", setting]
    if out is not None:
        args += ["--out", str(out)]
    return args + (["--json"] if as_json else [])


def split_settings(text: str) -> tuple[str, ...]:
    """``"a=1, b=2"`` (a run parameter) as the settings ``("a=1", "b=2")``.

    >>> split_settings("sensor_noise=0.1, noise_scale=relative")
    ('sensor_noise=0.1', 'noise_scale=relative')
    """
    return tuple(part.strip() for part in text.split(",") if part.strip())


def settings_problems(text: str, instead: Mapping[str, str] | None = None) -> Iterator[str]:
    """What is wrong with ``text`` as ``simulate_settings`` (a GP parameter, a comparison's
    configuration key), first first: a setting not NAME=VALUE, a name given twice, or one
    of OWNED, which simulate_args sets itself (a --set of it would override what gp
    records, in params.toml or a report's n and T); ``instead`` says where each of OWNED
    is given (default: the run parameter of its name). Names simulate does not know are
    left to simulate --describe, which every run and comparison asks first.

    >>> list(settings_problems("sensor_noise=0.1, time=5"))  # doctest: +NORMALIZE_WHITESPACE
    ["simulate_settings: time is gp's own (it passes --time to every simulate): expected
      it as the parameter time, got 'time=5'"]
    """
    seen: dict[str, str] = {}
    where = instead or {}
    for setting in split_settings(text):
        name, equals, _ = (word.strip() for word in setting.partition("="))
        if not equals or not name:
            yield f"simulate_settings: expected NAME=VALUE, ..., got {setting!r}"
        elif name in OWNED:
            yield (
                f"simulate_settings: {name} is gp's own (it passes {OWNED[name]} to every "
                f"simulate): expected it as {where.get(name, f'the parameter {name}')}, got "
                f"{setting!r}"
            )
        elif name in seen:
            yield (
                f"simulate_settings: expected each name once, got {name} twice "
                f"({seen[name]!r}, {setting!r})"
            )
        seen.setdefault(name, setting)


def is_map_name(text: str) -> bool:
    """A plain word (``baseline``, ``map3``) names a shipped map; anything else is a path.

    >>> is_map_name("map3"), is_map_name("maps/mine.toml")
    (True, False)
    """
    return "/" not in text and "." not in text


def map_path(text: str, base: str | Path = ".") -> str:
    """A map as simulate takes it from any working directory: a shipped map's name as it
    is, a map file's path made absolute against ``base``."""
    if is_map_name(text):
        return text
    return os.path.abspath(os.path.join(base, text))


def describe_args(
    map_name: str,
    vehicles: int | None = None,
    time: float | None = None,
    trials: int = 1,
    settings: tuple[str, ...] = (),
    max_speed: float | None = None,
) -> list[str]:
    """The arguments that make simulate print the map's JSON object without flying, after
    checking a flight of ``trials`` trials of ``vehicles`` for ``time`` at ``max_speed``
    (None: defaults) with ``settings`` (``--set NAME=VALUE`` each).

    >>> describe_args("map3", 40, trials=10, settings=("sensor_noise=0.1",))[4:]
    ['10', '--vehicles', '40', '--set', 'sensor_noise=0.1']
    """
    return simulate_args(
        None, map_name=map_name, seed=None, trials=trials, vehicles=vehicles, time=time,
        max_speed=max_speed, settings=settings,
    )  # fmt: skip
