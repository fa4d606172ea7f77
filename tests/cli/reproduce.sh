#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# tools/reproduce-ch4.sh (thesis Table XV): makes the ch4 runs, prints one table row per scenario whose
# figures agree with `recolab-cli best` and `recolab-cli stats` on the same databases, and resumes a run to
# more generations without changing what it had.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
command -v python3 >/dev/null || { echo "FAIL: python3 is needed" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-reproduce-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
script=$SRC/tools/reproduce-ch4.sh

# Generation 0 only (40 robots of 100 s each), two seeds, basic fitness to goal B.
table=$(bash "$script" "$WORK" --seeds "1 2" --scenarios "goal:B" --generations 0 --threads 2 --cli "$CLI" 2>/dev/null)
row=$(grep '^| goal:B |' <<<"$table") || fail "no goal:B row in: $table"
for s in 1 2; do [[ -s $WORK/ch4-goal-B-s$s.db ]] || fail "run database of seed $s missing"; done

# The row against the CLI's own readings: runs, best fitness (max over seeds), mean ± sd of the final best.
best() { "$CLI" best "$WORK/ch4-goal-B-s$1.db" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["fitness"])'; }
b1=$(best 1)
b2=$(best 2)
expected=$(python3 -c 'import statistics,sys; a=[float(x) for x in sys.argv[1:]]
print(f"{max(a):.2f} | {statistics.mean(a):.2f} ± {statistics.stdev(a):.2f} |")' "$b1" "$b2")
[[ $row == *"| goal:B | 2 | "* ]] || fail "run count: $row"
[[ $row == *"| $expected"* ]] || fail "row '$row' does not show best | mean ± sd = $expected"
reached=$(sqlite3 -readonly "$WORK/ch4-goal-B-s1.db" "SELECT COUNT(*) FROM robots WHERE reached_goal = 1")
[[ $reached == 0 ]] || fail "a random generation-0 robot reached goal B (unexpected for this seed)"
[[ $row == *"| 0 % (0/2) | never |"* ]] || fail "success column: $row"
echo "ok: table row agrees with recolab-cli best: $row"

# Asking for one more generation resumes seed 1; generation 0 is unchanged.
before=$("$CLI" stats "$WORK/ch4-goal-B-s1.db" --csv | sed -n 2p | cut -d, -f1-5)
bash "$script" "$WORK" --seeds "1" --scenarios "goal:B" --generations 1 --threads 2 --cli "$CLI" >/dev/null 2>&1
[[ $(sqlite3 -readonly "$WORK/ch4-goal-B-s1.db" "SELECT generation FROM run_state") == 1 ]] || fail "seed 1 not resumed"
after=$("$CLI" stats "$WORK/ch4-goal-B-s1.db" --csv | sed -n 2p | cut -d, -f1-5)
[[ $before == "$after" ]] || fail "generation 0 changed on resume: $before -> $after"
echo "ok: resumed to generation 1, generation 0 unchanged"
