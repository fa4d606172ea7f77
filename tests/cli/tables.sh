#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli tables: a small evolution with crossover and a small one with lifetime learning, exported;
# every table is compared with the run database read by Python's sqlite3 and with stats/best/lineage
# --json; bad input (missing file, not a run database, tables already there, -o a file) is refused clearly.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" tables  # CLI, SRC, WORK (the working directory), fail

# mu = lambda = 6, 3 generations, with crossover (two-parent children); and a learning run (5 episodes).
python3 - "$SRC/tools/revision5/rev5-robot.json" cross.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e["ea"]["crossoverProbability"] = 0.5
json.dump(e, open(sys.argv[2], "w"))
PY
"$CLI" evolve cross.json -o cross.db --threads 2 --progress none > /dev/null
"$CLI" evolve "$SRC/tools/revision5/rev5-learning.json" -o learn.db --threads 2 --progress none > /dev/null

check_tables() {  # DB DIR LEARNED
  "$CLI" stats "$1" --json > stats.json
  last=$(python3 -c 'import json; print(json.load(open("stats.json"))["lastComplete"])')
  : > best.jsonl
  for g in $(seq 0 "$last"); do "$CLI" best "$1" --generation "$g" --json >> best.jsonl; done
  best_id=$("$CLI" best "$1" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  "$CLI" lineage "$1" "$best_id" --json > lineage.json
  python3 - "$@" <<'PY'
import csv, json, os, sqlite3, struct, sys
dbfile, out, learned = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
db = sqlite3.connect(f"file:{dbfile}?mode=ro", uri=True)
def table(name):
    with open(os.path.join(out, name), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert all(len(r) == len(header) for r in rows), f"{name}: ragged rows"
    return [dict(zip(header, r)) for r in rows[1:]], header
def num(text):  # "" is NULL
    return None if text == "" else float(text)

# generations.csv: the generations table, and stats --json, value for value.
gens, header = table("generations.csv")
cols = ["generation", "best", "mean", "stddev", "worst", "diversity", "inbreeding", "evaluations", "invalid", "seconds"]
assert header == cols, header
rows = db.execute(f"SELECT {', '.join(cols)} FROM generations ORDER BY generation").fetchall()
assert len(gens) == len(rows) > 1, (len(gens), len(rows))
stats = json.load(open("stats.json"))["generations"]
for g, row, s in zip(gens, rows, stats):
    for k, v in zip(cols, row):
        assert float(g[k]) == v == s[k], (k, g, row, s)

# robots.csv: every robot, its columns from the robots table.
robots, header = table("robots.csv")
sql = db.execute("SELECT id, generation, parents, operators, origin, fitness, reached_goal, reach_time, valid, "
                 "reason, fitness_before, learning, learning_skipped, learning_skip_reason, learning_valid, "
                 "learning_reason, episode_rewards, seconds, terms FROM robots ORDER BY id").fetchall()
assert len(robots) == len(sql) > 5, (len(robots), len(sql))
term_names = [h[len("terms."):] for h in header if h.startswith("terms.")]
for r, (rid, born, parents, ops, origin, fit, reached, reach_time, valid, reason, before, learning, skipped,
        skip_reason, lvalid, lreason, rewards, seconds, terms) in zip(robots, sql):
    assert int(r["id"]) == rid and int(r["born"]) == born, (r, rid, born)
    assert [int(p) for p in r["parents"].split()] == json.loads(parents), (r, parents)
    assert r["operators"].split() == json.loads(ops), (r, ops)
    assert r["origin"] == origin and float(r["fitness"]) == fit, (r, origin, fit)
    assert int(r["reachedGoal"]) == reached and float(r["reachTime"]) == reach_time, r
    assert int(r["valid"]) == valid and r["invalidReason"] == reason, (r, reason)
    assert num(r["fitnessBeforeLearning"]) == before and int(r["learning"]) == learning, (r, before, learning)
    if learning:
        assert int(r["learningSkipped"]) == skipped and r["skipReason"] == skip_reason, r
        assert int(r["learningValid"]) == lvalid and r["learningInvalidReason"] == lreason, r
        assert int(r["episodes"]) == (len(rewards) // 4 if rewards else 0), r
    else:
        assert r["learningSkipped"] == r["skipReason"] == r["episodes"] == "", r
    assert float(r["seconds"]) == seconds, (r, seconds)
    stored = dict(json.loads(terms)) if terms else {}
    for name in term_names:
        assert num(r["terms." + name]) == stored.get(name), (name, r, stored)
    assert set(stored) <= set(term_names), (stored, term_names)
assert any(r["parents"].count(" ") == 1 for r in robots) or learned, "no crossover child in the run"
# Parts, motors and sensors (read from the genome) as best --json gives them, for each generation's best.
by_id = {int(r["id"]): r for r in robots}
for line in open("best.jsonl"):
    b = json.loads(line)
    r = by_id[b["id"]]
    for k in ("parts", "motors", "sensors", "born"):
        assert int(r[k]) == b[k], (k, r, b)
    assert float(r["fitness"]) == b["fitness"] and [int(p) for p in r["parents"].split()] == b["parents"], (r, b)
    assert dict((k, num(r["terms." + k])) for k, _ in b["terms"]) == dict(b["terms"]), (r, b)

# lineage.csv: the robot_parents table; the best robot's lineage --json edges are among them.
edges, header = table("lineage.csv")
assert header == ["parent", "child", "position"], header
mine = [(int(e["parent"]), int(e["child"]), int(e["position"])) for e in edges]
theirs = db.execute("SELECT parent, child, position FROM robot_parents ORDER BY child, position").fetchall()
assert mine == theirs, (mine[:5], theirs[:5])
for a in json.load(open("lineage.json")):
    for k, p in enumerate(a["parents"]):
        assert (p, a["id"], k) in mine, (a, p)

# populations.csv: the populations table.
pops, header = table("populations.csv")
assert header == ["generation", "rank", "id"], header
mine = [tuple(int(p[k]) for k in header) for p in pops]
assert mine == db.execute("SELECT generation, rank, robot_id FROM populations ORDER BY generation, rank").fetchall()

# episodes.csv: every learned episode's reward, exactly the float32 the database holds.
path = os.path.join(out, "episodes.csv")
if not learned:
    assert not os.path.exists(path), "episodes.csv for a run without learning"
else:
    eps, header = table("episodes.csv")
    assert header == ["id", "episode", "reward"], header
    want = []
    for rid, blob in db.execute("SELECT id, episode_rewards FROM robots WHERE learning = 1 AND episode_rewards IS NOT NULL ORDER BY id"):
        want += [(rid, k + 1, v) for k, v in enumerate(struct.unpack(f"<{len(blob) // 4}f", blob))]
    assert len(want) > 0, "nothing learned in the learning run"
    assert [(int(e["id"]), int(e["episode"]), float(e["reward"])) for e in eps] == want, (eps[:3], want[:3])
PY
}
"$CLI" tables cross.db -o cross > cross.out
check_tables cross.db cross 0 || fail "tables of the crossover run disagree with the database"
grep -q "^wrote cross/robots.csv: [0-9]* row(s)" cross.out || fail "no summary: $(cat cross.out)"
"$CLI" tables learn.db -o learned > /dev/null
check_tables learn.db learned 1 || fail "tables of the learning run disagree with the database"
echo "ok: every table agrees with the database, stats, best and lineage --json"

# RFC 4180 quoting: a reason holding a comma, double quotes and a line break reads back exactly.
cp cross.db quoted.db
sqlite3 quoted.db "UPDATE robots SET valid = 0, reason = 'parts ''a'', \"b\" overlap' || char(10) || 'again' WHERE id = 2"
"$CLI" tables quoted.db -o quoted > /dev/null
python3 - quoted/robots.csv quoted.db <<'PY' || fail "a quoted field does not read back"
import csv, sqlite3, sys
(reason,) = sqlite3.connect(sys.argv[2]).execute("SELECT reason FROM robots WHERE id = 2").fetchone()
assert reason == "parts 'a', \"b\" overlap\nagain", reason
rows = {r["id"]: r for r in csv.DictReader(open(sys.argv[1], newline=""))}
assert rows["2"]["invalidReason"] == reason and rows["2"]["valid"] == "0", rows["2"]
assert '"parts \'a\', ""b"" overlap\nagain"' in open(sys.argv[1]).read()
PY
echo "ok: RFC 4180 quoting"

# --- bad input ---------------------------------------------------------------------------------------
expect_error() {  # RC MESSAGE COMMAND...
  local rc=$1 msg=$2; shift 2
  set +e; err=$("$CLI" "$@" 2>&1 >/dev/null); got=$?; set -e
  [[ $got -eq $rc ]] || fail "$*: exit $got, expected $rc ($err)"
  grep -qF -- "$msg" <<<"$err" || fail "$*: expected '$msg' in: $err"
}
expect_error 1 "missing.db: " tables missing.db -o out1
echo "not a database" > text.db
expect_error 1 "text.db: not an SQLite file" tables text.db -o out2
sqlite3 other.db "CREATE TABLE t(x)"
expect_error 1 "other.db: not a ReCoLab run database" tables other.db -o out3
[[ ! -e out1 && ! -e out2 && ! -e out3 ]] || fail "a refused export created its directory"
expect_error 1 "cross/generations.csv: already exists; use --force" tables cross.db -o cross
"$CLI" tables learn.db -o cross --force > /dev/null
[[ -s cross/episodes.csv ]] || fail "--force did not write the learning tables"
"$CLI" tables cross.db -o cross --force > /dev/null
[[ ! -e cross/episodes.csv ]] || fail "--force kept a stale episodes.csv"
touch afile
expect_error 1 "afile: exists and is not a directory" tables cross.db -o afile
expect_error 2 "-o DIR is required" tables cross.db
expect_error 2 "expected one run database" tables -o x
"$CLI" help tables | grep -q "^usage: recolab-cli tables" || fail "help tables"
"$CLI" --help | grep -q "^  tables " || fail "tables is not in the overview"
echo "tables.sh: all checks passed"
