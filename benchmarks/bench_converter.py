"""Converter figures: converting a big tree, and one control(s) call of Appendix D.

Run: .venv/bin/python benchmarks/bench_converter.py
Prints the median of several repeats; each figure is wall-clock time on this machine.
"""

from __future__ import annotations

import random
import statistics
import subprocess
import sys
import timeit
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from converter import Node, convert_text, parse, to_sexpr
from converter.codegen import generate
from converter.grammar import _cached_parser, build_parser
from converter.tree import depth, preorder
from primitives import CONSTANTS, FUNCTIONS, TERMINALS

ROOT = Path(__file__).resolve().parent.parent
APPENDIX_D = ROOT / "tests" / "converter" / "golden" / "appendix-d.sexpr"
SEED = 4357


def grow(rng: random.Random, max_depth: int, leaf_chance: float, level: int = 1) -> Node:
    """A random tree over every primitive; a node above max_depth is a leaf by chance."""
    if level == max_depth or rng.random() < leaf_chance:
        return Node(rng.choice(sorted(TERMINALS)))
    name = rng.choice(sorted(FUNCTIONS))
    arity = FUNCTIONS[name].arity
    return Node(name, tuple(grow(rng, max_depth, leaf_chance, level + 1) for _ in range(arity)))


def big_tree(rng: random.Random, nodes: int = 10_000, max_depth: int = 17) -> Node:
    """The first grown tree of exactly max_depth with nodes within 10 % of ``nodes``."""
    while True:
        tree = grow(rng, max_depth, leaf_chance=0.12)
        size = sum(1 for _ in preorder(tree))
        if depth(tree) == max_depth and abs(size - nodes) <= nodes // 10:
            return tree


def median_seconds(call, number: int, repeat: int = 7) -> float:
    return statistics.median(t / number for t in timeit.repeat(call, number=number, repeat=repeat))


def sensors(rng: np.random.Generator, vehicles: int) -> SimpleNamespace:
    arrays = {name: rng.normal(size=(vehicles, 3)) for name in TERMINALS}
    arrays.update({name: np.tile(v, (vehicles, 1)) for name, v in CONSTANTS.items()})
    return SimpleNamespace(**arrays)


def bench_convert() -> None:
    tree = big_tree(random.Random(SEED))
    text = to_sexpr(tree)
    size = sum(1 for _ in preorder(tree))
    print(f"tree: depth {depth(tree)}, {size} nodes, {len(text)} characters (seed {SEED})")
    root = parse(text)
    for label, call in [
        ("parse", lambda: parse(text)),
        ("generate", lambda: generate(root)),
        ("convert_text (parse + generate + template)", lambda: convert_text(text)),
    ]:
        print(f"  {label}: {median_seconds(call, number=3) * 1e3:.1f} ms")


def bench_control() -> None:
    namespace: dict = {}
    exec(compile(convert_text(APPENDIX_D.read_text()), "appendix-d", "exec"), namespace)
    control = namespace["control"]
    rng = np.random.default_rng(SEED)
    for vehicles in (20, 1000):
        s = sensors(rng, vehicles)
        seconds = median_seconds(lambda s=s: control(s), number=2000)
        print(f"control(s), Appendix D, {vehicles} vehicles: {seconds * 1e6:.1f} us per call")


def bench_start_up() -> None:
    def fresh_parser() -> None:
        _cached_parser.cache_clear()
        build_parser()

    build_ms = median_seconds(fresh_parser, 3) * 1e3
    print(f"building the Lark parser (once per process): {build_ms:.1f} ms")
    convert = [str(Path(sys.executable).parent / "convert"), str(APPENDIX_D)]
    run = lambda: subprocess.run(convert, check=True, capture_output=True)  # noqa: E731
    print(f"one `convert appendix-d.sexpr` process: {median_seconds(run, 1, 5) * 1e3:.0f} ms")


if __name__ == "__main__":
    bench_start_up()
    bench_convert()
    bench_control()
