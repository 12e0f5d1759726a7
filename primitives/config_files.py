"""Reading configuration files and tables: TOML loaded with errors that name the file,
unknown keys refused, and bad fields named.

Every program has its own exception base, so each helper raises the class it is given
(``error``, ValueError by default); the messages say what was expected and what came:

>>> reject_unknown({"trials": 5, "speed": 2}, ("seed", "trials"), "configurations file c.toml")
Traceback (most recent call last):
...
ValueError: configurations file c.toml: unknown field 'speed'; expected one of: seed, trials
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Iterable
from typing import Any


def load_toml(
    path: str | os.PathLike[str], what: str, error: type[Exception] = ValueError
) -> dict[str, Any]:
    """The TOML file ``path`` as a dict; ``what`` names the kind of file in messages
    (``"parameter file"`` gives ``parameter file p.toml: not valid TOML: ...``)."""
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle)
    except OSError as exc:
        raise error(f"cannot read {what} {path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{what} {path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise error(f"{what} {path}: expected UTF-8 text: {exc.reason}") from None


def reject_unknown(
    keys: Iterable[str],
    known: Iterable[str],
    where: str,
    error: type[Exception] = ValueError,
    noun: str = "field",
) -> None:
    """Refuse the first key (in sorted order) of ``keys`` that is not ``known``; the message
    lists the known ones in the order given."""
    known = list(known)
    unknown = sorted(set(keys) - set(known))
    if unknown:
        expected = ", ".join(known)
        raise error(f"{where}: unknown {noun} {unknown[0]!r}; expected one of: {expected}")


def field_error(
    where: str, name: str, expected: str, got: object, error: type[Exception] = ValueError
) -> Exception:
    """The error for a field whose value is not what it should be (``raise`` it):

    >>> field_error("map file m.toml", "start", "a list of 3 numbers", [0, 0])
    ValueError("map file m.toml: field 'start': expected a list of 3 numbers, got [0, 0]")
    """
    return error(f"{where}: field {name!r}: expected {expected}, got {got!r}")
