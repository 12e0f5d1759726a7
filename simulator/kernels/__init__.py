"""The simulator's compiled engine (numba): the one production path for every swarm size.

Per step: ``find_pairs`` lists the pairs near enough to matter, ``sense_all`` fills the
senses a controller asks for, and ``fly_step`` constrains, moves, collides, reaches targets
and tallies; ``bind`` fixes a kernel to its argument types for a flight's thousands of
calls; ``fly_program`` flies a whole batch with a controller's PROGRAM compiled.
simulator/reference holds the same functions, module for module, in plain numpy: the
oracle the tests hold these to.

The kernels a step calls are ``inline="always"``: a compiled call increfs every array it
receives on entry and decrefs it on exit (each field of State, Inputs, Tally: an atomic
operation each), some 250 a step, 16 % of a flight's time before they were inlined.
"""

from pathlib import Path

from primitives.numba_cache import cache_folder, ensure_a_cache, refresh

_HERE = Path(__file__).parent
# the machine calls the generated operations: their sources count too (numba#1833)
_PRIMITIVES = Path(__file__).parents[2] / "primitives"
_GENERATED_FROM = [_PRIMITIVES / "functions.py", _PRIMITIVES / "operations.py"]
# and the kernels read simulator/inputs.py's constants (ZETA_RULES) besides its types
_INPUTS = _HERE.parent / "inputs.py"
ensure_a_cache(Path(__file__))  # numba refuses cache=True kernels where it can write none
CACHE = cache_folder(Path(__file__))  # where numba keeps the kernels (NUMBA_CACHE_DIR too)
refresh(CACHE, [*sorted(_HERE.glob("*.py")), *_GENERATED_FROM, _INPUTS])  # before loading

COMPILE_NOTICE = "compiling the simulator's kernels, once: about a minute, then cached"
COMPILED_FLIGHT = ("flight.fly_program",)  # a controller's PROGRAM, the whole batch at once
STEPWISE_FLIGHT = ("step.sense_step", "step.fly_step")  # control(s) each step, or pictures


def compiled_before(names: tuple[str, ...] = COMPILED_FLIGHT + STEPWISE_FLIGHT) -> bool:
    """Whether the kernels ``names`` (a flight's entry points: the kernels they call are
    compiled with them) are in numba's cache; else the first flight compiles them, for
    1-2 minutes."""
    return CACHE is not None and all(any(CACHE.glob(f"{k}-*.nbi")) for k in names)


from simulator.kernels.bind import bind  # noqa: E402
from simulator.kernels.collide import touching_rows  # noqa: E402
from simulator.kernels.flight import fly_program  # noqa: E402
from simulator.kernels.geometry import static_distances  # noqa: E402
from simulator.kernels.mission import start_aims  # noqa: E402
from simulator.kernels.pairs import find_pairs  # noqa: E402
from simulator.kernels.sense import SENSE_ROWS, sense_all  # noqa: E402
from simulator.kernels.step import fly_step, sense_step  # noqa: E402

__all__ = [
    "COMPILED_FLIGHT",
    "COMPILE_NOTICE",
    "STEPWISE_FLIGHT",
    "SENSE_ROWS",
    "bind",
    "compiled_before",
    "find_pairs",
    "fly_program",
    "fly_step",
    "sense_all",
    "sense_step",
    "start_aims",
    "static_distances",
    "touching_rows",
]
