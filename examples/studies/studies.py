"""The studies of docs/experiments/: what each flies, arm by arm.

An arm is a ``gp multirun`` of RUNS runs (seeds 4357 … 4357 + RUNS − 1) with the study
preset and the arm's own options; every study has the thesis's default as its first arm
(the same runs in every study: made once, then reused). Each run's best is judged on
100 fresh trials (its summary.json's validated fitness, or re-flown under the study's
flight for noise), and each arm's best of those goes into one ``gp compare`` with the
two hand-coded controllers at maximum speed 1.0.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Scale:
    """How much each study flies: its arms' runs and the gp compare's trials."""

    runs: int
    preset: tuple[str, ...]  # every arm's gp multirun options, before its own
    compare: tuple[str, ...] = ()  # gp compare options beside the configurations file's
    last: tuple[str, ...] = ()  # every arm's gp multirun options after its own (they win)


# the thesis's size (issue 34): test 5's 350 × 2,100 evaluations × 5 trials on T0 and the
# baseline, 10 seeds an arm, each run judged by its champion on 100 fresh trials, chosen on
# 50 (as the search study's: its thesis-test5 runs are the default arm)
FULL = Scale(10, ("--preset", "thesis-test5", "--set", "champion_trials=50"))
# run_study.py --smoke: a second or two a run, to try the script (its numbers mean nothing);
# after the arm's own options, so that an island arm's populations shrink too (4 × 6 ≤ 60)
SMOKE = Scale(
    2,
    ("--preset", "quick"),
    ("--trials", "3"),
    ("--population", "6", "--evaluations", "60", "--trials", "1", "--set", "time=8",
     "--set", "validation_trials=3"),
)  # fmt: skip
NOISE = "sensor_noise=0.05, actuator_noise=0.05"  # docs/model.md §5's example level
# docs/model.md §5's point mass: thrust-to-weight 2 (the default) and 1.2, wind 1 m/s with gusts
POINT_MASS = "dynamics=point-mass"
LOW_THRUST = "max_thrust=11.772"  # 1.2 × m·g
WIND = "wind_x=1.0, gust_sigma=0.5"
# the heterogeneous study: roles 15/5, role 1 slower with a longer sensor (docs/model.md §9)
ROLES = "roles=15/5"
KINDS = "role_max_speed=2.0/1.0, role_sensor_radius=8.0/12.0"
TWO_TREES = ("--set", "trees=2", "--set", "roles=15,5")


@dataclass(frozen=True)
class Arm:
    name: str  # its multirun directory runs/studies/NAME and its label in gp compare
    what: str
    options: tuple[str, ...] = ()  # gp multirun options beside PRESET

    def command(self, runs: int, workers: int, out: Path, scale: Scale) -> list[str]:
        return ["gp", "multirun", "--runs", str(runs), *scale.preset, *self.options,
                *scale.last, "--workers", str(workers), "--out", str(out)]  # fmt: skip


@dataclass(frozen=True)
class Flight:
    """The trials a study judges its controllers on: a gp compare configuration."""

    name: str
    settings: str = ""  # simulate --set NAME=VALUE, comma-separated; "" for the thesis's
    map: str = ""  # the map flown, with its default time; "" for the runs' own


@dataclass(frozen=True)
class Study:
    name: str
    question: str
    arms: tuple[Arm, ...]
    flights: tuple[Flight, ...] = (Flight("baseline-20"),)
    judged_on: str = "baseline-20"  # the flight that ranks the runs' bests
    pictures: bool = False  # each arm's best flight drawn (simulate --render) on judged_on
    fronts: bool = False  # each run also judged by its final front's hypervolume (fronts.py)

    @property
    def configs(self) -> Path:
        return HERE / f"{self.name}.toml" if len(self.flights) > 1 else HERE / "baseline.toml"


def _islands(islands: int, size: int, every: int) -> Arm:
    """An island arm: ``islands`` of ``size`` (about 350 in all, as one population), each
    island's best 2 to the next every ``every`` children (docs/model.md §9)."""
    return Arm(
        f"islands-{islands}x{size}-m{every}",
        f"{islands} islands of {size}, 2 migrants every {every} children",
        ("--population", str(size), "--set", f"islands={islands}",
         "--set", f"migration_interval={every}", "--set", "migrants=2"),
    )  # fmt: skip


DEFAULT = Arm("default", "the thesis's defaults: T0, fitness tournament of 7, one population")

STUDIES = {
    s.name: s
    for s in (
        Study(
            "noise",
            "Does evolving under sensor and actuator noise give controllers that fly better "
            "on noisy trials (and what does it cost on clean ones)?",
            (
                DEFAULT,
                Arm(
                    "noisy",
                    f"evolved on noisy trials: {NOISE}",
                    ("--set", f"simulate_settings={NOISE}"),
                ),
            ),
            (Flight("baseline-20"), Flight("baseline-20-noisy", NOISE)),
            judged_on="baseline-20-noisy",
        ),
        Study(
            "conditional",
            "Does conditional control, ifLess(a, b, c, d) added to F, evolve better controllers?",
            (
                DEFAULT,
                Arm(
                    "conditional",
                    "primitive set conditional: F ∪ {ifLess}, T0",
                    ("--set", "primitive_set=conditional"),
                ),
            ),
        ),
        Study(
            "bloat",
            "Do lexicographic parsimony pressure or a size limit keep the trees smaller, and "
            "at what cost in fitness?",
            (
                DEFAULT,
                Arm("parsimony", "lexicographic parsimony tournament", ("--set", "parsimony=true")),
                Arm(
                    "max-size-40",
                    "children above 40 nodes replaced by their parent",
                    ("--set", "max_size=40"),
                ),
            ),
        ),  # fmt: skip
        Study(
            "nsga2",
            "Does NSGA-II selection over (crashes, C, D, targets reached) find controllers "
            "that fly better than selection on the scalar fitness?",
            (
                DEFAULT,
                Arm(
                    "nsga2",
                    "steady-state NSGA-II over the four objectives",
                    ("--set", "selection=nsga2"),
                ),
            ),
            fronts=True,
        ),
        Study(
            "physics",
            "Does a controller evolved in the kinematic world still fly as a point mass with "
            "limited thrust and wind, and does evolving in that world close the gap?",
            (
                DEFAULT,
                Arm(
                    "point-mass-wind",
                    f"evolved as point masses in wind: {POINT_MASS}, {WIND}",
                    ("--set", f"simulate_settings={POINT_MASS}, {WIND}"),
                ),
            ),
            (
                Flight("baseline-20"),
                Flight("point-mass", POINT_MASS),
                Flight("point-mass-low-thrust", f"{POINT_MASS}, {LOW_THRUST}"),
                Flight("point-mass-wind", f"{POINT_MASS}, {WIND}"),
                Flight("point-mass-low-thrust-wind", f"{POINT_MASS}, {LOW_THRUST}, {WIND}"),
            ),
            judged_on="point-mass-wind",
        ),
        Study(
            "heterogeneous",
            "Do individuals of two trees, one for each of two roles (15 and 5 vehicles), fly "
            "better than one program for all, with the same vehicles and with role 1 slower "
            "and of a longer sensor?",
            (
                DEFAULT,
                Arm("two-trees", "2 trees, roles 15/5, the same vehicles", TWO_TREES),
                Arm(
                    "one-tree-kinds",
                    f"1 tree flown by roles 15/5 of two kinds: {KINDS}",
                    ("--set", "roles=15,5", "--set", f"simulate_settings={KINDS}"),
                ),
                Arm(
                    "two-trees-kinds",
                    f"2 trees, roles 15/5 of two kinds: {KINDS}",
                    (*TWO_TREES, "--set", f"simulate_settings={KINDS}"),
                ),
            ),
            (
                Flight("baseline-20", ROLES),
                Flight("baseline-20-kinds", f"{ROLES}, {KINDS}"),
                Flight("map3-20", ROLES, "map3"),
                Flight("map3-20-kinds", f"{ROLES}, {KINDS}", "map3"),
            ),
            judged_on="baseline-20-kinds",
            pictures=True,
        ),
        Study(
            "islands",
            "Do islands (2 of 175 or 4 of 88, ring migration of 2 every 100 or 500 children) "
            "do better than one population of 350 (the same 2,100 evaluations)?",
            (
                DEFAULT,
                *(
                    _islands(i, size, every)
                    for i, size in ((2, 175), (4, 88))
                    for every in (100, 500)
                ),
            ),
        ),  # fmt: skip
    )
}


def judged_module(run: Path) -> Path:
    """What a study flies of a run: its champion (docs/model.md §9), else (a run made
    before champions) its best of run."""
    champion = run / "champion.py"
    return champion if champion.is_file() else run / "best.py"


def judged_fitness(summary: dict) -> float:
    """A run's figure on its validation trials: its champion's, else its best of run's."""
    if summary.get("champion_fitness") is not None:
        return float(summary["champion_fitness"])
    return float(summary["validated_fitness"])
