#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# End-to-end: recolab-cli learn. Per-episode output, the JSON summary, the learned robot file (weights
# changed, everything else kept, valid), determinism in the seed, bootstrapping skip, the sensor-reward
# fallback, and clear errors for bad input. Also checks that `bench learn` runs.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
command -v python3 >/dev/null || { echo "FAIL: python3 is needed to read JSON" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-learn-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

fail() { echo "FAIL: $*" >&2; exit 1; }
expect_contains() { grep -qF -- "$2" <<<"$1" || fail "expected '$2' in: $1"; }
json_get() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {"d": d}))' "$@"; }

expect_contains "$("$CLI" learn --help)" "usage: recolab-cli learn"

# A feed-forward robot with motors and a robot without IR sensors.
"$CLI" random --seed 3 --parts 4:6 --brain ffn -o ffn.json -q
"$CLI" random --seed 5 --parts 3:3 --brain ffn -o small.json -q

# --- text output: one line per episode ---------------------------------------------------------------
out=$("$CLI" learn ffn.json --arena open --goal A --episodes 4 --episode-seconds 1 --alpha 0.1 -o learned.json)
[[ $(grep -c '^episode [0-9]* reward ' <<<"$out") -eq 4 ]] || fail "expected 4 episode lines: $out"
expect_contains "$out" "valid: yes"
expect_contains "$out" "learned robot: learned.json"
[[ -s learned.json ]] || fail "no learned robot written"
"$CLI" validate -q learned.json || fail "the learned robot does not validate"

# Only the connection weights changed (gains, biases, oscillators and the body are kept).
python3 - ffn.json learned.json <<'PY' || fail "learned robot differs from the input in more than weights"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["body"] == b["body"], "body changed"
assert a["brain"]["neurons"] == b["brain"]["neurons"], "neuron parameters changed"
ka, kb = a["brain"]["connections"], b["brain"]["connections"]
assert [(k["src"], k["dest"]) for k in ka] == [(k["src"], k["dest"]) for k in kb], "connection set changed"
changed = sum(1 for x, y in zip(ka, kb) if x["weight"] != y["weight"])
assert changed > 0, "no weight changed"
assert b["provenance"]["origin"] == "learned", b["provenance"]
PY

# --- JSON summary and determinism --------------------------------------------------------------------
"$CLI" learn ffn.json --goal 1.0,-1.0 --episodes 6 --episode-seconds 0.5 --reward steer --seed 9 --json -o a.json > s1.json
"$CLI" learn ffn.json --goal 1.0,-1.0 --episodes 6 --episode-seconds 0.5 --reward steer --seed 9 --json -o b.json > s2.json
cmp -s a.json b.json || fail "same seed, different learned robots"
[[ $(json_get s1.json 'd["episodes"]') == 6 ]] || fail "summary episodes: $(cat s1.json)"
[[ $(json_get s1.json 'd["skipped"]') == False ]] || fail "summary skipped: $(cat s1.json)"
[[ $(json_get s1.json 'd["valid"]') == True ]] || fail "summary valid: $(cat s1.json)"
[[ $(json_get s1.json 'd["rewardUsed"]') == steer ]] || fail "summary reward: $(cat s1.json)"
[[ $(json_get s1.json 'd["episodesPerSecond"] > 0') == True ]] || fail "summary speed: $(cat s1.json)"
# Steer rewards are 0, -1 or -10 per step: a 0.5 s episode (13 steps at 25 Hz) lies in [-130, 0].
[[ $(json_get s1.json '-130 <= d["firstMeanReward"] <= 0 and -130 <= d["lastMeanReward"] <= 0') == True ]] ||
  fail "steer rewards out of range: $(cat s1.json)"
[[ $(json_get s1.json 'd["goal"]["x"]') == 1.0 ]] || fail "goal X,Y not used: $(cat s1.json)"
# Every episode's reward: in the JSON summary, in --csv, and the same as the text output's lines.
"$CLI" learn ffn.json --goal 1.0,-1.0 --episodes 6 --episode-seconds 0.5 --reward steer --seed 9 --csv r.csv > text.out
python3 - s1.json r.csv text.out <<'PY' || fail "per-episode rewards disagree between --json, --csv and the text"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
text = [float(l.split()[3]) for l in open(sys.argv[3]) if l.startswith("episode ")]
assert len(j["episodeRewards"]) == len(rows) == len(text) == 6, (j["episodeRewards"], rows, text)
assert [int(r["episode"]) for r in rows] == list(range(1, 7)), rows
for a, b, c in zip(j["episodeRewards"], rows, text):
    assert a == float(b["reward"]), (a, b)
    assert abs(a - c) <= 1e-5 * max(1.0, abs(a)), (a, c)  # the text prints 6 significant digits
window = min(len(rows), j["window"])
assert abs(sum(j["episodeRewards"][:window]) / window - j["firstMeanReward"]) < 1e-9, j
PY

# --- the stochastic method: deterministic in the seed, different from the thesis's rule ---------------
"$CLI" learn ffn.json --episodes 3 --episode-seconds 0.5 --method stochastic --sigma 0.2 --seed 4 --json -o st1.json > st1.out
"$CLI" learn ffn.json --episodes 3 --episode-seconds 0.5 --method stochastic --sigma 0.2 --seed 4 --json -o st2.json > st2.out
cmp -s st1.json st2.json || fail "stochastic: same seed, different learned robots"
[[ $(json_get st1.out 'd["config"]["method"] + " " + str(d["config"]["explorationSigma"])') == "stochastic 0.2" ]] ||
  fail "stochastic config not in the summary: $(cat st1.out)"
"$CLI" learn ffn.json --episodes 3 --episode-seconds 0.5 --seed 4 -o th.json >/dev/null
cmp -s st1.json th.json && fail "stochastic and thesis learned the same brain"

# --- bootstrapping: an all-zero brain is not trained -------------------------------------------------
python3 - ffn.json zero.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for k in r["brain"]["connections"]:
    k["weight"] = 0.0
json.dump(r, open(sys.argv[2], "w"))
PY
out=$("$CLI" learn zero.json --episodes 3 --episode-seconds 1)
expect_contains "$out" "learning skipped: all connection weights are zero"
[[ $("$CLI" learn zero.json --episodes 3 --json | json_get /dev/stdin 'd["skipped"]') == True ]] ||
  fail "zero brain not reported skipped in JSON"

# --- sensor reward without IR sensors falls back to steer and says so ---------------------------------
if ! grep -q '"ir_sensor"' small.json; then
  out=$("$CLI" learn small.json --episodes 1 --episode-seconds 0.5 --reward sensor)
  expect_contains "$out" "fell back to steer"
fi

# --- bad input: usage errors exit 2, input errors exit 1, both say what is wrong -----------------------
bad() {  # bad STATUS FRAGMENT ARGS...
  local status=$1 fragment=$2
  shift 2
  set +e
  out=$("$CLI" learn "$@" 2>&1)
  rc=$?
  set -e
  [[ $rc -eq $status ]] || fail "learn $*: expected exit status $status, got $rc: $out"
  expect_contains "$out" "$fragment"
}
bad 2 "--beta: must be in (0, 1]" ffn.json --beta 0
bad 2 "--beta: must be in (0, 1]" ffn.json --beta 1.5
bad 2 "--alpha: must be ≥ 0 (/learning/alpha), got -1" ffn.json --alpha -1
bad 2 "--episodes: must be in [1, 100000000] (/learning/episodes), got 0" ffn.json --episodes 0
bad 2 "--episode-seconds: must be in (0, 3600] (s; /learning/episodeSeconds), got 4000" ffn.json --episode-seconds 4000
# An episode that rounds to no control step (0.04 s) would learn from nothing: refused, as bench learn does.
bad 2 "--episode-seconds: 0.01 s is shorter than one control period (0.04 s): an episode would run no step" ffn.json --episode-seconds 0.01
set +e
out=$("$CLI" bench learn --episodes 1 --episode-seconds 0.01 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bench learn --episode-seconds 0.01: expected exit status 2, got $rc: $out"
expect_contains "$out" "--episode-seconds: 0.01 s is shorter than one control period"
bad 2 "--reward: unknown value 'speed' (known: euclid, steer, sensor; /learning/reward)" ffn.json --reward speed
bad 2 "--method: unknown value 'gradient' (known: thesis, stochastic; /learning/method)" ffn.json --method gradient
bad 2 "--sigma: must be in (0, 1]" ffn.json --method stochastic --sigma 0
bad 2 "--baseline-steps: must be in [1, 1000000] (steps; /learning/baselineSteps), got 0" ffn.json --method stochastic --baseline-steps 0

# The learning options' help, ranges and defaults are the experiment's fields (the parameter table), as
# docs/parameters.md, generated from the same table, states them.
help=$("$CLI" learn --help)
for row in "alpha|--alpha A|≥ 0|0.01" "beta|--beta B|(0, 1]|0.95" "episodes|--episodes N|[1, 100000000]|3000" \
           "episodeSeconds|--episode-seconds S|(0, 3600]|10.0" "baselineSteps|--baseline-steps TAU|[1, 1000000]|25"; do
  IFS='|' read -r field option range default <<<"$row"
  line=$(grep -F -A1 -- "  $option " <<<"$help" | tr -s ' \n' ' ')
  expect_contains "$line" "$range"
  expect_contains "$line" "default $default)."
  doc=$(grep -F "| \`/learning/$field\` |" "$SRC/docs/parameters.md")
  expect_contains "$doc" "$range"
  expect_contains "$doc" "\`$default\`"
done
bad 2 "expected one robot file"
bad 2 "--episodes" ffn.json --episodes many
bad 1 "missing.json" missing.json
bad 1 "goal" ffn.json --goal Z
echo '{"format": "recolab-robot", "version": 1, "body": {"id": "Core", "type": "core"}, "brain": 7}' > broken.json
bad 1 "broken.json" broken.json

# --- the benchmark runs and reports its numbers -----------------------------------------------------
"$CLI" bench learn --episodes 2 --episode-seconds 1 --json > bench.json
[[ $(json_get bench.json 'd["episodes"] == 2 and d["episodesPerSecond"] > 0 and d["parts"] == 10') == True ]] ||
  fail "bench learn output: $(cat bench.json)"

echo "learn.sh: all checks passed"
