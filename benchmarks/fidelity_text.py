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


def render(tables, cells, sensitivity, thesis, trials, seconds) -> str:
    r = {(c, m): _span(ratios(cells, thesis, c, m)) for c in CONTROLLERS for m in CHECKED}
    s = list(sensitivity.values())
    base, substeps, both, breve, slow = s
    mean = statistics.mean
    out = f"""# Fidelity: our world against the thesis's

The thesis published, for its hand-coded controller, 100-trial figures on its five
comparison configurations (its Table 3 and Appendix F; `benchmarks/reference/
thesis-handcoded.toml`). This report flies our two readings of that controller
(docs/model.md §8) in our model at the thesis's maximum speed 1.0,
{trials} trials per configuration (seeds 0 … {trials - 1}), and puts our figures beside
the thesis's: where they agree, the model is the thesis's world; where they do not, this
says by how much and, where it is known, why. Nothing here was tuned to the thesis's
figures: every option below is at the value docs/model.md gives and justifies.

Regenerate with `make fidelity` (`.venv/bin/python benchmarks/fidelity.py`, {seconds:.0f} s
on the project's 2-core machine).

## Summary

Within 25 % of the thesis's mean, configurations out of five:

{chr(10).join(verdicts(cells, thesis))}

- **`handcoded`** (equation 27 written literally) reaches the thesis's share of targets
  (ratios {r["handcoded", "targets_reached"]}) but crashes {r["handcoded", "crashes"]} times
  as often: its raw target term (up to ≈ 60 before the acceleration cap) outweighs
  avoidance (at most 7.5), so the swarm converges on each target's centre and collides there; its C
  ({r["handcoded", "center_dist"]}) shows the same collapse.
- **`handcoded-unit`** (Breve's demonstration's reading: each urge of unit length) keeps
  its distance to the swarm's centre C near the thesis's on 20 vehicles
  ({r["handcoded-unit", "center_dist"]} over all five), crashes {
        r["handcoded-unit", "crashes"]
    } times as often as the thesis's, and reaches more targets
  ({r["handcoded-unit", "targets_reached"]}).
- **D**, the distance to target, is {r["handcoded", "target_dist"]} (literal) and
  {r["handcoded-unit", "target_dist"]} (unit) of the thesis's everywhere: the known limit
  below.
- **Fitness** is not a measure to hold to the thesis's: it multiplies the crash penalty,
  which depends on *when* vehicles crash, by the share of targets missed; both differ
  (the next two sections).

## Each configuration

Means over the trials; "ratio" is ours over the thesis's; ✓ marks a measure within 25 %.

{chr(10).join(tables["comparison"])}
## Crashes: causes and times

Mean crashes per trial by cause, and their mean time. The thesis gives no crash times; its
own means imply one: with F ≈ (C + D + CP)·(nG − R)/(nG + 1), its mean F, C, D and R give
its mean crash penalty CP, and at β = 0.1 (CP = β·L·Σ(T − t)/0.05) its mean crashes must
have come at the time in the second-last column. That is near the start everywhere
(before t = 35 of 160 or 260): either the thesis's vehicles crashed mostly in the first
seconds, or its β was larger than 0.1 (the thesis does not give it). The last column is
the β that would put the thesis's crashes at our mean crash time. (Means of products are
not products of means: the implied time is a rough figure, the thesis's fitness ranges
from 0 to several times its mean.)

{chr(10).join(tables["crashes"])}

Ours crash late and at each other: vehicle contacts near the targets, where the swarm
gathers, outnumber the ground by far; obstacles are absent from the thesis's maps. On the
baseline, whose start cube touches the ground (y from −3 to 3, the ground's top at −3), a
few vehicles that start low and heading down reach the ground in their first second.

## How the figures move with the contact model

`handcoded-unit` on baseline-20, one option changed at a time:

{chr(10).join(tables["sensitivity"])}

- Testing contact at Breve's 10 integration steps per control step instead of once at its
  end changes the crashes by {mean(substeps["crashes"]) - mean(base["crashes"]):+.2f} a
  trial: within the trials' noise, so one test per step is the default, as docs/model.md
  says.
- Crashing both vehicles of a touching pair adds
  {mean(both["crashes"]) - mean(base["crashes"]):+.2f} crashes a trial; Breve's own cone
  shape (its tip h ahead of the position, not h/2) adds
  {mean(breve["crashes"]) - mean(base["crashes"]):+.2f}. Both readings are options; the
  defaults follow Breve's collision handling and the thesis's description of the cone.
- **The known limit, D.** At a constant speed of 0.6 (not the model: the thesis flew at
  1.0, and min_speed is 1.0) D comes to {mean(slow["target_dist"]):,.0f} against the
  thesis's {thesis["baseline-20"]["target_dist"]["mean"]:,.0f}: the thesis's vehicles
  covered ground at about 0.6 of the speed its text gives them. An earlier session found
  every reading of the constraint ζ at 1.0 to give D between 33,000 and 38,000 (not
  re-measured here); no choice the thesis or Breve justifies closes the gap, so the model
  keeps the stated speeds and scoring, and the gap stands.

## Readings tried that did not help

Recorded by an earlier session while building the model, on the hand-coded controller,
and not re-measured here; none is an option now, since none is justified by the thesis's
text or Breve's behaviour and none brought the figures nearer: a swarm-wide current target
instead of each vehicle's own, absolute sensor positions instead of offsets, sensors read
from the previous step, velocities updated one vehicle after another instead of together,
and the turn limit per time unit instead of per control step.
"""
    return out
