#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli plan: a straight path on the open arena to goal A (length = the straight line within a cell),
# a detour around the wide wall to goal C, and "no path" (exit 1) for a goal enclosed by obstacles.
set -euo pipefail

: "${RECOLAB_CLI:?set RECOLAB_CLI to the recolab-cli executable}"
: "${RECOLAB_SOURCE_DIR:?set RECOLAB_SOURCE_DIR to the source tree}"
export RECOLAB_DATA_DIR="$RECOLAB_SOURCE_DIR"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# --help prints a real usage text.
"$RECOLAB_CLI" plan --help | grep -q -- "--radius" || fail "plan --help lacks the options"

# 1. Open arena, (0,0) -> A (-1.5, 1.5): found, length within one cell of the straight line.
"$RECOLAB_CLI" plan --arena open --goal A --start 0,0 --json > "$work/a.json" || fail "no path to A on the open arena"
python3 - "$work/a.json" <<'PY' || fail "path to A is wrong"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["found"] is True, r
straight = math.hypot(-1.5, 1.5)
assert abs(r["length"] - straight) <= r["cellSize"], (r["length"], straight)
assert abs(r["straightLine"] - straight) < 1e-9
assert len(r["cells"]) == len(r["points"]) >= 2
# consecutive cells are neighbours; the points are the cell centres
for (c0, r0), (c1, r1) in zip(r["cells"], r["cells"][1:]):
    assert max(abs(c1 - c0), abs(r1 - r0)) == 1
for (c, rr), (x, y) in zip(r["cells"], r["points"]):
    assert abs(x - (-2.0 + (c + 0.5) * 0.05)) < 1e-9 and abs(y - (-2.0 + (rr + 0.5) * 0.05)) < 1e-9
PY
# The text form names the length too.
"$RECOLAB_CLI" plan --arena open --goal -1.5,1.5 | grep -q "length 2.1213" || fail "text output lacks the length"

# 2. Thesis arena, goal C behind the wide wall: a path, clearly longer than the 1.4 m straight line.
"$RECOLAB_CLI" plan --arena thesis-obstacles --goal C --radius 0.1 --json > "$work/c.json" || fail "no path to C"
python3 -c "
import json,sys; r=json.load(open('$work/c.json'))
assert r['found'] and r['length'] > 2.0, r['length']" || fail "goal C should need a detour"

# 3. A goal enclosed by four walls: no path, exit status 1, and the reason.
cat > "$work/enclosed.json" <<'JSON'
{"name": "enclosed", "size": [4.0, 4.0], "start": {"x": 0, "y": 0},
 "goals": [{"name": "G", "x": 1.0, "y": 1.0}],
 "obstacles": [{"x": 1.0, "y": 1.3, "size": [0.7, 0.1, 0.2]}, {"x": 1.0, "y": 0.7, "size": [0.7, 0.1, 0.2]},
               {"x": 0.7, "y": 1.0, "size": [0.1, 0.7, 0.2]}, {"x": 1.3, "y": 1.0, "size": [0.1, 0.7, 0.2]}]}
JSON
set +e
"$RECOLAB_CLI" plan --arena "$work/enclosed.json" --goal G > "$work/no.txt"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "enclosed goal: expected exit 1, got $rc"
grep -q "no path" "$work/no.txt" || fail "enclosed goal: output does not say 'no path'"
grep -q "cannot be reached" "$work/no.txt" || fail "enclosed goal: no reason given"
set +e
"$RECOLAB_CLI" plan --arena "$work/enclosed.json" --goal G --json > "$work/no.json"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "enclosed goal (--json): expected exit 1, got $rc"
python3 -c "
import json; r=json.load(open('$work/no.json')); assert r['found'] is False and r['reason']" || fail "json no-path"

# 4. A footprint too big for the goal's spot: no path with the reason "closed".
set +e
"$RECOLAB_CLI" plan --arena open --goal 1.95,1.95 --radius 0.1 > "$work/closed.txt"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "goal by the wall: expected exit 1, got $rc"
grep -q "closed" "$work/closed.txt" || fail "goal by the wall: reason should say the goal cell is closed"

# 5. Misuse is exit 2; a bad goal is a clear error (exit 1).
set +e
"$RECOLAB_CLI" plan --arena open > /dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || { set -e; fail "missing --goal: expected exit 2, got $rc"; }
"$RECOLAB_CLI" plan --arena open --goal Z 2> "$work/err.txt" > /dev/null; rc=$?
set -e
[ "$rc" -eq 1 ] || fail "unknown goal: expected exit 1, got $rc"
grep -q "goal 'Z'" "$work/err.txt" || fail "unknown goal: message should name it"

echo "plan: all checks passed"
