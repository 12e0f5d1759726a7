"""Reading an encounter's report: only the judged side's figure, so a broken figure of one
team fails the encounters flown for that team and no other."""

import math

import pytest

from gp.evaluation.encounters import team_fitness


def report(raiders, guards, trials=2):
    teams = [{"fitness": raiders}, {"fitness": guards}]
    return {"trials": [{"teams": teams} for _ in range(trials)]}


@pytest.mark.parametrize(
    ("raiders", "guards", "judged", "expected"),
    [
        (3.0, 5.0, None, (3.0, 5.0)),  # the master tournament reads both
        (3.0, 5.0, 0, (3.0, math.nan)),
        (3.0, 5.0, 1, (math.nan, 5.0)),
        (3.0, math.nan, 0, (3.0, math.nan)),  # the guards' figure broken: not the raider's doing
        (math.inf, 5.0, 1, (math.nan, 5.0)),
        (3.0, math.nan, 1, "team 1's fitness is nan"),
        (math.inf, 5.0, 0, "team 0's fitness is inf"),
        (3.0, math.nan, None, "team 1's fitness is nan"),
    ],
)
def test_only_the_judged_team_s_figure_is_read(raiders, guards, judged, expected):
    if isinstance(expected, str):
        with pytest.raises(ValueError, match=expected):
            team_fitness(report(raiders, guards), judged)
        return
    got = team_fitness(report(raiders, guards), judged)
    assert [math.isnan(v) for v in got] == [math.isnan(v) for v in expected]
    assert [v for v in got if not math.isnan(v)] == [v for v in expected if not math.isnan(v)]


def test_a_judged_figure_is_the_mean_over_the_trials():
    trials = report(1.0, 2.0)["trials"] + report(3.0, 6.0)["trials"]
    assert team_fitness({"trials": trials}, 1)[1] == 4.0


def test_a_team_s_objectives_are_its_own_means_over_the_trials():
    from gp.evaluation.encounters import team_objectives

    def trial(crashes, scored):
        raiders = {"crashes": crashes, "center_dist": 10.0, "target_dist": 20.0, "scored": scored}
        guards = {"crashes": 9, "center_dist": 1.0, "target_dist": 2.0, "scored": 7}
        return {"teams": [raiders, guards]}

    read = {"trials": [trial(1, 2), trial(3, 0)]}
    assert team_objectives(read, 0) == (2.0, 10.0, 20.0, 1.0)  # TEAM_OBJECTIVES' order
    assert team_objectives(read, 1) == (9.0, 1.0, 2.0, 7.0)
    read["trials"][1]["teams"][0]["center_dist"] = math.nan
    with pytest.raises(ValueError, match="team 0's center_dist is nan"):
        team_objectives(read, 0)
