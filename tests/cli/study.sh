#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli study, end to end: a small study (2 cells x 3 seeds) whose summaries must agree with the run
# databases as `stats`, `best` and SQLite read them; a study stopped by SIGINT and continued gives the same
# summaries as one never stopped; a study continued from its summaries alone ("another machine") keeps them
# and recomputes a lost run identically; a changed study is refused naming the run and the field; a raised
# generation budget extends the runs without changing what they had; a study begun with an earlier physics
# revision is continued with that revision (its new runs too), one of two revisions or of one no longer
# computed is refused; `study report` reports the study.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" study  # CLI, SRC, WORK (the working directory), fail
PY=python3
[[ -x /usr/bin/python3 ]] && PY=/usr/bin/python3
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }

# Cell "near": basic goal fitness to a goal 0.45 m from the start, which RoboGen's walking starfish (seeded
# into the first population) reaches in about 2 s. Cell "far": A* fitness to goal B. mu = lambda = 4.
starfish=$SRC/tests/data/robogen/walkingStarfish/robot.json
write_study() {  # GENERATIONS MU FILE
  cat > "$3" <<EOF
{"format": "recolab-study", "version": 1, "name": "cli-test",
 "description": "tests/cli/study.sh",
 "base": {"preset": "ch4"},
 "budget": {"generations": $1, "evaluationSeconds": 4},
 "seeds": [1, 2, 3],
 "factors": [
   {"name": "goal", "levels": [
     {"label": "near", "set": {"/goal": "-0.4,-0.2", "/arena": "open", "/fitness/name": "goal",
                               "/seedRobots": ["$starfish"]}},
     {"label": "far", "set": {"/goal": "B"}}]},
   {"name": "pop", "levels": [{"label": "p$2", "set": {"/ea/mu": $2, "/ea/lambda": $2}}]}
 ],
 "published": {"source": "made up for the test", "cells": {"near-p$2": {"success": 1.0}}}}
EOF
}
write_study 2 4 study.json
runs="near-p4-s1 near-p4-s2 near-p4-s3 far-p4-s1 far-p4-s2 far-p4-s3"

# --- an uninterrupted study --------------------------------------------------------------------------
"$CLI" study study.json -o whole --list > list.txt
grep -q "0 of 6 runs done; 72 of 72 evaluations left" list.txt || fail "--list before: $(cat list.txt)"
grep -q "to do  *no generation yet of [0-9]*, 0/12 evaluations" list.txt || fail "--list of a run not begun: $(cat list.txt)"
"$CLI" study study.json -o whole --threads 2 > whole.log
for r in $runs; do
  [[ -s whole/runs/$r.json && -s whole/runs/$r.robot.json && -s whole/databases/$r.db ]] || fail "run $r: files missing"
done
[[ $(grep -c '^run ' whole.log) == 6 ]] || fail "expected a line per run: $(cat whole.log)"
"$CLI" study study.json -o whole --list | grep -q "6 of 6 runs done; 0 of 72 evaluations left" || fail "--list after"
echo "ok: 6 runs, a summary, a robot and a database each"

# --- one cell at a time ------------------------------------------------------------------------------
"$CLI" study study.json -o onecell --cell far-p4 --threads 2 > onecell.log
for r in far-p4-s1 far-p4-s2 far-p4-s3; do
  [[ -s onecell/runs/$r.json ]] || fail "--cell far-p4: run $r has no summary"
done
[[ ! -e onecell/runs/near-p4-s1.json && ! -e onecell/databases/near-p4-s1.db ]] || fail "--cell far-p4 ran another cell"
"$CLI" study study.json -o onecell --list > onecell-list.txt
grep -q "3 of 6 runs done" onecell-list.txt || fail "--list after --cell: $(cat onecell-list.txt)"
"$CLI" best onecell/databases/far-p4-s2.db --json > a.json
"$CLI" best whole/databases/far-p4-s2.db --json > b.json
cmp -s a.json b.json || fail "--cell: a run differs from the same run of the whole study"
if "$CLI" study study.json -o onecell --cell far > err.txt 2>&1; then fail "--cell far (no such cell) was accepted"; fi
grep -q "has no cell 'far' (its cells: near-p4, far-p4)" err.txt || fail "--cell far: $(cat err.txt)"
echo "ok: --cell runs one cell's runs, identical to the whole study's, and names the cells of a typo"

# --- a run another process is writing is left to it ------------------------------------------------------
# Another process (here a stand-in that holds the run's writer lock, as RunStore does, with a description)
# writes near-p4-s2: the study runs the other five and says which it left; run again once that process has
# gone, it does the sixth, identical to the whole study's.
mkdir -p shared/databases
echo "PID 4242: recolab-cli study study.json -o shared" > shared/databases/near-p4-s2.db.lock
"$PY" -c 'import fcntl, sys, time
f = open(sys.argv[1], "a"); fcntl.flock(f, fcntl.LOCK_EX); open(sys.argv[2], "w").close(); time.sleep(600)' \
  shared/databases/near-p4-s2.db.lock locked &
holder=$!
for _ in $(seq 100); do [[ -e locked ]] && break; sleep 0.1; done
[[ -e locked ]] || fail "the stand-in writer did not take the lock"
"$CLI" study study.json -o shared --threads 2 --progress lines > shared.log
grep -q "^run near-p4-s2: left to the process writing it (PID 4242: recolab-cli study study.json -o shared)" \
  shared.log || fail "the run being written elsewhere was not left to it: $(cat shared.log)"
grep -q "5 of 6 runs done; 1 left to the processes writing them (near-p4-s2); run the same command" shared.log ||
  fail "no closing line naming the run left: $(cat shared.log)"
[[ ! -e shared/runs/near-p4-s2.json ]] || fail "the run being written elsewhere got a summary"
[[ $(tr -d '\n' < shared/databases/near-p4-s2.db.lock) == "PID 4242: recolab-cli study study.json -o shared" ]] ||
  fail "the other writer's lock file was touched"
"$CLI" study study.json -o shared --list > shared-list.txt
grep -q "5 of 6 runs done" shared-list.txt || fail "--list with a run left: $(cat shared-list.txt)"
grep -q "near-p4-s2 .*, being written by PID 4242: recolab-cli study study.json -o shared$" shared-list.txt ||
  fail "--list does not say who writes near-p4-s2: $(cat shared-list.txt)"
kill "$holder"
wait "$holder" 2>/dev/null || true
"$CLI" study study.json -o shared --threads 2 > shared2.log
grep -q "all 6 runs done" shared2.log || fail "continued after the other writer: $(cat shared2.log)"
"$CLI" best shared/databases/near-p4-s2.db --json > a.json
"$CLI" best whole/databases/near-p4-s2.db --json > b.json
cmp -s a.json b.json || fail "the run left to another writer, made later, differs from the whole study's"
echo "ok: a run another process writes is left to it, named, and made identically once it is free"

# A build of another physics revision's summaries of runs: their revision moved by DELTA, their sim settings
# but those the study names left out (that build knew none of today's), their databases gone.
forge() {  # DIR DELTA RUN...
  local dir=$1 delta=$2
  shift 2
  for r in "$@"; do
    "$PY" - "$dir/runs/$r.json" "$delta" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["physicsRevision"] += int(sys.argv[2])
s["experiment"]["sim"] = {"seconds": s["experiment"]["sim"]["seconds"]}
json.dump(s, open(sys.argv[1], "w"))
PY
    rm -f "$dir/databases/$r.db"
  done
}

# --- a study computed with another physics revision: listed with its revision, not continued -----------
cp -r onecell otherrev
forge otherrev -1 far-p4-s1
"$CLI" study study.json -o otherrev --list > otherrev-list.txt || fail "--list of a study of another revision failed"
grep -q "far-p4-s1  *done .*physics revision [0-9]" otherrev-list.txt || fail "--list: $(cat otherrev-list.txt)"
grep -q "1 run(s) were computed with another physics revision" otherrev-list.txt || fail "--list: $(cat otherrev-list.txt)"
if "$CLI" study study.json -o otherrev > err.txt 2>&1; then fail "a study of two revisions was continued"; fi
grep -q "computed with physics revision [0-9]* and run far-p4-s1 with revision [0-9]*, and one study's runs must share one physics" err.txt \
  || fail "continuing a study of two revisions: $(cat err.txt)"
echo "ok: a study whose runs have two physics revisions is listed with them and refused for continuing"

# --- a study begun with an earlier physics revision: continued with that revision's physics --------------
# Its finished runs as a build of the revision before this one made them, the other cell not started.
cp -r onecell pinned
forge pinned -1 far-p4-s1 far-p4-s2 far-p4-s3
rev=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["physicsRevision"])' pinned/runs/far-p4-s1.json)
"$CLI" study study.json -o pinned --list > pinned-list.txt
grep -q "the study is computed with physics revision $rev: this build (revision $((rev + 1))) continues it" pinned-list.txt \
  || fail "--list of a study of an earlier revision: $(cat pinned-list.txt)"
"$CLI" study study.json -o pinned --threads 2 > pinned.log || fail "a study of revision $rev was not continued"
grep -q "physics revision $rev (the study's; this build's is $((rev + 1)))" pinned.log || fail "continuing: $(cat pinned.log)"
[[ $(sqlite3 -readonly pinned/databases/near-p4-s1.db "SELECT value FROM meta WHERE key = 'physics_revision'") == "$rev" ]] \
  || fail "a new run of the revision-$rev study was not made with revision $rev"
# The new run's summary names that revision and its settings (some differ from this build's defaults), and
# an evolution of exactly that experiment file gives the same run.
"$PY" - pinned/runs/near-p4-s1.json "$rev" whole/runs/near-p4-s1.json > pinned-experiment.json <<'PY' || fail "the revision-$rev run's summary"
import json, sys
s, now = json.load(open(sys.argv[1])), json.load(open(sys.argv[3]))
assert s["physicsRevision"] == int(sys.argv[2]), s["physicsRevision"]
assert s["experiment"]["sim"] != now["experiment"]["sim"], "no setting of the earlier revision applied"
json.dump(s["experiment"], sys.stdout)
PY
"$CLI" evolve pinned-experiment.json -o pinned-direct.db --threads 2 > /dev/null || fail "evolving the revision-$rev experiment"
"$CLI" best pinned/databases/near-p4-s1.db --json > a.json
"$CLI" best pinned-direct.db --json > b.json
cmp -s a.json b.json || fail "the study's revision-$rev run differs from an evolution of its experiment: $(diff a.json b.json | head -5)"
# A study of a revision this build no longer computes is refused, naming it.
cp -r onecell ancient
forge ancient -$((rev)) far-p4-s1 far-p4-s2 far-p4-s3
if "$CLI" study study.json -o ancient > err.txt 2>&1; then fail "a study of physics revision 1 was continued"; fi
grep -q "computed with physics revision 1, which this build (revision $((rev + 1))) does not compute" err.txt \
  || fail "continuing a study of revision 1: $(cat err.txt)"
echo "ok: a study begun with physics revision $rev is continued with it; one of revision 1 is refused"

# --- the summaries against the databases, read by stats, best and SQLite --------------------------------
for r in $runs; do
  "$CLI" stats "whole/databases/$r.db" --json > stats.json
  "$CLI" best "whole/databases/$r.db" --json > best.json
  first=$(sqlite3 -readonly "whole/databases/$r.db" "SELECT MIN(generation) FROM robots WHERE reached_goal = 1")
  "$PY" - "whole/runs/$r.json" stats.json best.json "$first" "$r" <<'PY' || fail "summary of $r disagrees with its database"
import json, sys
summary = json.load(open(sys.argv[1]))
stats = json.load(open(sys.argv[2]))
best = json.load(open(sys.argv[3]))
first = int(sys.argv[4]) if sys.argv[4] else None
run = sys.argv[5]
gens = stats["generations"] if isinstance(stats, dict) else stats
assert len(summary["generations"]) == len(gens) == 3, (len(summary["generations"]), len(gens))
for mine, theirs in zip(summary["generations"], gens):
    for key, other in (("generation", "generation"), ("best", "best"), ("mean", "mean"), ("sd", "stddev"),
                       ("worst", "worst"), ("evaluations", "evaluations"), ("invalid", "invalid")):
        assert mine[key] == theirs[other], (key, mine[key], theirs[other])
assert summary["best"]["fitness"] == best["fitness"], (summary["best"], best["fitness"])
assert summary["best"]["id"] == best["id"]
assert summary["best"]["reachedGoal"] == best["reachedGoal"]
assert summary["firstGenerationToGoal"] == first, (summary["firstGenerationToGoal"], first)
assert summary["success"] == (first is not None)
assert summary["cell"] + "-s" + str(summary["seed"]) == run
assert summary["experiment"]["seed"] == summary["seed"]
assert summary["experiment"]["ea"]["mu"] == 4 and summary["experiment"]["ea"]["generations"] == 2
assert summary["levels"] == {"goal": run.split("-")[0], "pop": "p4"}
robot = json.load(open(sys.argv[1].replace(".json", ".robot.json")))
assert robot["format"] == "recolab-robot"
PY
done
grep -q '"success": true' whole/runs/near-p4-s1.json || fail "the seeded starfish never reached the near goal"
grep -q '"success": false' whole/runs/far-p4-s1.json || fail "a 4 s robot reached goal B"
echo "ok: summaries equal stats, best and the robots table of each database"

# Summaries without the fields that describe the sitting (wall time, machine, date).
strip() { "$PY" -c 'import json, sys
s = json.load(open(sys.argv[1]))
for k in ("wallSeconds", "machine", "finished"): s.pop(k)
print(json.dumps(s, sort_keys=True))' "$1"; }
same_as_whole() {  # DIR
  for r in $runs; do
    [[ $(strip "$1/runs/$r.json") == "$(strip "whole/runs/$r.json")" ]] || fail "$1: run $r differs from the uninterrupted study"
    cmp -s "$1/runs/$r.robot.json" "whole/runs/$r.robot.json" || fail "$1: best robot of $r differs"
  done
}

# --- stopped by SIGINT, then continued ----------------------------------------------------------------
write_study 2 4 slow.json
sed -i 's/"evaluationSeconds": 4/"evaluationSeconds": 40/' slow.json  # long enough to be caught mid-run
write_study 2 4 fast.json
"$CLI" study slow.json -o whole-slow --threads 1 > /dev/null
"$CLI" study slow.json -o stopped --threads 1 > stopped.log 2> stopped.err &
pid=$!
for _ in $(seq 1 600); do [[ -e stopped/runs/near-p4-s1.json ]] && break; sleep 0.05; done
kill -INT "$pid"
status=0
wait "$pid" || status=$?
[[ $status == 130 ]] || fail "a study stopped by SIGINT should exit 130, got $status: $(cat stopped.err)"
grep -q "recolab-cli study slow.json -o stopped" stopped.err || fail "no continue hint: $(cat stopped.err)"
"$CLI" study slow.json -o stopped --list > list.txt
grep -q "near-p4-s1  *done" list.txt || fail "the first run should be done: $(cat list.txt)"
"$CLI" study slow.json -o stopped --threads 2 > /dev/null
for r in $runs; do
  [[ $(strip "stopped/runs/$r.json") == "$(strip "whole-slow/runs/$r.json")" ]] || fail "stopped and continued: run $r differs"
done
echo "ok: stopped by SIGINT (exit 130) and continued on another thread count: identical summaries"

# --- another machine: the summaries only, one of them lost ----------------------------------------------
mkdir -p elsewhere/runs
cp whole/study.json elsewhere/
cp whole/runs/* elsewhere/runs/
rm elsewhere/runs/far-p4-s2.json
"$CLI" study study.json -o elsewhere --threads 2 > elsewhere.log
[[ $(grep -c '^run ' elsewhere.log) == 1 ]] || fail "only the lost run should run: $(cat elsewhere.log)"
[[ ! -e elsewhere/databases/near-p4-s1.db ]] || fail "a finished run was recomputed"
same_as_whole elsewhere
echo "ok: continued from the summaries alone; the lost run recomputed identically"

# --- a changed study is refused -------------------------------------------------------------------------
sed 's/"\/ea\/mu": 4/"\/ea\/mu": 5/' study.json > changed.json
status=0
"$CLI" study changed.json -o whole > /dev/null 2> changed.err || status=$?
[[ $status == 1 ]] || fail "a changed study should exit 1, got $status"
grep -q "run near-p4-s1 was made with another experiment" changed.err || fail "message: $(cat changed.err)"
grep -q "/ea/mu" changed.err || fail "the field is not named: $(cat changed.err)"
same_as_whole whole
echo "ok: a changed study is refused naming the run and the field, and nothing is touched"

# --- bad study files name the field --------------------------------------------------------------------
sed 's/"\/ea\/mu": 4/"\/ea\/muu": 4/' study.json > typo.json
status=0
"$CLI" study typo.json -o typo > /dev/null 2> typo.err || status=$?
[[ $status == 1 ]] && grep -q "typo.json, cell near-p4: /ea/muu: unknown key 'muu' (did you mean 'mu'?)" typo.err ||
  fail "typo: status $status, $(cat typo.err)"
[[ ! -e typo ]] || fail "a bad study created its directory"
echo "ok: a typo in a factor's field is refused before anything is written"

# --- a raised budget extends the runs ---------------------------------------------------------------------
write_study 3 4 longer.json
"$CLI" study longer.json -o whole --list | grep -q "near-p4-s1  *partial  generation 2/3" || fail "--list of the extension"
"$CLI" study longer.json -o whole --threads 2 > /dev/null
"$PY" - whole-slow/runs/near-p4-s1.json whole/runs/near-p4-s1.json <<'PY' || fail "extension"
import json, sys
longer = json.load(open(sys.argv[2]))
assert len(longer["generations"]) == 4, len(longer["generations"])
assert longer["experiment"]["ea"]["generations"] == 3
PY
"$CLI" stats whole/databases/far-p4-s1.db --csv | sed -n 2,4p > after.csv
"$CLI" study study.json -o again --threads 2 > /dev/null
"$CLI" stats again/databases/far-p4-s1.db --csv | sed -n 2,4p > before.csv
diff <(cut -d, -f1-9 before.csv) <(cut -d, -f1-9 after.csv) > /dev/null || fail "extending changed generations 0-2"
echo "ok: a raised generation budget extends the runs; generations 0-2 unchanged"

# --- the report ----------------------------------------------------------------------------------------------
"$CLI" study report again > report.log || fail "study report: $(cat report.log)"
[[ -s again/report.md && -s again/figures/fitness.svg && -s again/figures/success.png ]] || fail "report files missing"
grep -q "^# Study: cli-test" again/report.md || fail "report title"
grep -q "All 6 runs finished" again/report.md || fail "report: run count"
grep -Eq "^\| near \| p4 \| 3 \| 3/3 " again/report.md || fail "report: the near cell's success row"
grep -Eq "^\| far \| p4 \| 3 \| 0/3 " again/report.md || fail "report: the far cell's success row"
grep -q "made up for the test" again/report.md || fail "report: published source"
echo "ok: study report writes report.md and figures; the success rows match the summaries"

# --- the help names the budget's keys, from the same table that reads them ----------------------------------
"$CLI" study --help > help.txt
grep -Eq '^  generations +/ea/generations, ≥ 0$' help.txt || fail "study --help: the generations budget key"
grep -Eq '^  evaluationSeconds +/sim/seconds, \(0, 3600\] s$' help.txt || fail "study --help: evaluationSeconds"
grep -Eq '^  episodes +/learning/episodes, \[1, 100000000\]$' help.txt || fail "study --help: episodes"
grep -Eq '^  episodeSeconds +/learning/episodeSeconds, \(0, 3600\] s$' help.txt || fail "study --help: episodeSeconds"
sed -E 's/"generations": ([0-9]+),/"generatoins": \1,/' study.json > budget-typo.json
if "$CLI" study budget-typo.json -o budget-typo > budget-typo.log 2>&1; then fail "a misspelt budget key was accepted"; fi
grep -q "/budget/generatoins" budget-typo.log && grep -q "unknown key" budget-typo.log || fail "budget typo: $(cat budget-typo.log)"
echo "ok: study --help lists the budget's keys and ranges; a misspelt budget key is refused naming it"
