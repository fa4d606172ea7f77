#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# End-to-end: recolab-cli simulate and bench sim.
set -euo pipefail
: "${RECOLAB_CLI:?path of recolab-cli}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# A two-legged robot: a hinge with a brick on the +x and -x faces of the core, driven by two oscillators.
imu() { echo "{\"id\":\"imu$1\",\"layer\":\"input\",\"type\":\"linear\",\"bodyPartId\":\"Core\",\"ioId\":$1}"; }
cat > "$work/legs.json" <<JSON
{"format":"recolab-robot","version":1,"name":"legs",
 "body":{"id":"Core","type":"core","children":[
   {"id":"H1","type":"active_hinge","slot":0,"children":[{"id":"F1","type":"fixed_brick","slot":0}]},
   {"id":"H2","type":"active_hinge","slot":2,"children":[{"id":"F2","type":"fixed_brick","slot":0}]}]},
 "brain":{"kind":"recurrent","neurons":[
   $(imu 0),$(imu 1),$(imu 2),$(imu 3),$(imu 4),$(imu 5),
   {"id":"o1","layer":"output","type":"oscillator","bodyPartId":"H1","ioId":0,"gain":1.0,"period":1.0,"phaseOffset":0.0},
   {"id":"o2","layer":"output","type":"oscillator","bodyPartId":"H2","ioId":0,"gain":1.0,"period":1.0,"phaseOffset":0.25}],
  "connections":[]}}
JSON

# Text output names the final position, the distance and validity.
out=$("$RECOLAB_CLI" simulate "$work/legs.json" --arena open --seconds 4)
echo "$out"
grep -q "final core position" <<<"$out" || fail "no final position in: $out"
grep -q "distance from start" <<<"$out" || fail "no distance in: $out"
grep -q "valid: yes" <<<"$out" || fail "not valid: $out"

# JSON output parses, moves, and is repeatable with the same seed.
"$RECOLAB_CLI" simulate "$work/legs.json" --seconds 4 --seed 3 --json --trajectory "$work/t.csv" > "$work/a.json"
"$RECOLAB_CLI" simulate "$work/legs.json" --seconds 4 --seed 3 --json > "$work/b.json"
python3 - "$work/a.json" "$work/b.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
assert a["valid"] is True, a
assert abs(a["seconds"] - 4.0) < 1e-9, a["seconds"]
assert a["distance"] > 0.02, a["distance"]
assert a["end"] == b["end"], (a["end"], b["end"])
assert a["motors"] == 2 and a["inputs"] == 6, a
PY

# The trajectory CSV: header t,x,y,z,yaw,a0,a1 (hinge angles),in0..in5,out0,out1 and one row per control
# step (25 Hz x 4 s).
head -1 "$work/t.csv" | grep -qx "t,x,y,z,yaw,a0,a1,in0,in1,in2,in3,in4,in5,out0,out1" || fail "bad CSV header: $(head -1 "$work/t.csv")"
rows=$(($(wc -l < "$work/t.csv") - 1))
[ "$rows" -eq 100 ] || fail "expected 100 trajectory rows, got $rows"

# A shipped arena by name, and an arena file by path.
"$RECOLAB_CLI" simulate "$work/legs.json" --arena thesis-obstacles --seconds 1 --json > /dev/null
"$RECOLAB_CLI" simulate "$work/legs.json" --arena "$RECOLAB_SOURCE_DIR/arenas/maze.json" --seconds 1 --json > /dev/null

# Bad input: a clear error, not a crash.
set +e
msg=$("$RECOLAB_CLI" simulate "$work/missing.json" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] || fail "missing robot file: exit $rc ($msg)"
grep -q "missing.json" <<<"$msg" || fail "error does not name the file: $msg"
set +e
msg=$("$RECOLAB_CLI" simulate "$work/legs.json" --seconds abc 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad --seconds: exit $rc"
grep -q -- "--seconds" <<<"$msg" || fail "usage error does not name the option: $msg"
"$RECOLAB_CLI" simulate --help | grep -q "usage: recolab-cli simulate" || fail "simulate --help"
# `help CMD` prints the same as `CMD --help`; `help bench sim` the benchmark's own.
diff <("$RECOLAB_CLI" help evolve) <("$RECOLAB_CLI" evolve --help) > /dev/null || fail "help evolve differs from evolve --help"
"$RECOLAB_CLI" help evolve | grep -q "usage: recolab-cli evolve" || fail "help evolve"
"$RECOLAB_CLI" help bench sim | grep -q "usage: recolab-cli bench sim" || fail "help bench sim"
set +e
msg=$("$RECOLAB_CLI" help evolv 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "unknown command 'evolv'" <<<"$msg" || fail "help of an unknown command: exit $rc: $msg"

# bench: help, list, and a short sim run in JSON with sane numbers.
"$RECOLAB_CLI" bench --help | grep -q "usage: recolab-cli bench" || fail "bench --help"
"$RECOLAB_CLI" bench list | grep -q "^sim" || fail "bench list lacks sim"
# Each benchmark's numeric options are stated from the one home that also reads them: the help line's range
# and default are the ones a value is checked against.
"$RECOLAB_CLI" help bench sim | grep -qF -- "--seconds S      Simulated time of each case's evaluation (s; (0, 3600]; default 20)." ||
  fail "bench sim --help: the --seconds line"
"$RECOLAB_CLI" help bench learn | grep -qF -- "--parts P        Parts of the generated reference robot ([1, 30]; default 10)." ||
  fail "bench learn --help: the --parts line"
"$RECOLAB_CLI" help bench plan | grep -qF -- "--repeat N       Grid builds and A* searches timed ([1, 1000000]; default 200)." ||
  fail "bench plan --help: the --repeat line"
for c in "learn --parts 31|--parts: must be in [1, 30], got 31" "learn --parts 30.5|--parts: expected an integer, got '30.5'" \
         "plan --repeat 0|--repeat: must be in [1, 1000000], got 0" "sim --iterations 1001|--iterations: must be in [1, 1000], got 1001" \
         "plan --radius -1|--radius: must be in [0, 1000] m, got -1"; do
  set +e
  # shellcheck disable=SC2086
  msg=$("$RECOLAB_CLI" bench ${c%%|*} 2>&1); rc=$?
  set -e
  [ "$rc" -eq 2 ] && grep -qF -- "${c#*|}" <<<"$msg" || fail "bench ${c%%|*}: exit $rc: $msg"
done
# simulate --iterations takes the experiment field's range, as an experiment file does.
"$RECOLAB_CLI" simulate --help | grep -qF -- "--iterations N       Most constraint-solver sweeps per physics step ([1, 1000]; default 20)." ||
  fail "simulate --help: the --iterations line"
"$RECOLAB_CLI" bench sim --json --seconds 0.5 > "$work/bench.json"
python3 - "$work/bench.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
rows = b["results"]
assert {r["arena"] for r in rows} == {"open", "thesis-obstacles"}, rows
assert {1, 5, 10, 15} <= {r["parts"] for r in rows}, rows
for r in rows:
    assert r["stepsPerSecond"] > 0 and r["resetMicroseconds"] > 0, r
PY
set +e
"$RECOLAB_CLI" bench nosuch > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "unknown benchmark: exit $rc"
echo "simulate.sh: OK"
