#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Input faults through the command-line tools (listed in docs/reliability.md, "Inputs"):
#  - an unknown key is an error naming the file, its JSON pointer and the nearest known key; --lenient
#    makes it a warning;
#  - validate recognises each kind of file and says which it found;
#  - a file of the wrong kind (an experiment as --arena) is refused by name;
#  - time fields out of their ranges (sim.seconds 1e9, timeStep 1e-300, actuationHz 1e-300,
#    simulate --seconds 1e9) are errors naming the field and the range, and so are command-line numbers out
#    of range (evolve --generations -3);
#  - numbers beyond a double and 100,000-deep nesting give FILE:LINE:COL, not a crash;
#  - every robot, arena and experiment shipped in the repository still validates.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" inputs  # CLI, SRC, WORK (the working directory), fail, run_cli

# --- unknown keys ---------------------------------------------------------------------------------------
cat >typo.json <<'JSON'
{"ea": {"muu": 7, "generations": 0}, "sim": {"seconds": 0.2}, "fitness": {"name": "distance"}}
JSON
run_cli 1 evolve typo.json -o typo.db
expect_contains "$out" "typo.json: /ea/muu: unknown key 'muu' (did you mean 'mu'?)"
[[ ! -e typo.db ]] || fail "a refused experiment left a database"
run_cli 1 validate typo.json
expect_contains "$out" "/ea/muu"
# validate --json: one entry per file with its kind, validity and summary or reason.
set +e
"$CLI" validate --json typo.json "$SRC/presets/default.json" "$SRC/examples/snake.json" "$SRC/README.md" >v.json
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "validate --json of a bad file: expected exit status 1, got $rc"
python3 - v.json <<'PY' || fail "validate --json: $(cat v.json)"
import json, sys
v = json.load(open(sys.argv[1]))
assert [e["kind"] for e in v] == ["experiment", "experiment", "robot", None], v
assert [e["valid"] for e in v] == [False, True, True, False], v
assert "/ea/muu: unknown key 'muu'" in v[0]["reason"], v[0]
assert v[1]["summary"].startswith("ok (experiment, mu 20"), v[1]
assert v[3]["reason"].endswith("README.md:1:1: syntax error while parsing value - invalid literal; last read: '#'"), v[3]
PY
run_cli 0 validate --lenient typo.json
expect_contains "$out" "warning: typo.json: /ea/muu: unknown key 'muu' (did you mean 'mu'?); ignored"
expect_contains "$out" "typo.json: ok (experiment"
sed 's/"muu"/"mu"/; s/"mu": 7/"mu": 2, "lambda": 2/' typo.json >ok.json
run_cli 0 evolve ok.json -o ok.db --threads 1
run_cli 0 validate ok.db
expect_contains "$out" "ok.db: ok (run database of experiment"

# A robot and an arena with typos, nested deep in the file.
sed 's/"orientation": 1,/"orientaton": 1,/' "$SRC/examples/snake.json" >robot-typo.json
run_cli 1 validate robot-typo.json
expect_contains "$out" "robot-typo.json: /body/children/0/children/0/children/0/children/0/orientaton: unknown key 'orientaton' (did you mean 'orientation'?)"
sed 's/"thickness"/"thicknes"/' "$SRC/arenas/open.json" >arena-typo.json
run_cli 1 simulate "$SRC/examples/snake.json" --arena arena-typo.json --seconds 0.1
expect_contains "$out" "arena-typo.json: /wall/thicknes: unknown key 'thicknes' (did you mean 'thickness'?)"
run_cli 0 simulate "$SRC/examples/snake.json" --arena arena-typo.json --seconds 0.1 --lenient
expect_contains "$out" "warning: arena-typo.json: /wall/thicknes"

# Simulation settings (export --sim), nested one level.
echo '{"servo": {"rangeDegg": 30}}' >sim-typo.json
run_cli 1 export "$SRC/examples/snake.json" --arduino ard --sim sim-typo.json
expect_contains "$out" "sim-typo.json: /servo/rangeDegg: unknown key 'rangeDegg' (did you mean 'rangeDeg'?)"
run_cli 0 validate sim-typo.json --lenient
expect_contains "$out" "sim-typo.json: ok (simulation settings"

# --- validate recognises the kind; wrong kinds are refused ----------------------------------------------
run_cli 0 validate "$SRC/presets/default.json" "$SRC/arenas/open.json" "$SRC/examples/spider.json" \
  "$SRC/examples/spider.robogen.json"
expect_contains "$out" "default.json: ok (experiment, mu 20"
expect_contains "$out" "open.json: ok (arena 'open'"
expect_contains "$out" "spider.json: ok (robot 'spider'"
expect_contains "$out" "spider.robogen.json: ok (RoboGen robot"
run_cli 1 simulate "$SRC/examples/snake.json" --arena "$SRC/presets/default.json"
expect_contains "$out" "default.json is an experiment file, not an arena"
run_cli 1 plan --arena "$SRC/presets/default.json" --goal 1,1
expect_contains "$out" "default.json is an experiment file, not an arena"
run_cli 1 evolve "$SRC/arenas/open.json" -o x.db
expect_contains "$out" "open.json is an arena file, not an experiment"
run_cli 1 simulate "$SRC/presets/default.json"
expect_contains "$out" "default.json is an experiment file, not a robot"
echo '[1, 2]' >list.json
run_cli 1 validate list.json
expect_contains "$out" "list.json: not a kind of file ReCoLab reads"

# --- time fields ----------------------------------------------------------------------------------------
for field in '"seconds": 1e9' '"timeStep": 1e-300' '"actuationHz": 1e-300'; do
  echo "{\"sim\": {$field}}" >t.json
  run_cli 1 evolve t.json -o t.db
  name=${field%%\":*}
  expect_contains "$out" "t.json: /sim/${name#\"}: must be in"
done
echo '{"sim": {"seconds": 0.01}}' >short.json
run_cli 1 validate short.json
expect_contains "$out" "/sim/seconds: 0.01 s is shorter than one control period (0.04 s): the evaluation would run no step"
run_cli 2 simulate "$SRC/examples/snake.json" --seconds 1e9
expect_contains "$out" "--seconds: must be in (0, 3600] simulated seconds, got 1e+09"

# Command-line numbers out of range are refused (they used to fall back to the experiment's value).
run_cli 2 evolve --preset default --generations -3 -o neg.db
expect_contains "$out" "--generations: must be in [0, 1000000], got -3"
[[ ! -e neg.db ]] || fail "a refused --generations left a database"
run_cli 2 evolve --preset default --episodes 0 -o neg.db
expect_contains "$out" "--episodes: must be in [1, 100000000], got 0"
run_cli 2 simulate "$SRC/examples/snake.json" --joint-solver exact
expect_contains "$out" "--joint-solver: must be \"articulated\", \"direct\" or \"sweeps\", got 'exact'"

# Every numeric option of every command refuses an out-of-range or non-finite value, naming the option,
# before any work starts (exit 2). Each case: OPTION VALUE COMMAND... (the option is appended).
snake=$SRC/examples/snake.json
"$CLI" random --seed 3 --parts 4:6 --brain ffn -o ffn.json -q
range_cases=(
  "--generations -3|evolve --preset default -o r.db" "--episodes 0|evolve --preset default -o r.db"
  "--threads -1|evolve --preset default -o r.db" "--threads 99999999999|evolve --preset default -o r.db"
  "--generations -1|resume missing.db" "--threads -2|resume missing.db" "--threads 5000|study missing.json -o st"
  "--episodes 0|learn ffn.json" "--episodes 1e9|learn ffn.json" "--episode-seconds 0|learn ffn.json"
  "--episode-seconds inf|learn ffn.json" "--alpha nan|learn ffn.json" "--alpha -1|learn ffn.json"
  "--beta 2|learn ffn.json" "--sigma 0|learn ffn.json --method stochastic" "--seed -4|learn ffn.json"
  "--baseline-steps 0|learn ffn.json --method stochastic"
  "--seconds 0|simulate $snake" "--seconds inf|simulate $snake" "--seed -1|simulate $snake"
  "--iterations 0|simulate $snake" "--iterations 100001|simulate $snake"
  "--cell 0|plan --goal A" "--radius -1|plan --goal A" "--radius nan|plan --goal A"
  "--seed -1|random -o x.json" "--max-parts -1|random -o x.json" "--max-parts 99999999|random -o x.json"
  "--max-parts -1|validate $snake" "--max-parts 99999999|validate $snake" "--generation -1|best missing.db"
  "--servo-range 400|export $snake --bom b.txt" "--actuation-hz 0|export $snake --bom b.txt"
  "--pitch -1|export $snake --bom b.txt"
  "--seconds 0|bench sim" "--iterations 0|bench sim" "--seconds inf|bench scaling" "--repeats 0|bench scaling"
  "--episodes 0|bench learn" "--episode-seconds -1|bench learn" "--parts 99|bench learn"
  "--iterations 0|bench learn" "--iterations 100001|bench learn" "--robots 0|bench evolve"
  "--threads 1|bench evolve"
  "--seconds 1e9|bench evolve" "--repeat 0|bench plan" "--radius -1|bench plan"
  "--parts 2x:5|random -o x.json" "--parts -1:5|random -o x.json" "--parts 5:3|random -o x.json"
  "--start 1x,2|plan --goal A" "--start nan,0|plan --goal A"
  "--eval-timeout 5x|evolve --preset default -o r.db --executor mpi"
)
for c in "${range_cases[@]}"; do
  opt=${c%%|*}; cmd=${c#*|}
  # shellcheck disable=SC2086
  run_cli 2 $cmd $opt
  expect_contains "$out" "${opt%% *}: "
done
[[ ! -e r.db && ! -e st && ! -e x.json && ! -e b.txt ]] || fail "a refused option left an output behind"
run_cli 1 plan --goal nan,0
expect_contains "$out" "goal 'nan,0': not a goal of arena 'open' (it has A) and not X,Y"
echo "ok: ${#range_cases[@]} out-of-range numeric options refused"
# A benchmark's refused option is followed by that benchmark's options, not by every target's.
run_cli 2 bench evolve --threads 1
expect_contains "$out" "--threads: must be in [2, 4096], got 1"
expect_contains "$out" "recolab-cli bench evolve [--preset NAME]"
[[ $out != *"bench TARGET"* && $out != *"bench sim [--json]"* ]] || fail "bench evolve's misuse printed other targets' usage: $out"
run_cli 2 bench nosuch
expect_contains "$out" "usage: recolab-cli bench TARGET"
echo "ok: a benchmark's misuse shows its own options"

# --- parser limits --------------------------------------------------------------------------------------
printf '{"ea": {"mu": 3},\n "sim": {"seconds": 1e309}}\n' >big.json
run_cli 1 validate big.json
expect_contains "$out" "big.json:2:"
expect_contains "$out" "number overflow"
python3 -c "print('{\"x\": ' + '[' * 100000 + ']' * 100000 + '}')" >deep.json
run_cli 1 validate deep.json
expect_contains "$out" "deep.json:1:262: nesting deeper than 256 levels of arrays and objects"
run_cli 1 evolve deep.json -o deep.db
expect_contains "$out" "deep.json:1:262: nesting deeper than 256"

# --- everything shipped still loads strictly ------------------------------------------------------------
mapfile -t shipped < <(ls "$SRC"/examples/*.json "$SRC"/presets/*.json "$SRC"/arenas/*.json "$SRC"/docs/*.json \
  "$SRC"/tests/data/robogen/*/robot.json "$SRC"/tests/data/robogen-parts/*/robot.json \
  "$SRC"/tests/data/robogen-text/*.txt "$SRC"/tests/data/robogen/flat-arena.json |
  grep -v 'docs/scaling.json')
# One shipped file fails for another reason, as before: a RoboGen-evolved robot with more sensors than the
# default constraints allow.
set +e
out=$("$CLI" validate -q "${shipped[@]}" 2>&1)
set -e
rest=$(grep -v -e "body: too many sensors" <<<"$out" || true)
[[ -z "$rest" ]] || fail "shipped files do not validate: $rest"
echo "inputs: all checks passed (${#shipped[@]} shipped files checked)"
