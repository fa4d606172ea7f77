#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Reproduces thesis Table XV (chapter 4: A* fitness against the basic goal fitness) with the ch4 preset and
# prints the table's rows for the runs it finds or makes. Runs that exist and are complete are reused;
# unfinished ones are resumed (identical results), so the script can be stopped and started again.
#
#   bash tools/reproduce-ch4.sh OUTDIR [--seeds "1 2 3"] [--scenarios "astar:A astar:B astar:C goal:A goal:B goal:C"]
#                                      [--generations N] [--threads N] [--cli PATH]
#
# A scenario is FITNESS:GOAL; goal A runs in the open arena (as in the thesis), B and C in thesis-obstacles.
# Needs recolab-cli (default: build/app/recolab-cli, else the one on PATH) and the sqlite3 command-line tool.
set -euo pipefail

usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[[ $# -ge 1 ]] || usage
out=$1
shift
seeds="1 2 3 4 5 6 7 8 9 10"
scenarios="astar:A astar:B astar:C goal:A goal:B goal:C"
generations=""
threads=0
here=$(cd "$(dirname "$0")/.." && pwd)
cli=$here/build/app/recolab-cli
[[ -x $cli ]] || cli=$(command -v recolab-cli || true)
while [[ $# -gt 0 ]]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --scenarios) scenarios=$2; shift 2 ;;
    --generations) generations=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --cli) cli=$2; shift 2 ;;
    *) usage ;;
  esac
done
[[ -n $cli && -x $cli ]] || { echo "reproduce-ch4: recolab-cli not found (build it, or pass --cli PATH)" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "reproduce-ch4: the sqlite3 command-line tool is needed" >&2; exit 1; }
mkdir -p "$out"

q() { sqlite3 -readonly "$1" "$2"; }

for sc in $scenarios; do
  fitness=${sc%%:*}
  goal=${sc##*:}
  arena=thesis-obstacles
  [[ $goal == A ]] && arena=open
  for seed in $seeds; do
    db=$out/ch4-$fitness-$goal-s$seed.db
    want=${generations:-100}
    if [[ -s $db ]]; then
      have=$(q "$db" "SELECT generation FROM run_state")
      if (( have < want )); then
        echo "== resuming $db at generation $have" >&2
        "$cli" resume "$db" --generations "$want" --threads "$threads" >/dev/null
      fi
    else
      echo "== $fitness to goal $goal ($arena), seed $seed" >&2
      "$cli" evolve --preset ch4 --arena "$arena" --goal "$goal" --fitness "$fitness" --seed "$seed" \
        ${generations:+--generations "$generations"} --threads "$threads" -o "$db" >/dev/null
    fi
  done
done

# The table: per scenario, over its seeds.
printf '| scenario | runs | success | first generation to reach goal (min / max over successes) | best fitness (max) | final best, mean ± sd over runs | worst population sd | generations |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for sc in $scenarios; do
  fitness=${sc%%:*}
  goal=${sc##*:}
  firsts=() bests=() worst_sd=0 runs=0 gens=""
  for seed in $seeds; do
    db=$out/ch4-$fitness-$goal-s$seed.db
    [[ -s $db ]] || continue
    runs=$((runs + 1))
    first=$(q "$db" "SELECT MIN(generation) FROM robots WHERE reached_goal = 1")
    [[ -n $first ]] && firsts+=("$first")
    last=$(q "$db" "SELECT generation FROM run_state")
    gens=$last
    bests+=("$(q "$db" "SELECT best FROM generations WHERE generation = $last")")
    worst_sd=$(python3 -c 'import sys; print(max(float(sys.argv[1]), float(sys.argv[2])))' "$worst_sd" \
      "$(q "$db" "SELECT MAX(stddev) FROM generations")")
  done
  [[ $runs -gt 0 ]] || continue
  python3 - "$fitness:$goal" "$runs" "$worst_sd" "$gens" "${#firsts[@]}" "${firsts[@]}" "${bests[@]}" <<'PY'
import statistics, sys
name, runs, worst_sd, gens, n = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4], int(sys.argv[5])
firsts = [int(x) for x in sys.argv[6:6 + n]]
bests = [float(x) for x in sys.argv[6 + n:]]
first = f"{min(firsts)} / {max(firsts)}" if firsts else "never"
sd = statistics.stdev(bests) if len(bests) > 1 else 0.0
print(f"| {name} | {runs} | {100 * len(firsts) / runs:.0f} % ({len(firsts)}/{runs}) | {first} | {max(bests):.2f} | "
      f"{statistics.mean(bests):.2f} ± {sd:.2f} | {worst_sd:.3f} | {gens} |")
PY
done
