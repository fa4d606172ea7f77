#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# End-to-end check of the robot-model commands: random -> validate -> convert to RoboGen -> convert back gives
# the same file; shipped examples validate; broken files fail with the reason.
set -euo pipefail

cli="${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}"
src="${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}"
work="$(mktemp -d "${TMPDIR:-/tmp}/recolab-model.XXXXXX")"
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# Every command has a real --help.
for c in random validate convert; do
  "$cli" "$c" --help | grep -q "usage: recolab-cli $c" || fail "$c --help has no usage text"
done

# random: same seed -> same file; different seed -> different file; both kinds of brain.
"$cli" random --seed 42 --parts 5:12 -o "$work/a.json" -q
"$cli" random --seed 42 --parts 5:12 -o "$work/b.json" -q
cmp -s "$work/a.json" "$work/b.json" || fail "same seed gave different robots"
"$cli" random --seed 43 --parts 5:12 -o "$work/c.json" -q
cmp -s "$work/a.json" "$work/c.json" && fail "different seeds gave the same robot"
"$cli" random --seed 7 --brain ffn -o "$work/ffn.json" -q
grep -q '"kind": "ffn"' "$work/ffn.json" || fail "--brain ffn did not give a feed-forward brain"

# validate accepts them; convert to RoboGen and back keeps everything a RoboGen file carries: the body (bar
# parameters to rounding: they pass through RoboGen's metres and degrees) and the brain's neurons and weights.
# RoboGen files have only RoboGen's fields, so the name (the file stem on import), the brain kind
# (recurrent on import), the provenance (origin "robogen") and free hidden neurons' part (the core) are not
# kept. Converting the result to RoboGen again gives the same RoboGen file.
"$cli" validate "$work/a.json" "$work/c.json" "$work/ffn.json" >"$work/validate.out"
grep -q "a.json: ok" "$work/validate.out" || fail "validate did not report a.json ok"
for r in a ffn; do
  "$cli" convert "$work/$r.json" --to robogen -o "$work/$r.robogen.json"
  grep -q '"part"' "$work/$r.robogen.json" || fail "$r: RoboGen file has no body.part"
  grep -q '"recolab"' "$work/$r.robogen.json" && fail "$r: RoboGen file has a non-RoboGen field 'recolab'"
  "$cli" validate -q "$work/$r.robogen.json"
  "$cli" convert "$work/$r.robogen.json" --to recolab -o "$work/$r.back.json"
  "$cli" convert "$work/$r.back.json" --to robogen -o "$work/$r.again.robogen.json"
  python3 - "$work/$r.json" "$work/$r.back.json" "$work/$r.robogen.json" "$work/$r.again.robogen.json" <<'PY' || fail "$r: round trip lost data"
import json, sys
orig, back, rg, again = (json.load(open(f)) for f in sys.argv[1:5])
def same(a, b, path="body"):
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), (path, a, b)
        for k in a:
            same(a[k], b[k], path + "/" + k)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), (path, a, b)
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, "%s/%d" % (path, i))
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-9, (path, a, b)
    else:
        assert a == b, (path, a, b)
same(orig["body"], back["body"])
root = orig["body"]["id"]
neurons = [dict(n) for n in orig["brain"]["neurons"]]
for n in neurons:
    if n["layer"] == "hidden" and not n.get("bodyPartId"):
        n["bodyPartId"] = root
        n.setdefault("ioId", 0)
same(neurons, back["brain"]["neurons"], "brain/neurons")
same(orig["brain"]["connections"], back["brain"]["connections"], "brain/connections")
assert back["brain"]["kind"] == "recurrent", back["brain"]["kind"]
assert back["provenance"]["origin"] == "robogen", back["provenance"]
assert set(rg) == {"id", "body", "brain"}, sorted(rg)
same(rg, again, "robogen")
PY
done

# Shipped examples (and the shipped arenas, if any) are valid.
"$cli" validate -q "$src"/examples/*.json
if compgen -G "$src/arenas/*.json" >/dev/null; then "$cli" validate -q "$src"/arenas/*.json; fi

# A broken file: non-zero exit and "FILE: reason".
python3 - "$work/a.json" "$work/two-cores.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["body"].setdefault("children", [])
used = {c["slot"] for c in r["body"]["children"]}
free = [s for s in range(4) if s not in used]
r["body"]["children"].append({"id": "Extra", "type": "core", "slot": free[0] if free else 0})
json.dump(r, open(sys.argv[2], "w"))
PY
set +e
"$cli" validate "$work/a.json" "$work/two-cores.json" >"$work/bad.out" 2>&1
status=$?
set -e
[ "$status" -eq 1 ] || fail "validate of a broken file exited $status, expected 1"
grep -q "two-cores.json: .*second core" "$work/bad.out" || { cat "$work/bad.out"; fail "no reason for the broken file"; }

printf '{"format": "recolab-robot", "body": {"id": "Core",' >"$work/truncated.json"
set +e
"$cli" validate "$work/truncated.json" >"$work/trunc.out" 2>&1
status=$?
set -e
[ "$status" -eq 1 ] || fail "validate of a truncated file exited $status"
grep -Eq "truncated.json:1:[0-9]+: " "$work/trunc.out" || { cat "$work/trunc.out"; fail "truncated file: no FILE:LINE:COL"; }

# Misuse is a usage error (exit 2).
set +e
"$cli" convert "$work/a.json" --to urdf -o "$work/x.json" 2>/dev/null
status=$?
set -e
[ "$status" -eq 2 ] || fail "bad --to exited $status, expected 2"

echo "model.sh: all checks passed"
