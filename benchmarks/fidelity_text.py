"""The prose of docs/fidelity.md around the tables benchmarks/fidelity.py measures.

Every number in the prose is computed from the same run, so the report stays true when it
is regenerated; the reasons given are the model's, measured by the sensitivity table.
"""

from __future__ import annotations

import statistics

CONTROLLERS = ("handcoded", "handcoded-unit")
CHECKED = ("targets_reached", "crashes", "target_dist", "center_dist")
NAMES = {
    "targets_reached": "targets",
    "crashes": "crashes",
    "target_dist": "D",
    "center_dist": "C",
}


def ratios(cells, thesis, controller: str, measure: str) -> list[float]:
    return [
        statistics.mean(cells[name][controller][measure]) / thesis[name][measure]["mean"]
        for name in thesis
    ]


def _span(values: list[float]) -> str:
    return f"{min(values):.2f}–{max(values):.2f}"


def verdicts(cells, thesis) -> list[str]:
    lines = ["| controller | " + " | ".join(NAMES[m] for m in CHECKED) + " |"]
    lines.append("|---|" + "---|" * len(CHECKED))
    for c in CONTROLLERS:
        row = []
        for m in CHECKED:
            r = ratios(cells, thesis, c, m)
            within = sum(abs(x - 1) <= 0.25 for x in r)
            row.append(f"{within} of {len(r)} (ratios {_span(r)})")
        lines.append(f"| {c} | " + " | ".join(row) + " |")
    return lines


def _reading_ratio(readings, thesis, controller, label, measure) -> list[float]:
    configs = dict.fromkeys(name for name, _, _ in readings)  # the readings' configurations
    return [
        statistics.mean(readings[(name, controller, label)][measure])
        / thesis[name][measure]["mean"]
        for name in configs
    ]


def render(tables, cells, sensitivity, readings, straight, thesis, trials) -> str:
    r = {(c, m): _span(ratios(cells, thesis, c, m)) for c in CONTROLLERS for m in CHECKED}
    base, substeps, both, breve = sensitivity.values()
    mean = statistics.mean
    earlier = "the earlier model: capped-acceleration and toward"
    crash_now = _span(ratios(cells, thesis, "handcoded", "crashes"))
    crash_before = _span(_reading_ratio(readings, thesis, "handcoded", earlier, "crashes"))
    d_ours = {
        name: mean(cells[name]["handcoded"]["target_dist"]) for name in ("baseline-20", "map2-20")
    }
    d_straight = {name: straight[name] for name in ("baseline-20", "map2-20")}
    d_thesis = {name: thesis[name]["target_dist"]["mean"] for name in ("baseline-20", "map2-20")}
    out = f"""# Fidelity: our world against the thesis's

The thesis published, for its hand-coded controller, 100-trial figures on its five
comparison configurations (its Table 3 and Appendix F; `benchmarks/reference/
thesis-handcoded.toml`). This report flies our two readings of that controller
(docs/model.md §8) in our model at the thesis's maximum speed 1.0,
{trials} trials per configuration (seeds 0 … {trials - 1}), and puts our figures beside
the thesis's: where they agree, the model is the thesis's world; where they do not, this
says by how much and, where it is known, why. Nothing here was tuned to the thesis's
figures: every option below is at the value docs/model.md gives and justifies, and each
reading of the thesis's text is at its printed form unless said otherwise.

Regenerate with `make fidelity` (`.venv/bin/python benchmarks/fidelity.py`; a few minutes
on the project's 2-core machine).

## Summary

Within 25 % of the thesis's mean, configurations out of five:

{chr(10).join(verdicts(cells, thesis))}

- **`handcoded`** (equation 27 written literally) crashes {crash_now} times as often as
  the thesis's hand-coded controller on the model's printed readings, against
  {crash_before} on the three configurations of 20 vehicles with the earlier model's
  readings (capped acceleration, centring toward the others: the readings table below).
  It reaches {r["handcoded", "targets_reached"]} of the thesis's targets and keeps
  {r["handcoded", "center_dist"]} of its distance to the swarm's centre C.
- **`handcoded-unit`** (Breve's demonstration's reading: each urge of unit length)
  crashes {r["handcoded-unit", "crashes"]} times as often as the thesis's, reaches
  {r["handcoded-unit", "targets_reached"]} of its targets, and keeps
  {r["handcoded-unit", "center_dist"]} of its C.
- **D**, the distance to target, is {r["handcoded", "target_dist"]} (literal) and
  {r["handcoded-unit", "target_dist"]} (unit) of the thesis's: below the thesis's on
  every configuration (the last section).
- **Fitness** is not a measure to hold to the thesis's: it multiplies the crash penalty,
  which depends on *when* vehicles crash, by the share of targets missed; both differ
  (the crash section).

## The readings of the thesis's text

Three rules of the model follow what the thesis prints, each with the earlier reading kept
as an option (docs/model.md): ζ as equation 15 (the desired velocity constrained, then an
acceleration 2 (v2 − v0) toward it; `zeta`), flock centring as equation 13 prints it (from
the far neighbours toward the vehicle; `center_sign`), and C and D averaged over the live
vehicles (`tally_over`; `all` counts a crashed vehicle as 0). Each row changes one reading
of the model; the last is the earlier model. Ratios to the thesis's means in brackets.
(`obstacle_sense` is not flown here: neither hand-coded controller senses obstacles.)

{chr(10).join(tables["readings"])}
## Each configuration

Means over the trials with the model's readings; "ratio" is ours over the thesis's; ✓
marks a measure within 25 %.

{chr(10).join(tables["comparison"])}
## Crashes: causes and times

Mean crashes per trial by cause, and their mean time. The thesis gives no crash times; its
own means imply one: with F ≈ (C + D + CP)·(nG − R)/(nG + 1), its mean F, C, D and R give
its mean crash penalty CP, and at β = 0.1 (CP = β·L·Σ(T − t)/0.05) its mean crashes must
have come at the time in the second-last column. The last column is the β that would put
the thesis's crashes at our mean crash time. (Means of products are not products of means:
the implied time is a rough figure, the thesis's fitness ranges from 0 to several times
its mean. A negative implied time says that at β = 0.1 even crashes at the start would not
cost what the thesis's means imply: its β was larger.)

{chr(10).join(tables["crashes"])}

With ζ as equation 15 a vehicle turns at most about 0.5 rad per time unit. The literal
controller's target term, much the largest urge, turns every vehicle toward its target at
that rate from the start, and its crashes are mostly between vehicles near the targets. The
unit reading's urges are of equal length and point every way, so a vehicle that starts low
in the start cube (which touches the ground on the baseline) and heading down pulls out of
its dive too slowly: most of its crashes are on the ground, early.

## How the figures move with the contact model

`handcoded-unit` on baseline-20, one option changed at a time:

{chr(10).join(tables["sensitivity"])}

- Testing contact at Breve's 10 integration steps per control step instead of once at its
  end changes the crashes by {mean(substeps["crashes"]) - mean(base["crashes"]):+.2f} a
  trial.
- Crashing both vehicles of a touching pair adds
  {mean(both["crashes"]) - mean(base["crashes"]):+.2f} crashes a trial; Breve's own cone
  shape (its tip h ahead of the position, not h/2) adds
  {mean(breve["crashes"]) - mean(base["crashes"]):+.2f}. Both readings are options; the
  defaults follow Breve's collision handling and the thesis's description of the cone.

## D, the distance to target

A vehicle that flew the path as a point — straight at speed 1 from the start to each
target in turn, turning to the next once within its radius, and holding at the last one's
radius — scores D = {d_straight["baseline-20"]:,.0f} on the baseline and
{d_straight["map2-20"]:,.0f} on map2 (`straight_line_target_distance` in
benchmarks/fidelity.py). No swarm that reaches its targets can score much less. The
literal controller scores {d_ours["baseline-20"] / d_straight["baseline-20"]:.2f} and
{d_ours["map2-20"] / d_straight["map2-20"]:.2f} times that; the thesis's figures are
{d_thesis["baseline-20"] / d_straight["baseline-20"]:.2f} and
{d_thesis["map2-20"] / d_straight["map2-20"]:.2f} times it, on both maps about the factor
5/3 that accumulating every 0.03 time units instead of every 0.05 would give.

That is an observation, not a choice of the model's sums: the thesis gives no sampling
interval; accumulating once per 0.05 time units (one Breve iteration at its default step)
is our choice, and the factor is what a finer one would give. Slower vehicles are ruled out
by the thesis's own targets reached: on map2 the third target lies at least about 105
units of flight from the start, more than 0.6 × 160 = 96, yet the thesis reports 57.16 of
80 pairs reached (at most 77), so its vehicles covered ground at its stated speed.
"""
    return out
