#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# tools/study-report.py on a synthetic study directory (docs/studies.md): one factor with cells a and b, ten
# seeds each, goal A. Its report must show hand-computed statistics, the published figures beside the
# measured ones, valid figures and a robot picture; re-running must give the same files; an incomplete
# study must say so and a broken summary must be refused with the file's name.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
# Debian's python3 has matplotlib and scipy; a python3 earlier on PATH (pyenv, venv) may not.
PY=/usr/bin/python3
[[ -x $PY ]] || PY=python3
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-study-report-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
script=$SRC/tools/study-report.py
DIR=$WORK/study

if ! "$PY" -c 'import matplotlib, scipy' 2>/dev/null; then
  out=$("$PY" "$script" "$DIR" 2>&1) && fail "ran without matplotlib/scipy"
  [[ $out == *"python3-matplotlib and python3-scipy"* ]] || fail "no package hint: $out"
  echo "ok: without matplotlib/scipy the script says what to install (nothing else can be checked here)"
  exit 0
fi

# The synthetic study. Seed s (1..10), 16 generations (0..15):
#   cell a: every run reaches the goal, first in generation s + 2 (3..12); final best fitness 10 + s (11..20).
#   cell b: seeds 1..5 reach it, first in generation 2s (2, 4, 6, 8, 10); final best fitness s (1..10).
#   per-generation best = final·(g+1)/16, mean = best/2, sd = g/10, except cell a seed 7 generation 9: sd 4.25.
mkdir -p "$DIR/runs"
"$PY" - "$DIR" "$SRC/examples/spider.json" <<'PY'
import json, shutil, sys
directory, spider = sys.argv[1:3]
seeds = list(range(1, 11))
study = {
    "format": "recolab-study", "version": 1, "name": "synthetic",
    "description": "Two cells of one factor, for tests/cli/study-report.sh.",
    "base": {"preset": "default"}, "budget": {"generations": 15}, "seeds": seeds,
    "factors": [{"name": "variant", "pointer": "/ea/mu",
                 "levels": [{"label": "a", "value": 10}, {"label": "b", "value": 20}]}],
    "published": {"source": "made up for the test", "note": "Published numbers are invented.",
                  "cells": {"a": {"success": 0.9, "firstGeneration": 4, "lastGeneration": 11,
                                  "bestFitness": 21.5, "worstSd": 4, "finalBestMean": 15}}},
}
json.dump(study, open(f"{directory}/study.json", "w"), indent=2)
for cell, mu in (("a", 10), ("b", 20)):
    for s in seeds:
        run = f"{cell}-s{s}"
        final = 10 + s if cell == "a" else s
        first = s + 2 if cell == "a" else (2 * s if s <= 5 else None)
        gens = []
        for g in range(16):
            best = final * (g + 1) / 16
            sd = 4.25 if (cell, s, g) == ("a", 7, 9) else g / 10
            gens.append({"generation": g, "best": best, "mean": best / 2, "sd": sd, "worst": 0.0,
                         "diversity": 0.5, "evaluations": 10, "invalid": 0})
        summary = {
            "format": "recolab-study-run", "version": 1, "study": "synthetic", "cell": cell, "seed": s,
            "levels": {"variant": cell},
            "experiment": {"format": "recolab-experiment", "version": 1, "seed": s,
                           "ea": {"mu": mu, "lambda": 20, "generations": 15}, "sim": {"seconds": 30.0},
                           "arena": "open", "goal": "A", "fitness": {"name": "goal", "trials": 1},
                           "learning": {"enabled": False}},
            "recolab": "0.2.0", "physicsRevision": 6, "generations": gens,
            "success": first is not None, "firstGenerationToGoal": first,
            "finalBestReachedGoal": first is not None,
            "best": {"id": 100 + s, "born": 15, "fitness": final, "terms": [["goal", final]],
                     "reachedGoal": first is not None, "reachTime": -1, "fitnessBeforeLearning": None,
                     "robotFile": run + ".robot.json"},
            "wallSeconds": 60, "machine": {"host": "testhost", "cores": 4, "threads": 2},
            "finished": f"2025-01-{s:02d}T12:00:00Z",
        }
        json.dump(summary, open(f"{directory}/runs/{run}.json", "w"), indent=2)
        shutil.copy(spider, f"{directory}/runs/{run}.robot.json")
PY

"$PY" "$script" "$DIR" --cli "$CLI" > /dev/null || fail "the script failed on a complete study"
report=$DIR/report.md
[[ -s $report ]] || fail "no report.md"
row() { grep "^| $1 | " "$report" | head -1; }
has() { grep -qF -- "$1" "$report" || fail "report.md lacks '$1'"; }

# Set-up, from the study file and the summaries.
has "# Study: synthetic"
has "All 20 runs finished"
has "| total wall time | 1200 s (0:20:00) |"          # 20 runs × 60 s
has "| finished | 2025-01-01T12:00:00Z to 2025-01-10T12:00:00Z |"
has "testhost (4 cores, 2 threads)"
echo "ok: set-up and budget"

# Clopper–Pearson 95 %: for 5/10 the interval is [B(0.025; 5, 6), B(0.975; 6, 5)] = 18.7 %–81.3 % (the
# tabulated exact interval); for 10/10 it is [0.025^(1/10), 1] = [0.6915, 1] = 69.2 %–100 %.
# First generation to goal: a: 3..12 → median (7+8)/2 = 7.5, min 3, max 12; b: 2,4,6,8,10 → 6 (2–10).
# Final best: a = 11..20: mean 15.5, sd = √(Σ(x−15.5)²/9) = √(82.5/9) = 3.03 (Σ over 1..10 of (x−5.5)² =
# 10·99/12 = 82.5); best 20. b = 1..10: 5.50 ± 3.03; best 10. Worst sd: a 4.25, b 15/10 = 1.50.
ra=$(row a) rb=$(row b)
[[ $ra == "| a | 10 | 10/10 (100 %, 95 % CI 69.2–100 %) | 7.5 (3–12) | 20.00 | 15.50 ± 3.03 | 4.25 |" ]] ||
  fail "row a: $ra"
[[ $rb == "| b | 10 | 5/10 (50 %, 95 % CI 18.7–81.3 %) | 6 (2–10) | 10.00 | 5.50 ± 3.03 | 1.50 |" ]] ||
  fail "row b: $rb"
echo "ok: results rows: $ra / $rb"

# Fisher's exact test, 10/10 vs 5/10: the 15 successes and 5 failures are fixed; P(a has all 10 successes) =
# C(15,10)·C(5,0)/C(20,10) = 3003/184756 = 0.01625, and the only table as extreme on the other side (b all
# 10, a 5) has the same probability: two-sided p = 2·3003/184756 = 0.0325.
# Mann–Whitney U: every a (11..20) beats every b (1..10), U = 100, no ties, exact two-sided p =
# 2/C(20,10) = 2/184756 = 1.08e-05.
stats=$(grep "^| variant | a vs b |" "$report") || fail "no a vs b statistics row"
[[ $stats == *"| 10/10 vs 5/10 | 0.0325 |"* ]] || fail "Fisher p: $stats"
[[ $stats == *"| 1.08e-05 |" ]] || fail "Mann–Whitney p: $stats"
has "Fisher's exact test"
has "Mann–Whitney U test"
echo "ok: statistics: $stats"

# Published beside measured: success 100 % vs 90 %; first/last generation to goal 3/12 vs 4/11;
# best fitness 20.00 vs 21.5; worst sd 4.25 vs 4; final best mean 15.50 vs 15.
has "made up for the test"
has "Published numbers are invented."
for expect in "| a | success | 100 % | 90 % |" "| a | firstGeneration | 3 | 4 |" "| a | lastGeneration | 12 | 11 |" \
              "| a | bestFitness | 20.00 | 21.5 |" "| a | worstSd | 4.25 | 4 |" "| a | finalBestMean | 15.50 | 15 |"; do
  has "$expect"
done
echo "ok: published side by side"

# Figures: embedded, and valid files.
for f in fitness success first-goal; do
  has "](figures/$f.svg)"
done
has "](figures/robots/a.png)"
"$PY" - "$DIR/figures" <<'PY' || fail "a figure is missing or invalid"
import sys, xml.etree.ElementTree as ET
import matplotlib.pyplot as plt, numpy as np
figures = sys.argv[1]
for name in ("fitness", "success", "first-goal"):
    assert open(f"{figures}/{name}.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n", name
    ET.parse(f"{figures}/{name}.svg")
for cell in ("a", "b"):
    image = plt.imread(f"{figures}/robots/{cell}.png")
    colours = np.unique(image.reshape(-1, image.shape[-1]), axis=0)
    assert len(colours) > 10, (cell, len(colours))
PY
echo "ok: figures are valid PNG and SVG; the robot pictures are not blank"

# Re-running gives the same files.
cp "$report" "$WORK/report1.md"
cp "$DIR/figures/fitness.svg" "$WORK/fitness1.svg"
cp "$DIR/figures/fitness.png" "$WORK/fitness1.png"
"$PY" "$script" "$DIR" --cli "$CLI" > /dev/null || fail "second run failed"
cmp -s "$report" "$WORK/report1.md" || fail "report.md differs on re-run: $(diff "$WORK/report1.md" "$report" | head -5)"
cmp -s "$DIR/figures/fitness.svg" "$WORK/fitness1.svg" || fail "fitness.svg differs on re-run"
cmp -s "$DIR/figures/fitness.png" "$WORK/fitness1.png" || fail "fitness.png differs on re-run"
echo "ok: re-running gives byte-identical report.md, fitness.svg and fitness.png"

# Without recolab-cli the pictures are skipped, and the report says why (unless one is installed system-wide).
if ! PATH=/usr/bin:/bin command -v recolab-cli > /dev/null; then
  PATH=/usr/bin:/bin "$PY" "$script" "$DIR" > /dev/null || fail "the script failed without --cli"
  has "Robot pictures skipped"
  [[ ! -e $DIR/figures/robots/a.png ]] || fail "a stale robot picture was left"
  echo "ok: without recolab-cli the robot pictures are skipped"
fi

# An incomplete study: b-s10 (an unsuccessful run) has no summary; b is then 5/9.
rm "$DIR/runs/b-s10.json"
"$PY" "$script" "$DIR" > /dev/null || fail "the script failed on an incomplete study"
has "19 of 20 runs finished; cell b is incomplete"
[[ $(row b) == "| b | 9 of 10 | 5/9 (55.6 %, "* ]] || fail "incomplete row b: $(row b)"
echo "ok: incomplete study: $(grep -o '19 of 20 runs finished[^*]*' "$report")"

# A broken summary: exit 1, one line naming the file.
"$PY" - "$DIR/runs/a-s1.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); del s["generations"]; json.dump(s, open(sys.argv[1], "w"))
PY
status=0
out=$("$PY" "$script" "$DIR" 2>&1) || status=$?
[[ $status == 1 ]] || fail "broken summary: exit status $status, output: $out"
[[ $out == "study-report: $DIR/runs/a-s1.json: "*generations* ]] || fail "broken summary message: $out"
[[ $(wc -l <<<"$out") == 1 ]] || fail "broken summary: more than one line: $out"
echo "ok: broken summary refused: $out"
echo "study-report.sh: tools/study-report.py agrees with the hand computations"
