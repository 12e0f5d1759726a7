"""The shipped maps (docs/model.md §4, thesis Table 5) and the refusal of malformed map files."""

import re

import pytest

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.inputs import build_inputs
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


def test_names_are_the_thesis_maps_and_the_missions():
    missions = {"tracking-circle", "tracking-figure8", "recon-square", "shifting-goals", "guard"}
    assert set(MAP_NAMES) == {"baseline", "map2", "map3", *missions}


@pytest.mark.parametrize(
    ("name", "kind", "targets", "phases", "cells"),
    [
        ("tracking-circle", "tracking", 1, 1, 0),
        ("tracking-figure8", "tracking", 1, 1, 0),
        ("recon-square", "recon", 0, 0, 64),
        ("shifting-goals", "targets", 8, 3, 0),
        ("baseline", "targets", 4, 1, 0),
        ("guard", "guard", 1, 1, 0),
    ],
)
def test_shipped_missions(name, kind, targets, phases, cells):
    world = load_map(name)
    region = world.mission.region
    assert (world.mission.kind, len(world.targets), len(world.mission.phases)) == (
        kind,
        targets,
        phases,
    )
    assert (region.cells if region else 0) == cells


def test_a_recon_path_length_sweeps_every_cell():
    world = load_map("recon-square")  # nearest centre (±5, 5, ±5) from the origin, 63 × 10
    assert world.path_length == pytest.approx(75**0.5 + 630)


def test_a_circle_starts_at_angle_zero_and_a_path_at_its_first_waypoint(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text(TRACK + 'shape = "circle"\ncenter = [1, 2, 3]\nradius = 4\nperiod = 9\n'
                    + '[[targets]]\nshape = "path"\nwaypoints = [[5, 5, 5], [6, 5, 5]]\n'
                    + "speed = 1\n")  # fmt: skip
    assert load_map(path).targets.tolist() == [[5, 2, 3], [5, 5, 5]]


GOOD = "time = 10\nstart = [0, 0, 0]\ntargets = [[1, 2, 3]]\n"
TRACK = 'time = 10\nstart = [0, 0, 0]\n[mission]\nkind = "tracking"\n[[targets]]\n'
RECON = (
    'time = 10\nstart = [0, 0, 0]\n[mission]\nkind = "recon"\ncell = 10\nview_radius = 5\n'
    "region = {min = [-40, 0, -40], max = [40, 10, 40]}\n"
)
EVENT = "[[events]]\ntime = {time}\ntargets = [[0, 5, 0]]\n"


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
        # issue 21: missions
        (GOOD + '[mission]\nkind = "patrol"\n', "mission.kind"),
        (GOOD + '[mission]\nkind = "targets"\nspeed = 1\n', "'speed'"),
        (GOOD.replace("[[1, 2, 3]]", '[{shape = "circle"}]'), "needs mission.kind"),
        (TRACK + 'shape = "spiral"\n', "targets[0].shape"),
        (TRACK + 'shape = "path"\nwaypoints = [[1, 2, 3]]\nspeed = 1\n', "waypoints"),
        (TRACK + 'shape = "path"\nwaypoints = [[1, 2, 3], [1, 2, 3]]\nspeed = 1\n', "length"),
        (TRACK + 'shape = "path"\nwaypoints = [[1, 2, 3], [1, 2, 4]]\nspeed = 0\n', "speed"),
        (TRACK + 'shape = "path"\nwaypoints = [[1, 2, 3], [1, 2, 4]]\nspeed = -2\n', "speed"),
        (
            TRACK + 'shape = "path"\nwaypoints = [[0, 0, 0], [1, 1, 1]]\nspeed = 1\nclosed = 1\n',
            "closed",
        ),
        (TRACK + 'shape = "circle"\ncenter = [0, 0, 0]\nradius = 2\n', "period"),
        (
            TRACK + 'shape = "figure8"\ncenter = [0, 0, 0]\nradius = 2\nperiod = 5\nspeed = 1\n',
            "'speed'",
        ),
        (RECON.replace("cell = 10", "cell = 0"), "mission.cell"),
        (RECON.replace("cell = 10", "cell = -1"), "mission.cell"),
        (RECON.replace("view_radius = 5", "view_radius = 0"), "view_radius"),
        (RECON.replace("cell = 10", "cell = 0.01"), "at most 1,000,000 cells"),
        (RECON.replace("max = [40, 10, 40]", "max = [-50, 10, 40]"), "min < max"),
        (RECON + "targets = [[1, 2, 3]]\n", "'targets'"),
        (
            RECON.replace("[mission]", "[[events]]\ntime = 5\ntargets = [[0, 0, 0]]\n[mission]"),
            "'events'",
        ),
        (GOOD + EVENT.format(time=5) + EVENT.format(time=3), "events[1].time"),
        (GOOD + EVENT.format(time=5) + EVENT.format(time=5), "events[1].time"),
        (GOOD + EVENT.format(time=10), "events[0].time"),
        (GOOD + EVENT.format(time=12), "events[0].time"),
        (GOOD + EVENT.format(time=0), "events[0].time"),
        (GOOD + "[[events]]\ntime = 5\ntargets = []\n", "events[0].targets"),
        (GOOD + "[[events]]\ntime = 5\ntargets = [[1, 2]]\n", "events[0].targets[0]"),
        (GOOD + "[[events]]\ntime = 5\n", "events[0].targets"),
        (GOOD + "[[events]]\ntime = 5\ntargets = [[1, 2, 3]]\ncolour = 1\n", "'colour'"),
        # found by the adversarial tester of issue 21
        (TRACK + 'shape = ["circle"]\ncenter = [0, 0, 0]\nradius = 2\nperiod = 5\n', "shape"),
        (TRACK + "shape = {a = 1}\n", "targets[0].shape"),
        (RECON.replace("cell = 10", "cell = 1e-300"), "at most 1,000,000 cells"),
        (RECON.replace("cell = 10", "cell = 500"), "no larger than the region's largest"),
        (  # 1000.4 × 999.5 cells of side 1 round up to 1001 × 1000: over by the rounding
            RECON.replace("cell = 10", "cell = 1").replace(
                "min = [-40, 0, -40], max = [40, 10, 40]",
                "min = [0, 0, 0], max = [1000.4, 1, 999.5]",
            ),
            "at most 1,000,000 cells",
        ),
        (RECON + "mission_weight = 1e308\n", "mission_weight: expected at most"),
        (RECON + "mission_weight = 0\n", "mission_weight: expected a weight > 0"),
        (RECON + "unseen_weight = 40\n", "unseen_weight: no longer read"),
        (
            "time = 5\nstart = [0, 0, 0]\ntargets = [[1, 2, 3]]\n"
            '[mission]\nkind = "targets"\nmission_weight = 2\n',
            "'mission_weight'",
        ),
        (
            TRACK + 'shape = "circle"\ncenter = [1e9, 5, 0]\nradius = 1e9\nperiod = 5\n',
            "within ±1e+09",
        ),
        (
            TRACK + 'shape = "path"\nwaypoints = [[0, 0, 0], [1, 1, 1]]\nspeed = 1e308\n'
            "closed = true\n",
            "speed': expected at most",
        ),
    ],
)
def test_malformed_map_names_the_file_and_the_field(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SimulationError) as info:
        load_map(path)
    assert str(path) in str(info.value) and field in str(info.value)


def test_unknown_map_lists_the_shipped_ones():
    with pytest.raises(SimulationError, match="baseline, guard, map2, map3"):
        load_map("atlantis")


@pytest.mark.parametrize(
    ("name", "length"),
    [
        # the start to the target's start, then 160 / 60 laps of 2π · 15
        ("tracking-circle", 250.0**0.5 + 2 * 3.141592653589793 * 15 * 160 / 60),
        ("shifting-goals", None),  # the polyline through all eight, as listed
    ],
)
def test_a_mission_s_path_length_adds_how_far_its_targets_go(name, length):
    world = load_map(name)
    if length is None:
        points = [world.start, *world.targets]
        pairs = zip(points[:-1], points[1:], strict=True)
        length = sum(float(((b - a) ** 2).sum() ** 0.5) for a, b in pairs)
    assert world.path_length == pytest.approx(length, rel=1e-12)


@pytest.mark.parametrize(
    ("events", "config", "message"),
    [
        ([10.0], SimConfig(time=5.0), "expected events before the flight's end 5"),
        ([0.02], SimConfig(), "expected a time of at least half a step (0.025)"),
        ([3.0, 3.01], SimConfig(), "expected one event a step (dt 0.05)"),
        ([3.0, 3.1], SimConfig(dt=0.25), "expected one event a step (dt 0.25)"),
    ],
)
def test_a_flight_that_cannot_give_an_event_is_refused(tmp_path, events, config, message):
    path = tmp_path / "ev.toml"
    path.write_text(GOOD.replace("time = 10", "time = 20") + "".join(
        EVENT.format(time=t) for t in events))  # fmt: skip
    with pytest.raises(SimulationError, match=re.escape(message)):
        build_inputs(config, load_map(path))


def test_a_target_going_round_in_under_two_steps_is_refused(tmp_path):
    path = tmp_path / "fast.toml"
    path.write_text(TRACK + 'shape = "figure8"\ncenter = [0, 5, 0]\nradius = 3\nperiod = 0.08\n')
    with pytest.raises(SimulationError, match=re.escape("expected a period of at least two steps")):
        build_inputs(SimConfig(), load_map(path))
    build_inputs(SimConfig(dt=0.04), load_map(path))  # two steps of 0.04: accepted
