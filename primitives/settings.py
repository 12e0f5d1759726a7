"""``--set NAME=VALUE`` options, each value typed by the dataclass field it sets.

The text after ``=`` is read as the field's declared type: an ``int`` field takes an
integer, a ``float`` field any number (``20`` is 20.0), a ``bool`` field ``true`` or
``false``, a ``str`` field the text itself (one pair of quotes around it is dropped); a
field declared ``X | None`` is read as X, a ``tuple[int, ...]`` field integers separated
by commas or slashes (``15,5`` or ``15/5``, the latter inside a list of settings that
commas separate; brackets allowed). So ``--set time=80`` and ``--set map=map2`` mean
the same whichever program reads them.

>>> from dataclasses import dataclass
>>> @dataclass
... class Run:
...     trials: int = 5
...     time: float | None = None
...     map: str = "baseline"
>>> parse_settings(["trials=3", "time = 80", 'map="my map.toml"'], Run)
{'trials': 3, 'time': 80.0, 'map': 'my map.toml'}
"""

from __future__ import annotations

import dataclasses
import functools
import re
import types
import typing
from collections.abc import Iterable
from typing import Any

from primitives.config_files import reject_unknown

_WORDS = {int: "an integer", float: "a number", bool: "true or false", str: "text"}


def parse_settings(
    settings: Iterable[str], target: type, error: type[Exception] = ValueError
) -> dict[str, Any]:
    """Each ``NAME=VALUE`` of ``settings`` as ``{NAME: value}``, typed by the field NAME of
    the dataclass ``target``; later settings of a name win."""
    kinds = field_types(target)
    parsed: dict[str, Any] = {}
    for setting in settings:
        name, text = split_setting(setting, error)
        reject_unknown([name], kinds, "--set", error, noun="parameter")
        parsed[name] = parse_value(name, text, kinds[name], error)
    return parsed


def split_setting(setting: str, error: type[Exception] = ValueError) -> tuple[str, str]:
    """``"NAME = VALUE"`` as ``("NAME", "VALUE")``, spaces around either stripped."""
    name, equals, text = setting.partition("=")
    if not equals or not name.strip():
        raise error(f"--set: expected NAME=VALUE, got {setting!r}")
    return name.strip(), text.strip()


def parse_value(name: str, text: str, kind: type, error: type[Exception] = ValueError) -> Any:
    """``text`` read as ``kind`` (int, float, bool, str, or a tuple of int or float)."""
    if typing.get_origin(kind) is tuple:
        return _parse_tuple(name, text, kind, error)
    try:
        if kind is bool:
            return {"true": True, "false": False}[text.lower()]
        if kind in (int, float):
            return kind(text)
        if kind is str:
            return _unquoted(text)
    except (KeyError, ValueError):
        raise error(f"--set {name}: expected {_WORDS[kind]}, got {text!r}") from None
    raise error(f"--set {name}: a field of type {kind!r} cannot be set from the command line")


def _parse_tuple(name: str, text: str, kind: Any, error: type[Exception]) -> tuple:
    item = typing.get_args(kind)[0]
    inner = text.strip().removeprefix("[").removesuffix("]").strip()
    words = [w.strip() for w in re.split("[,/]", inner)] if inner else []
    try:
        return tuple(item(w) for w in words)
    except ValueError:
        noun = {int: "integers", float: "numbers"}[item]
        raise error(f"--set {name}: expected comma-separated {noun}, got {text!r}") from None


def field_types(target: type) -> dict[str, type]:
    """The declared type of every field of the dataclass ``target`` (``X | None`` as X)."""
    return dict(_field_types(target))


@functools.cache
def _field_types(target: type) -> tuple[tuple[str, type], ...]:
    """Read once per class: typing.get_type_hints evaluates every annotation's text, about
    half a millisecond of each ``simulate`` call in a server."""
    hints = typing.get_type_hints(target)
    return tuple((f.name, _without_none(hints[f.name])) for f in dataclasses.fields(target))


def _without_none(hint: Any) -> Any:
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        others = [arg for arg in typing.get_args(hint) if arg is not type(None)]
        return others[0] if len(others) == 1 else hint
    return hint


def _unquoted(text: str) -> str:
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    return text
