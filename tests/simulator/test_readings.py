"""The model's readings of the thesis (docs/model.md §5, §2, §7, §8), pinned.

Each flight below is pinned by a digest of its trial records, for two sets of readings: the
model's defaults (equation 15's ζ, equation 13's printed sign, the obstacle's position, C
and D over the live vehicles), and the earlier model's readings (capped acceleration,
centring toward the others, the obstacle's nearest point), whose digests were made with
the code before the defaults changed, so the options keep the earlier model bit for bit.
The compiled engine gives the same bits on every machine (no reduction in it depends on
the CPU's vector units); a digest moves only when the model does: then re-pin it and say
so in the commit.
"""

import hashlib
from dataclasses import fields
from pathlib import Path

import pytest

from converter import convert_text
from simulator.config import SimConfig
from simulator.fitness import TrialResult
from simulator.loading import load_controller
from simulator.maps import load_map, parse_map
from simulator.trial import run_trials
from tests.simulator.conftest import OBSTACLE_WORLD

# evolved programs (tests/simulator/programs): the thesis's Appendix D, and the bests of two
# of our runs (thesis-test5 and thesis-test6, seed 4357, on the earlier model)
PROGRAMS = Path(__file__).parent / "programs"
EARLIER = {"zeta": "capped-acceleration", "center_sign": "toward", "obstacle_sense": "surface"}
CASES = [  # controller, map, configuration, digest with the defaults, with EARLIER
    (
        "handcoded",
        "baseline",
        SimConfig(time=30.0, max_speed=1.0),
        "29ded75357667c70",
        "de9bf0b7f1b2af93",
    ),
    (
        "handcoded-unit",
        "map2",
        SimConfig(time=30.0, max_speed=1.0),
        "b594a068216e5b9d",
        "959ba9f47bd04a1c",
    ),
    ("appendix-d", "map3", SimConfig(time=30.0), "5574ae39f48489ba", "a58c49ff2a47246f"),
    ("test5", "baseline", SimConfig(time=40.0), "365503f38db2bd02", "ac3e1e4ee2e85aaf"),
    (
        "test6",
        "baseline",
        SimConfig(time=40.0, vehicles=40),
        "fcbe52cac1ab1268",
        "546cec879821e59a",
    ),
    ("appendix-d", "obstacles", SimConfig(time=20.0), "138f69d9e2784b33", "295285d6d4656c94"),
    (
        "handcoded-unit",
        "obstacles",
        SimConfig(time=20.0, max_speed=1.0),
        "336892dce76c8290",
        "12a8240e5e7a311a",
    ),
]


def controller(name, folder):
    source = PROGRAMS / f"{name}.sexpr"
    if not source.exists():
        return load_controller(name)
    path = folder / f"{name.replace('-', '_')}.py"
    path.write_text(convert_text(source.read_text()))
    return load_controller(path)


# a trial record's fields when these were pinned (issue 21 added fuel, completion_time and
# the missions' own): the digest reads those, as repr wrote them then
PINNED_FIELDS = [f.name for f in fields(TrialResult)][: fields(TrialResult).index(
    next(f for f in fields(TrialResult) if f.name == "fuel")
)]  # fmt: skip


def digest(ctl, world_name, config, names=PINNED_FIELDS):
    worlds = {"obstacles": OBSTACLE_WORLD, "path": PATH_WORLD}
    world = worlds[world_name] if world_name in worlds else load_map(world_name)
    trials = run_trials(ctl, world, config, 11, 3)
    shown = [
        "TrialResult(" + ", ".join(f"{k}={getattr(t, k)!r}" for k in names) + ")" for t in trials
    ]
    return hashlib.sha256(("[" + ", ".join(shown) + "]").encode()).hexdigest()[:16]


@pytest.mark.parametrize(("name", "world", "config", "default", "earlier"), CASES)
def test_each_reading_flies_as_pinned(tmp_path, name, world, config, default, earlier):
    ctl = controller(name, tmp_path)
    if (PROGRAMS / f"{name}.sexpr").exists():
        assert ctl.module.PROGRAM  # the compiled register machine flies it
    assert digest(ctl, world, config) == default
    assert digest(ctl, world, config.replace(**EARLIER)) == earlier


# issue 21's missions and measures, pinned when they were made (every field of the record;
# a target on a path, not a circle: no sine or cosine, whose last bit is the C library's);
# pinned again when issue 34 priced the missions' terms: tracking's A and recon's U moved
# the path's and recon's figures, and the record's new field (away) every digest, while the
# shifting-goals and baseline flights kept their earlier digests over the earlier fields
PATH_WORLD = parse_map(
    {
        "time": 30.0,
        "start": [0, 0, 0],
        "mission": {"kind": "tracking"},
        "targets": [
            {"shape": "path", "waypoints": [[10, 2, 0], [10, 6, 12], [-8, 4, 6]], "speed": 1.2,
             "closed": True},
            [0, 3, -10],
        ],
    },
    Path("path.toml"),
)  # fmt: skip
MISSIONS = [
    ("handcoded", "path", SimConfig(time=30.0), "8a142551c8c0784f"),
    ("test5", "path", SimConfig(time=30.0, max_speed=1.5), "676660fb3d768ad7"),
    ("handcoded-recon", "recon-square", SimConfig(time=30.0), "8691c936f86765ce"),
    ("handcoded-unit", "shifting-goals", SimConfig(time=110.0, dt=0.1), "ee8110edbe516e18"),
    ("appendix-d", "baseline", SimConfig(time=30.0, dynamics="point-mass"), "1f8335d4dc431eb6"),
]


@pytest.mark.parametrize(("name", "world", "config", "pinned"), MISSIONS)
def test_each_mission_flies_as_pinned(tmp_path, name, world, config, pinned):
    ctl = controller(name, tmp_path)
    assert digest(ctl, world, config, [f.name for f in fields(TrialResult)]) == pinned
