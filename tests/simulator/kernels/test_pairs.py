"""The pair list: both compiled searches (all pairs, grid) equal the numpy reference."""

import numpy as np
import pytest

from simulator import kernels, reference


def swarm(seed: int, k: int, n: int, spread: float, dead: float = 0.1):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-spread, spread, (k, n, 3))
    return pos, rng.random((k, n)) > dead


CASES = {  # the grid numbers its cells densely over the swarm's box, or hashes a huge box
    "crowded": swarm(0, 3, 40, 5.0),
    "sparse": swarm(1, 2, 300, 60.0),
    "one trial": swarm(2, 1, 25, 8.0),
    "all dead": (np.zeros((2, 5, 3)), np.zeros((2, 5), bool)),
    "one alive": swarm(3, 1, 10, 5.0, dead=0.95),
    # a tight cluster (more pairs than the first buffer holds) and one vehicle very far
    # out: the box is too large to number densely, the cells are hashed
    "cluster and outlier": (
        np.concatenate(
            [np.random.default_rng(4).uniform(-1, 1, (1, 60, 3)), np.full((1, 1, 3), 1e9)], axis=1
        ),
        np.ones((1, 61), bool),
    ),  # fmt: skip
    "on cell borders": (
        np.array([[[0.0, 0, 0], [8.0, 0, 0], [16.0, 0, 0], [-8, -8, -8]]]),
        np.ones((1, 4), bool),
    ),  # fmt: skip
}


@pytest.mark.parametrize("grid", [False, True], ids=["all", "grid"])
@pytest.mark.parametrize("case", CASES)
def test_search_equals_the_reference(case, grid):
    pos, alive = CASES[case]
    want = reference.find_pairs(pos, alive, 8.0)
    got = kernels.find_pairs(pos, alive, 8.0, grid)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])


def test_the_reference_lists_what_the_module_says():
    pos, alive = CASES["crowded"]
    first, second = reference.find_pairs(pos, alive, 8.0)
    n = alive.shape[1]
    assert len(first) > 100
    assert (first < second).all() and (first // n == second // n).all()  # one trial each
    assert alive.reshape(-1)[first].all() and alive.reshape(-1)[second].all()
    flat = pos.reshape(-1, 3)
    assert (np.linalg.norm(flat[first] - flat[second], axis=1) <= 8.0).all()
    assert (np.diff(first * 10**6 + second) > 0).all()  # ordered by first, then second


def test_the_radius_is_inclusive():
    pos = np.array([[[0.0, 0, 0], [8.0, 0, 0], [8.0 + 1e-9, 0, 0]]])
    for grid in (False, True):
        first, second = kernels.find_pairs(pos, np.ones((1, 3), bool), 8.0, grid)
        assert list(zip(first, second, strict=True)) == [(0, 1), (1, 2)]
