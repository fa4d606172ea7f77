#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# End-to-end: recolab-cli evolve / resume / stats / best / lineage. The key check: a run killed with SIGKILL
# mid-run and resumed (on another thread count) leaves exactly the database of an uninterrupted run, and so
# does a run stopped with SIGINT and resumed.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-evolve-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

fail() { echo "FAIL: $*" >&2; exit 1; }
expect_contains() { grep -qF -- "$2" <<<"$1" || fail "expected '$2' in: $1"; }

GENERATIONS=12
cat > exp.json <<JSON
{"name": "cli-tiny", "seed": 42,
 "ea": {"mu": 8, "lambda": 8, "generations": $GENERATIONS},
 "body": {"minParts": 3, "maxParts": 8},
 "sim": {"seconds": 30.0},
 "arena": "open", "goal": "A", "fitness": {"name": "goal"}}
JSON

# --- help and validation before any work --------------------------------------------------------------
for c in evolve resume best stats lineage; do
  expect_contains "$("$CLI" "$c" --help)" "usage: recolab-cli $c"
done

bad() {  # bad NAME EXPECTED-FRAGMENT [evolve args...]: exit status 1, message names the problem, no database
  local name=$1 fragment=$2
  shift 2
  set +e
  out=$("$CLI" evolve "$@" -o "bad-$name.db" 2>&1)
  rc=$?
  set -e
  [[ $rc -eq 1 ]] || fail "$name: expected exit status 1, got $rc: $out"
  expect_contains "$out" "$fragment"
  [[ ! -e "bad-$name.db" ]] || fail "$name: a database was created for a bad experiment"
}
sed 's/"mu": 8/"mu": 0/' exp.json > mu0.json
bad mu0 "/ea/mu" mu0.json
sed 's/"ea": {/"ea": {"crossoverProbability": 1.5, /' exp.json > prob.json
bad prob "/ea/crossoverProbability" prob.json
sed 's/"body": {/"body": {"mutation": {"nodeInsertion": 2}, /' exp.json > bodyprob.json
bad bodyprob "/body/mutation/nodeInsertion" bodyprob.json
bad obstacle "inside obstacle" exp.json --arena thesis-obstacles --goal 0,-0.8
cat > boxed.json <<'JSON'
{"name": "boxed", "size": [4, 4], "goals": [{"name": "G", "x": 1.0, "y": 1.0, "radius": 0.1}],
 "obstacles": [{"x": 1.0, "y": 1.3, "size": [0.7, 0.1, 0.2]}, {"x": 1.0, "y": 0.7, "size": [0.7, 0.1, 0.2]},
               {"x": 0.7, "y": 1.0, "size": [0.1, 0.7, 0.2]}, {"x": 1.3, "y": 1.0, "size": [0.1, 0.7, 0.2]}]}
JSON
bad unreachable "cannot be reached" exp.json --arena boxed.json --goal G
bad fitness "unknown fitness 'happiness'" exp.json --fitness happiness
set +e
"$CLI" evolve exp.json >/dev/null 2>&1; rc=$?
set -e
[[ $rc -eq 2 ]] || fail "evolve without -o: expected usage error (2), got $rc"

# --- dump of everything that must be identical (timing columns left out) ------------------------------
dump() {
  sqlite3 "$1" "SELECT id, generation, parents, operators, origin, hex(genome), genome_base, genome_depth, fitness,
                       terms, reached_goal, reach_time, valid, reason, fitness_before, fitness_after, learning,
                       hex(episode_rewards) FROM robots ORDER BY id;
                SELECT * FROM populations ORDER BY generation, rank;
                SELECT * FROM robot_parents ORDER BY child, position;
                SELECT generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, invalid
                  FROM generations ORDER BY generation;
                SELECT * FROM run_state;"
  "$CLI" stats "$1" --csv | cut -d, -f1-9
}
# Read-only, and only once the file exists: a plain `sqlite3 FILE` would create it before evolve does.
generation_of() {
  [[ -s "$1" ]] && sqlite3 -readonly "$1" "SELECT generation FROM run_state" 2>/dev/null || echo -1
}

# --- uninterrupted reference run (2 threads) ----------------------------------------------------------
"$CLI" evolve exp.json --threads 2 -o ref.db > ref.log
expect_contains "$(cat ref.log)" "generation $GENERATIONS/$GENERATIONS"
[[ $(grep -c '^generation ' ref.log) -eq $((GENERATIONS + 1)) ]] || fail "expected one line per generation: $(cat ref.log)"
dump ref.db > ref.dump
[[ $(generation_of ref.db) -eq $GENERATIONS ]] || fail "reference run did not finish"

# --- killed with SIGKILL mid-run (1 thread), resumed (2 threads) --------------------------------------
"$CLI" evolve exp.json --threads 1 -o killed.db > killed.log 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  g=$(generation_of killed.db)
  [[ $g -ge 3 ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
kill -KILL "$pid" 2>/dev/null || fail "the run finished before it could be killed; make the experiment longer"
wait "$pid" 2>/dev/null || true
killed_at=$(generation_of killed.db)
echo "killed after generation $killed_at of $GENERATIONS"
[[ $killed_at -ge 0 && $killed_at -lt $GENERATIONS ]] || fail "kill did not land mid-run (generation $killed_at)"
"$CLI" resume killed.db --threads 2 > resume.log 2> resume.err
expect_contains "$(cat resume.log)" "resuming 'cli-tiny' after generation $killed_at"
! grep -q "physics revision" resume.err || fail "resuming a run of this build warned: $(cat resume.err)"
dump killed.db > killed.dump
diff ref.dump killed.dump > /dev/null || { diff ref.dump killed.dump | head -20 >&2; fail "killed+resumed run differs from the uninterrupted one"; }
expect_contains "$("$CLI" resume killed.db)" "nothing to do"

# --- a run computed with other physics: resuming says so, naming both revisions ----------------------
cp killed.db oldphysics.db
sqlite3 oldphysics.db "UPDATE meta SET value = '1' WHERE key = 'physics_revision'"
"$CLI" resume oldphysics.db --generations $((GENERATIONS + 1)) > /dev/null 2> oldphysics.err
expect_contains "$(cat oldphysics.err)" "oldphysics.db: computed with physics revision 1; this build simulates revision"

# --- SIGINT stops cleanly and says how to resume ------------------------------------------------------
"$CLI" evolve exp.json --threads 1 -o stopped.db > stopped.out 2> stopped.err &
pid=$!
for _ in $(seq 1 600); do
  [[ $(generation_of stopped.db) -ge 1 ]] && break
  sleep 0.02
done
kill -INT "$pid"
set +e
wait "$pid"
rc=$?
set -e
if [[ $rc -eq 130 ]]; then
  expect_contains "$(cat stopped.err)" "recolab-cli resume stopped.db"
  [[ $(sqlite3 stopped.db "SELECT value FROM meta WHERE key='status'") == stopped ]] || fail "status not 'stopped'"
else
  [[ $rc -eq 0 ]] || fail "SIGINT: expected exit status 130, got $rc: $(cat stopped.err)"
fi
"$CLI" resume stopped.db --threads 2 > /dev/null
dump stopped.db > stopped.dump
diff ref.dump stopped.dump > /dev/null || fail "stopped+resumed run differs from the uninterrupted one"

# --- extending a finished run, best, lineage, stats -------------------------------------------------------
"$CLI" resume stopped.db --generations $((GENERATIONS + 1)) > /dev/null
[[ $(generation_of stopped.db) -eq $((GENERATIONS + 1)) ]] || fail "resume --generations did not extend the run"

best_json=$("$CLI" best ref.db --json -o best.json)
best_id=$(sed -E 's/.*"id":([0-9]+).*/\1/' <<<"$best_json")
[[ -s best.json ]] || fail "best -o wrote nothing"
expect_contains "$(cat best.json)" '"recolab-robot"'
best_fit=$(sqlite3 ref.db "SELECT r.fitness FROM populations p JOIN robots r ON r.id = p.robot_id WHERE p.generation = $GENERATIONS AND p.rank = 0")
max_fit=$(sqlite3 ref.db "SELECT max(fitness) FROM robots WHERE valid = 1")
[[ "$best_fit" == "$max_fit" ]] || fail "best of a (mu+lambda) run ($best_fit) is not the best robot ever ($max_fit)"
lineage=$("$CLI" lineage ref.db "$best_id")
expect_contains "$lineage" "in the lineage of $best_id"
[[ $("$CLI" lineage ref.db "$best_id" --json | grep -o '"generation":0' | wc -l) -ge 1 ]] || fail "lineage does not reach generation 0"
# lineage --dot: one node per robot of the lineage, one edge per parent, every edge between two nodes;
# lineage --json names the birth generation "born", as best --json does.
"$CLI" lineage ref.db "$best_id" --dot > lineage.dot
"$CLI" lineage ref.db "$best_id" --json > lineage.json
python3 - lineage.dot lineage.json "$best_id" <<'PY' || fail "lineage --dot disagrees with lineage --json"
import json, re, sys
dot = open(sys.argv[1]).read()
line = json.load(open(sys.argv[2]))
assert dot.startswith("digraph lineage {") and dot.rstrip().endswith("}"), dot
nodes = re.findall(r'^  r(\d+) \[label="(\d+)\\nborn (\d+)', dot, re.M)
edges = re.findall(r'^  r(\d+) -> r(\d+) ', dot, re.M)
assert sorted(int(n) for n, _, _ in nodes) == sorted(r["id"] for r in line), (nodes, line)
assert {int(n): int(b) for n, _, b in nodes} == {r["id"]: r["born"] for r in line}, (nodes, line)
assert all(r["born"] == r["generation"] for r in line), line
assert sorted((int(a), int(b)) for a, b in edges) == sorted((q, r["id"]) for r in line for q in r["parents"]), edges
assert int(sys.argv[3]) in [r["id"] for r in line]
PY
stats=$("$CLI" stats ref.db)
expect_contains "$stats" "last complete $GENERATIONS, status finished"
# stats --json holds the same numbers as stats --csv (and the database), one object per generation.
"$CLI" stats ref.db --json > stats.json
"$CLI" stats ref.db --csv > stats.csv
python3 - stats.json stats.csv "$GENERATIONS" <<'PY' || fail "stats --json disagrees with stats --csv"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
assert j["status"] == "finished" and j["lastComplete"] == int(sys.argv[3]), j
assert len(j["generations"]) == len(rows) == int(sys.argv[3]) + 1, (len(j["generations"]), len(rows))
for g, r in zip(j["generations"], rows):
    for k in ("generation", "evaluations", "invalid"):
        assert g[k] == int(r[k]), (k, g, r)
    for k in ("best", "mean", "stddev", "worst", "diversity", "inbreeding"):
        assert g[k] == float(r[k]), (k, g, r)
PY
set +e
"$CLI" lineage ref.db 999999 >/dev/null 2>&1; rc=$?
set -e
[[ $rc -eq 1 ]] || fail "lineage of an unknown robot: expected exit status 1, got $rc"
echo "evolve.sh: all checks passed"
