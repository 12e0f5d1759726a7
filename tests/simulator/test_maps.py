"""The shipped maps (docs/model.md §4, thesis Table 5) and the refusal of malformed map files."""

import pytest

from simulator.errors import SimulationError
from simulator.maps import MAP_NAMES, load_map


@pytest.mark.parametrize(
    ("name", "targets", "time", "start", "length"),
    [
        # thesis path lengths 115.58 and 167.18; map2's geometry gives 146.33 (thesis 148.12)
        ("baseline", 4, 160.0, (0, 0, 0), 115.58),
        ("map2", 4, 160.0, (-15, 30, -15), 146.33),
        ("map3", 6, 260.0, (0, 0, 0), 167.18),
    ],
)
def test_shipped_maps(name, targets, time, start, length):
    world = load_map(name)
    assert len(world.targets) == targets and world.time == time
    assert tuple(world.start) == start
    assert world.path_length == pytest.approx(length, abs=0.005)
    assert world.box_min[0].tolist() == [-100, -7, -100] and world.box_max[0].tolist() == [
        100,
        -3,
        100,
    ]


def test_names_are_the_three_maps():
    assert set(MAP_NAMES) == {"baseline", "map2", "map3"}


GOOD = "time = 10\nstart = [0, 0, 0]\ntargets = [[1, 2, 3]]\n"


def test_a_users_map_with_obstacles(tmp_path):
    path = tmp_path / "mine.toml"
    extra = "[[boxes]]\nmin = [1, -3, 1]\nmax = [2, 4, 2]\n"
    extra += "[[spheres]]\ncenter = [0, 9, 0]\nradius = 1.5\n"
    path.write_text(GOOD + extra)
    world = load_map(path)
    assert (
        world.name == "mine" and len(world.box_min) == 2 and world.sphere_radius.tolist() == [1.5]
    )


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("start = [0, 0, 0]\ntargets = [[1, 2, 3]]\n", "'time'"),
        ("time = -1\nstart = [0, 0, 0]\ntargets = [[1, 2, 3]]\n", "'time'"),
        ("time = 10\nstart = [0, 0]\ntargets = [[1, 2, 3]]\n", "'start'"),
        ("time = 10\nstart = [0, 0, 0]\ntargets = []\n", "'targets'"),
        ("time = 10\nstart = [0, 0, 0]\ntargets = [[1, 2, 'x']]\n", "'targets[0]'"),
        (GOOD + "speed = 3\n", "'speed'"),
        (GOOD + "[[boxes]]\nmin = [1, 1, 1]\nmax = [0, 2, 2]\n", "boxes[0]"),
        (GOOD + "[[spheres]]\ncenter = [0, 0, 0]\nradius = 0\n", "spheres[0].radius"),
        (GOOD + "ground = {min = [0, 0, 0]}\n", "ground"),
        ("time = = 3\n", "not valid TOML"),
    ],
)
def test_malformed_map_names_the_file_and_the_field(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SimulationError) as info:
        load_map(path)
    assert str(path) in str(info.value) and field in str(info.value)


def test_unknown_map_lists_the_shipped_ones():
    with pytest.raises(SimulationError, match="baseline, map2, map3"):
        load_map("atlantis")
