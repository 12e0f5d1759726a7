"""Calling a compiled kernel many times with arguments of the same types, without the
dispatcher's cost.

numba's dispatcher types every argument at every call; for NamedTuples of arrays that is
pure Python, several µs a call, as much as a step's arithmetic for a small swarm. The step
loop calls the same kernels with arguments of the same types thousands of times, so it
compiles (or loads) the kernel for them once and then calls that machine code directly.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba import typeof


def bind(kernel: Any, *example_args: object) -> Callable:
    """``kernel`` specialised to the types of ``example_args``; every later call must pass
    arguments of exactly those types (same dtypes, dimensions and memory layouts)."""
    kernel.compile(tuple(typeof(a) for a in example_args))
    signature = tuple(typeof(a) for a in example_args)
    compiled = kernel.overloads.get(signature)
    entry = getattr(compiled, "entry_point", None)
    return entry if entry is not None else kernel  # a numba without it: the dispatcher
