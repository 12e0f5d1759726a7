"""GP trees (primitives.trees: nested tuples, their depth, size and s-expressions) and the
GP engine's walks over them. A node is addressed by its *path*, the tuple of child indices
from the root: ``()`` is the root, ``(1, 0)`` the first child of the second.

>>> tree = parse("(vAdd unitVector (vSub doubleVector myCurVelocity))")
>>> depth(tree), size(tree)
(3, 5)
>>> to_sexpr(subtree(tree, (1,)))
'(vSub doubleVector myCurVelocity)'
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator

from gp.errors import GPError
from primitives import trees
from primitives.individual import individual_text, parse_individual
from primitives.trees import Tree, depth, is_terminal, size, to_sexpr

Path = tuple[int, ...]
# An individual: one tree per role (``trees = K`` trees, docs/model.md §9), one for the
# thesis's swarm of one program
Trees = tuple[Tree, ...]

__all__ = ["Path", "Tree", "Trees", "depth", "is_terminal", "parse", "parse_trees", "paths"]
__all__ += ["replace", "size", "subtree", "text_of", "to_sexpr", "trees_depth", "trees_size"]
__all__ += ["program_id"]


def paths(tree: Tree, prefix: Path = ()) -> Iterator[tuple[Path, Tree]]:
    """Every node as ``(path, subtree)``, in prefix order (the root first)."""
    yield prefix, tree
    if not is_terminal(tree):
        for index, child in enumerate(tree[1:]):
            yield from paths(child, (*prefix, index))


def subtree(tree: Tree, path: Path) -> Tree:
    for index in path:
        tree = tree[index + 1]
    return tree


def replace(tree: Tree, path: Path, new: Tree) -> Tree:
    """A copy of ``tree`` with the subtree at ``path`` replaced by ``new``."""
    if not path:
        return new
    head, rest = path[0], path[1:]
    children = list(tree[1:])
    children[head] = replace(children[head], rest, new)
    return (tree[0], *children)


def parse(text: str) -> Tree:
    """An s-expression as a tree (primitives.trees.parse), a GPError if it is not one."""
    return trees.parse(text, GPError)


def trees_depth(individual: Trees) -> int:
    """The deepest of the individual's trees (the depth limit holds for each)."""
    return max(depth(tree) for tree in individual)


def trees_size(individual: Trees) -> int:
    """The nodes of all the individual's trees (the size limit holds for their sum)."""
    return sum(size(tree) for tree in individual)


def text_of(individual: Trees) -> str:
    """The individual as one text: one tree its s-expression, several the file's form
    (primitives.individual) without its final newline."""
    if len(individual) == 1:
        return to_sexpr(individual[0])
    return individual_text(individual).removesuffix("\n")


def parse_trees(text: str) -> Trees:
    """:func:`text_of`'s text (or an individual's file) as the individual; a GPError."""
    return parse_individual(text, GPError)


def program_id(individual: Trees) -> str:
    """A stable name of the individual's program: the first 16 hex digits of the SHA-256 of
    its canonical text (:func:`text_of`), the same on every machine and run.

    >>> program_id((parse("(vSub getTargetPosition myClosestNeighbor)"),))
    '15ebc8b488a82840'
    """
    return hashlib.sha256(text_of(individual).encode()).hexdigest()[:16]
