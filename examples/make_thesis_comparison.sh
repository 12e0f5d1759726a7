#!/usr/bin/env bash
# Regenerate examples/thesis-comparison/: evolve one controller with each of this project's
# thesis-test5 (T0) and thesis-test6 (T1) presets, then compare both with the two readings
# of the hand-coded controller (literal and with unit urges) on the thesis's five
# configurations, 100 trials each (docs/model.md §8 and §10).
#
#   examples/make_thesis_comparison.sh            # evolve (or reuse) and compare
#   WORKERS=2 SEED=4357 examples/make_thesis_comparison.sh
#
# A finished run in runs/thesis-test5 or runs/thesis-test6 is reused; an unfinished one is
# resumed. Each full run takes minutes; the comparison (2,000 trials) a few more.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=.venv/bin
WORKERS=${WORKERS:-2}
SEED=${SEED:-4357}
OUT=examples/thesis-comparison

evolve() {  # evolve PRESET: runs/PRESET, reused when finished, resumed when started
    local run=runs/$1
    if [[ -f $run/summary.json ]]; then
        echo "reusing $run" >&2
    elif [[ -f $run/checkpoint.json ]]; then
        "$BIN/gp" evolve --resume "$run" --workers "$WORKERS"
    else
        "$BIN/gp" evolve --preset "$1" --seed "$SEED" --workers "$WORKERS" --out "$run"
    fi
}

evolve thesis-test5
evolve thesis-test6
mkdir -p "$OUT"
cp runs/thesis-test5/best.sexpr "$OUT/test5.sexpr"
cp runs/thesis-test5/summary.json "$OUT/test5-summary.json"
cp runs/thesis-test6/best.sexpr "$OUT/test6.sexpr"
cp runs/thesis-test6/summary.json "$OUT/test6-summary.json"
# gp compare refuses to write into an existing directory (--force replaces one, and this
# one holds the inputs and a README): compare into runs/, then copy the results beside them.
# the hand-coded at the thesis's maximum speed 1.0 (the configurations' own) and at the
# evolved controllers' 2.0 beside it (issue 34: no comparison at unequal speeds alone)
"$BIN/gp" compare handcoded handcoded-unit handcoded handcoded-unit "$OUT/test5.sexpr" \
    "$OUT/test6.sexpr" --label handcoded --label handcoded-unit --label handcoded-2.0 \
    --label handcoded-unit-2.0 --label test5 --label test6 --max-speed handcoded-2.0=2.0 \
    --max-speed handcoded-unit-2.0=2.0 --configs thesis --workers "$WORKERS" \
    --out runs/thesis-comparison --force
rm -rf "$OUT/controllers"
cp -r runs/thesis-comparison/. "$OUT/"
rm -f "$OUT/.lock" "$OUT/.comparison"  # runs/thesis-comparison's own, not the example's
