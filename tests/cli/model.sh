#!/usr/bin/env bash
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

# validate accepts them; convert to RoboGen and back reproduces the file byte for byte.
"$cli" validate "$work/a.json" "$work/c.json" "$work/ffn.json" >"$work/validate.out"
grep -q "a.json: ok" "$work/validate.out" || fail "validate did not report a.json ok"
for r in a ffn; do
  "$cli" convert "$work/$r.json" --to robogen -o "$work/$r.robogen.json"
  grep -q '"part"' "$work/$r.robogen.json" || fail "$r: RoboGen file has no body.part"
  "$cli" validate -q "$work/$r.robogen.json"
  "$cli" convert "$work/$r.robogen.json" --to recolab -o "$work/$r.back.json"
  cmp -s "$work/$r.json" "$work/$r.back.json" || { diff "$work/$r.json" "$work/$r.back.json" | head; fail "$r: round trip changed the file"; }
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
