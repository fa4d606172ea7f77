#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# --progress on evolve, resume, study and learn: every JSON Lines event on stderr parses, and its counts and
# values are those of the run database (read with Python's sqlite3) or of `learn --json`; stdout does not
# change with the progress mode; plain lines when piped; a bad mode is a usage error.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" progress  # CLI, SRC, WORK (the working directory), fail
exp=$SRC/tools/revision5/rev5-robot.json  # mu = lambda = 6, 3 generations

# The stdout of evolve/resume less its timing ("in 3s") and the database's name, the last line's.
untimed() { sed -E 's/ in [0-9hms]+; best robot/; best robot/; s/ \([a-z]+\.db\)$//' "$1"; }

# --- evolve ------------------------------------------------------------------------------------------
"$CLI" evolve "$exp" -o json.db --threads 2 --progress json > json.out 2> json.err
"$CLI" evolve "$exp" -o none.db --threads 2 --progress none > none.out 2> none.err
"$CLI" evolve "$exp" -o lines.db --threads 2 > lines.out 2> lines.err
diff <(untimed json.out) <(untimed none.out) > /dev/null || fail "stdout differs between json and none: $(cat json.out)"
[[ ! -s none.err ]] || fail "--progress none wrote to stderr: $(cat none.err)"
[[ $(grep -c '^generation [0-9]*/3: best ' lines.out) -eq 4 ]] || fail "piped: expected 4 generation lines: $(cat lines.out)"
[[ $(grep -c '^generation ' none.out) -eq 0 ]] || fail "--progress none printed generation lines"
grep -q $'\r' lines.out && fail "piped evolve wrote a progress bar"
"$CLI" evolve "$exp" -o bar.db --threads 2 --progress bar > bar.out
grep -q $'\r\033\[Kgen ' bar.out || fail "--progress bar drew no bar"

# Every event against the database: one generation event per generation with the generations table's
# values, a start and a done event, nothing else.
check_run_events() {  # EVENTS DB FIRST_GENERATION COMMAND
  python3 - "$@" <<'PY'
import json, sqlite3, sys
events = [json.loads(l) for l in open(sys.argv[1])]
db = sqlite3.connect(sys.argv[2])
first, command = int(sys.argv[3]), sys.argv[4]
cols = ["generation", "best", "mean", "stddev", "worst", "diversity", "inbreeding", "evaluations", "invalid"]
rows = db.execute(f"SELECT {', '.join(cols)} FROM generations WHERE generation >= ? ORDER BY generation",
                  (first,)).fetchall()
(last,) = db.execute("SELECT generation FROM run_state").fetchone()
assert events[0]["event"] == "start" and events[0]["command"] == command, events[0]
assert events[0]["of"] == last, events[0]
gens = [e for e in events if e["event"] == "generation"]
assert [e["event"] for e in events] == ["start"] + ["generation"] * len(rows) + ["done"], [e["event"] for e in events]
for e, row in zip(gens, rows):
    for k, v in zip(cols, row):
        assert e[k] == v, (k, e, row)
    assert e["of"] == last, e
    assert e["elapsedSeconds"] >= 0 and (e["etaSeconds"] is None or e["etaSeconds"] >= 0), e
assert gens[-1]["etaSeconds"] == 0, gens[-1]
done = events[-1]
(best_id, best) = db.execute("SELECT r.id, r.fitness FROM populations p JOIN robots r ON r.id = p.robot_id "
                             "WHERE p.generation = ? AND p.rank = 0", (last,)).fetchone()
assert done["status"] == "finished" and done["lastComplete"] == last, done
assert done["bestId"] == best_id and done["best"] == best, (done, best_id, best)
assert done["elapsedSeconds"] >= gens[-1]["elapsedSeconds"], done
PY
}
check_run_events json.err json.db 0 evolve || fail "evolve --progress json disagrees with the database: $(cat json.err)"

# --- resume ------------------------------------------------------------------------------------------
"$CLI" evolve "$exp" -o part.db --threads 2 --generations 1 --progress none > /dev/null
"$CLI" resume part.db --generations 3 --threads 2 --progress json > resume.out 2> resume.err
check_run_events resume.err part.db 2 resume || fail "resume --progress json disagrees with the database: $(cat resume.err)"
grep -q '^generation ' resume.out && fail "resume --progress json printed generation lines on stdout"
# A finished run: nothing to do, still a start and a done event.
"$CLI" resume part.db --progress json > /dev/null 2> again.err
python3 - again.err part.db <<'PY' || fail "resume of a finished run: $(cat again.err)"
import json, sqlite3, sys
events = [json.loads(l) for l in open(sys.argv[1])]
(last,) = sqlite3.connect(sys.argv[2]).execute("SELECT generation FROM run_state").fetchone()
assert [e["event"] for e in events] == ["start", "done"], events
assert events[0]["from"] == last and events[1]["lastComplete"] == last and events[1]["status"] == "finished", events
PY
# Stopped by SIGINT: the last event is "done" with status "stopped" at the database's last complete
# generation, after one generation event for each committed generation.
python3 - "$SRC/presets/default.json" long.json <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e["ea"].update({"mu": 6, "lambda": 6, "generations": 100000})
e.setdefault("sim", {})["seconds"] = 1.0
json.dump(e, open(sys.argv[2], "w"))
PY
"$CLI" evolve long.json -o stop.db --threads 2 --progress json > stop.out 2> stop.err &
pid=$!
for _ in $(seq 1 600); do grep -q '"event":"generation".*"generation":2' stop.err 2>/dev/null && break; sleep 0.1; done
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
[[ $rc -eq 130 ]] || fail "evolve stopped by SIGINT: exit $rc"
python3 - stop.err stop.db <<'PY' || fail "the stopped run's events disagree with its database: $(tail -3 stop.err)"
import json, sqlite3, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("{")]  # the resume hint follows as text
events = [json.loads(l) for l in lines]
(last,) = sqlite3.connect(sys.argv[2]).execute("SELECT generation FROM run_state").fetchone()
done = events[-1]
assert done["event"] == "done" and done["status"] == "stopped" and done["lastComplete"] == last >= 2, done
gens = [e["generation"] for e in events if e["event"] == "generation"]
assert gens == list(range(last + 1)), (gens, last)
PY
echo "ok: evolve and resume --progress json match the databases; stdout unchanged; a stop ends with a done event"

# --- learn -------------------------------------------------------------------------------------------
"$CLI" random --seed 3 --parts 4:6 --brain ffn -o ffn.json -q
learn() { "$CLI" learn ffn.json --goal 1.0,-1.0 --episodes 20 --episode-seconds 0.5 --seed 4 --json "$@"; }
learn --progress json > learn-json.out 2> learn-json.err
learn --progress none > learn-none.out 2> learn-none.err
learn > learn-lines.out 2> learn-lines.err
[[ ! -s learn-none.err ]] || fail "learn --progress none wrote to stderr: $(cat learn-none.err)"
python3 - learn-json.out learn-none.out learn-lines.out learn-json.err <<'PY' || fail "learn --progress json disagrees with learn --json: $(head -3 learn-json.err)"
import json, sys
timing = ("episodesPerSecond", "wallSeconds")
runs = [json.load(open(f)) for f in sys.argv[1:4]]
for r in runs:
    for k in timing:
        r.pop(k)
assert runs[0] == runs[1] == runs[2], "stdout --json changed with the progress mode"
rewards = runs[0]["episodeRewards"]
events = [json.loads(l) for l in open(sys.argv[4])]
assert [e["event"] for e in events] == ["start"] + ["episode"] * len(rewards) + ["done"], [e["event"] for e in events]
assert events[0]["command"] == "learn" and events[0]["of"] == 20, events[0]
best = None
for k, (e, r) in enumerate(zip(events[1:-1], rewards)):
    best = r if best is None else max(best, r)
    assert e["episode"] == k + 1 and e["of"] == 20 and e["reward"] == r and e["best"] == best, (e, r, best)
done = events[-1]
assert done["status"] == "finished" and done["episodes"] == len(rewards) == 20, done
assert done["valid"] == runs[0]["valid"] and done["skipped"] == runs[0]["skipped"], done
PY
# Piped: one line per 10 % of the episodes (every second episode of 20), on stderr.
[[ $(grep -c '^learn: episode [0-9]*/20, reward ' learn-lines.err) -eq 10 ]] || fail "learn piped: expected 10 progress lines: $(cat learn-lines.err)"
grep -q '^learn: episode 20/20, ' learn-lines.err || fail "learn piped: no line for the last episode"
learn --progress bar > /dev/null 2> learn-bar.err
grep -q $'\r\033\[Klearn \[' learn-bar.err || fail "learn --progress bar drew no bar on stderr"
# Few episodes: a line each.
"$CLI" learn ffn.json --goal 1.0,-1.0 --episodes 3 --episode-seconds 0.5 > few.out 2> few.err
[[ $(grep -c '^learn: episode' few.err) -eq 3 ]] || fail "learn 3 episodes: $(cat few.err)"
grep -q '^learn:' few.out && fail "learn wrote progress to stdout"
echo "ok: learn --progress json matches learn --json; piped lines on stderr"

# --- study -------------------------------------------------------------------------------------------
cat > study.json <<EOF
{"format": "recolab-study", "version": 1, "name": "progress-test", "description": "tests/cli/progress.sh",
 "base": {"preset": "ch4"}, "budget": {"generations": 1, "evaluationSeconds": 2}, "seeds": [1, 2],
 "factors": [{"name": "pop", "levels": [{"label": "p3", "set": {"/ea/mu": 3, "/ea/lambda": 3}}]}]}
EOF
"$CLI" study study.json -o st --threads 2 --progress json > study.out 2> study.err
python3 - study.err st <<'PY' || fail "study --progress json disagrees with the databases: $(cat study.err)"
import json, sqlite3, sys
events = [json.loads(l) for l in open(sys.argv[1])]
assert events[0]["event"] == "start" and events[0]["command"] == "study" and events[0]["runs"] == 2, events[0]
assert events[-1]["event"] == "done" and events[-1]["status"] == "finished" and events[-1]["runsDone"] == 2, events[-1]
for rid in ("p3-s1", "p3-s2"):
    db = sqlite3.connect(f"{sys.argv[2]}/databases/{rid}.db")
    rows = db.execute("SELECT generation, best, mean, evaluations FROM generations ORDER BY generation").fetchall()
    gens = [e for e in events if e["event"] == "generation" and e["run"] == rid]
    assert [(e["generation"], e["best"], e["mean"], e["evaluations"]) for e in gens] == rows, (gens, rows)
    (run,) = [e for e in events if e["event"] == "run" and e["run"] == rid]
    summary = json.load(open(f"{sys.argv[2]}/runs/{rid}.json"))
    assert run["best"] == summary["best"]["fitness"], (run, summary["best"])
PY
grep -q '^run p3-s1 (1/2): best' study.out && fail "study --progress json printed the run lines on stdout"
echo "ok: study --progress json matches the databases and summaries"

# --- misuse ------------------------------------------------------------------------------------------
for cmd in "evolve $exp -o x.db" "resume json.db" "study study.json -o st2" "learn ffn.json"; do
  set +e; err=$($CLI $cmd --progress xml 2>&1 >/dev/null); rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "$cmd --progress xml: exit $rc"
  grep -qF -- "--progress: must be auto, bar, lines, json or none, got 'xml'" <<<"$err" || fail "$cmd --progress xml: $err"
done
[[ ! -e x.db ]] || fail "a bad --progress created the database"
"$CLI" evolve --help | grep -qF -- "--progress MODE" || fail "evolve --help does not describe --progress"
echo "progress.sh: all checks passed"
