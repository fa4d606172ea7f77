#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The MPI executor: with mpirun -np 3 on localhost a small experiment gives a database identical to the
# threaded run's; a worker killed mid-run (SIGKILL) is detected by the evaluation timeout, its robots are
# re-queued, and the run completes with the same results; a worker slower than the timeout is kept alive by its
# heartbeats; every mpirun ends by itself (each is bounded by `timeout`, so a hang fails here with its log);
# `bench mpi` reports throughput and message cost.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
command -v mpirun >/dev/null || { echo "FAIL: mpirun (openmpi-bin) is needed" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Keep OpenMPI on shared memory within this machine.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-mpi-XXXXXX")
trap 'pkill -9 -f "$WORK" 2>/dev/null || true; rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
LIMIT=240  # s for any one mpirun; the slowest takes about 15 s on an idle 2-core machine

# The pid of MPI rank R of the run on exp.json writing DB, once that run has committed a generation (empty if
# none appears within 30 s).
rank_pid() {
  local rank=$1 db=$2 found="" gen pid
  for _ in $(seq 1 300); do
    for pid in $(pgrep -f "recolab-cli evolve $WORK/exp.json" || true); do
      if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then found=$pid; fi
    done
    gen=-1
    [[ -s $db ]] && gen=$(sqlite3 -readonly "$db" "SELECT generation FROM run_state" 2>/dev/null || echo -1)
    [[ -n $found && ${gen:--1} -ge 0 ]] && break
    sleep 0.1
  done
  echo "$found"
}

GENERATIONS=10
cat > exp.json <<JSON
{"name": "mpi-tiny", "seed": 11,
 "ea": {"mu": 6, "lambda": 6, "generations": $GENERATIONS},
 "body": {"minParts": 3, "maxParts": 8},
 "sim": {"seconds": 20.0},
 "arena": "open", "goal": "A", "fitness": {"name": "goal"}}
JSON

dump() {
  sqlite3 "$1" "SELECT id, generation, parents, operators, origin, hex(genome), genome_base, genome_depth, fitness,
                       terms, reached_goal, reach_time, valid, reason, fitness_before, fitness_after, learning,
                       hex(episode_rewards) FROM robots ORDER BY id;
                SELECT * FROM populations ORDER BY generation, rank;
                SELECT generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, invalid
                  FROM generations ORDER BY generation;
                SELECT * FROM run_state;"
}

# Reference: the threaded executor, one thread.
"$CLI" evolve exp.json --threads 1 -o "$WORK/threads.db" > threads.log
dump threads.db > threads.dump
[[ -s threads.dump ]] || fail "empty reference dump"

# Three ranks (two workers) on two cores.
timeout $LIMIT mpirun --oversubscribe -np 3 "$CLI" evolve "$WORK/exp.json" --executor mpi -o "$WORK/mpi.db" \
  > mpi.log 2>&1 || { cat mpi.log; fail "mpirun evolve failed (status $?; 124 = did not end in $LIMIT s)"; }
grep -q "MPI executor with 2 worker" mpi.log || { cat mpi.log; fail "the MPI executor did not start with 2 workers"; }
dump mpi.db > mpi.dump
diff -q threads.dump mpi.dump >/dev/null || { diff threads.dump mpi.dump | head -20; fail "MPI database differs from the threaded one"; }
echo "ok: mpirun -np 3 gives the threaded run's database"

# A worker killed mid-run: the survivors (and rank 0 if needed) finish the run with identical results.
timeout $LIMIT mpirun --oversubscribe --enable-recovery -np 3 "$CLI" evolve "$WORK/exp.json" --executor mpi \
  --eval-timeout 3 -o "$WORK/killed.db" > killed.log 2>&1 &
job=$!
victim=$(rank_pid 2 "$WORK/killed.db")
[[ -n "$victim" ]] || { kill $job 2>/dev/null; cat killed.log; fail "could not find worker rank 2"; }
kill -9 "$victim" || { wait $job; cat killed.log; fail "worker rank 2 ended before it could be killed"; }
echo "killed worker rank 2 (pid $victim) after generation $(sqlite3 -readonly "$WORK/killed.db" "SELECT generation FROM run_state" 2>/dev/null || echo "?")"
wait $job || { st=$?; cat killed.log; fail "the run did not survive a killed worker (status $st; 124 = hung)"; }
grep -q "declared lost" killed.log || { cat killed.log; fail "the lost worker was not reported"; }
dump killed.db > killed.dump
diff -q threads.dump killed.dump >/dev/null || { diff threads.dump killed.dump | head -20; fail "results changed after a worker was killed"; }
echo "ok: a killed worker is detected, its robots re-queued, results identical"

# A worker slower than the timeout is not lost: each evaluation takes about 2 s, the timeout is 1 s, and the
# heartbeats (every 0.25 s) keep both workers in service.
cat > slow.json <<JSON
{"name": "mpi-slow", "seed": 5, "ea": {"mu": 2, "lambda": 2, "generations": 1},
 "body": {"minParts": 6, "maxParts": 10}, "sim": {"seconds": 600.0}, "arena": "open", "goal": "A",
 "fitness": {"name": "goal"}}
JSON
"$CLI" evolve slow.json --threads 2 -o "$WORK/slow-threads.db" > slow-threads.log
timeout $LIMIT mpirun --oversubscribe --enable-recovery -np 3 "$CLI" evolve "$WORK/slow.json" --executor mpi \
  --eval-timeout 1 -o "$WORK/slow-mpi.db" > slow.log 2>&1 || { cat slow.log; fail "slow mpirun failed (status $?)"; }
! grep -q "declared lost" slow.log || { cat slow.log; fail "a slow but living worker was declared lost"; }
dump slow-threads.db > slow-threads.dump
dump slow-mpi.db > slow-mpi.dump
diff -q slow-threads.dump slow-mpi.dump >/dev/null || fail "slow MPI run differs from the threaded one"
echo "ok: workers slower than --eval-timeout stay in service through their heartbeats"

# Benchmark runs and reports the message cost.
out=$(timeout $LIMIT mpirun --oversubscribe -np 2 "$CLI" bench mpi --robots 4 --seconds 1 --json 2>/dev/null | tail -1)
python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["workers"] == 1 and d["messageRoundTrip"] > 0 and d["evaluationsPerSecond"] > 0, d' "$out" \
  || fail "bench mpi output: $out"
echo "ok: bench mpi: $out"

# Rank 0 killed under --enable-recovery (which keeps the job alive): the workers hear no keep-alive from it
# and leave within max(10 s, 4 x --eval-timeout) = 12 s, instead of waiting for ever.
timeout $LIMIT mpirun --oversubscribe --enable-recovery -np 3 "$CLI" evolve "$WORK/exp.json" --executor mpi \
  --eval-timeout 3 -o "$WORK/root-killed.db" > root-killed.log 2>&1 &
job=$!
root=$(rank_pid 0 "$WORK/root-killed.db")
[[ -n "$root" ]] || { kill $job 2>/dev/null; cat root-killed.log; fail "could not find rank 0"; }
workers="$(rank_pid 1 "$WORK/root-killed.db") $(rank_pid 2 "$WORK/root-killed.db")"
[[ $(wc -w <<<"$workers") == 2 ]] || { kill $job 2>/dev/null; cat root-killed.log; fail "could not find both workers"; }
kill -9 "$root" || { wait $job; cat root-killed.log; fail "rank 0 ended before it could be killed"; }
start=$(date +%s)
wait $job || true
took=$(( $(date +%s) - start ))
# --enable-recovery keeps the job alive, so mpirun ends only once both workers have left by themselves. Each
# says so on stderr, but mpirun may end before it has forwarded the last worker's line (seen once on a loaded
# machine), so the processes are what is checked: both are gone, and at least one line says why.
grep -q "rank 0 is gone; leaving" root-killed.log || { cat root-killed.log; fail "the workers did not notice rank 0 was gone"; }
for pid in $workers; do
  ! kill -0 "$pid" 2>/dev/null || { cat root-killed.log; fail "worker pid $pid is still running after rank 0 was killed"; }
done
(( took < 60 )) || fail "the workers took $took s to leave after rank 0 was killed"
! pgrep -f "recolab-cli evolve $WORK/exp.json" >/dev/null || fail "a worker is still running after rank 0 was killed"
echo "ok: rank 0 killed: both workers left by themselves after $took s"

# A study over MPI: every run's summary equals the threaded study's (the sitting's fields aside).
cat > study.json <<JSON
{"format": "recolab-study", "name": "mpi-study", "base": {"experiment": "$WORK/exp.json"},
 "budget": {"generations": 2}, "seeds": [1, 2],
 "factors": [{"name": "mu", "levels": [{"label": "m4", "set": {"/ea/mu": 4, "/ea/lambda": 4}}]}]}
JSON
"$CLI" study study.json -o "$WORK/study-threads" --threads 1 > study-threads.log
timeout $LIMIT mpirun --oversubscribe -np 3 "$CLI" study "$WORK/study.json" -o "$WORK/study-mpi" --executor mpi \
  > study-mpi.log 2>&1 || { cat study-mpi.log; fail "mpirun study failed (status $?)"; }
for r in m4-s1 m4-s2; do
  same=$(python3 - "$WORK/study-threads/runs/$r.json" "$WORK/study-mpi/runs/$r.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for s in (a, b):
    for k in ("wallSeconds", "machine", "finished"):
        s.pop(k)
print(a == b)
PY
)
  [[ $same == True ]] || fail "study run $r over MPI differs from the threaded study"
done
echo "ok: a study over MPI gives the threaded study's summaries"
