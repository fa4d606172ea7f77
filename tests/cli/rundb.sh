#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Fault tests of the run database through the command-line tools (listed in docs/reliability.md):
#  - the main file alone holds every committed generation (copied mid-run without its -wal), and a finished
#    run is one file (no -wal, -shm or lock file beside it);
#  - one writer per database: a second `evolve --force` or `resume` on a database being written is refused
#    at once naming the writer's PID, and the first run finishes intact; a writer killed with SIGKILL does
#    not block the next one;
#  - read-only storage: a finished run in a read-only directory (555, file 444) is read by best, stats and
#    lineage as an unprivileged user (the suite runs as root, where permissions do not stop anything);
#  - damage is detected and named: header damage, a file failing the integrity check (resume refuses it and
#    leaves it untouched), a compressed genome that does not decompress (the robot is named).
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" rundb  # CLI, SRC, WORK (the working directory), fail, run_cli
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }
# On exit also stop a writer still running and make read-only test directories removable.
cleanup() {
  [[ -n "${pid:-}" ]] && kill -KILL "$pid" 2>/dev/null || true
  chmod -R u+w "$WORK" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

expect_lacks() { ! grep -qF -- "$2" <<<"$1" || fail "did not expect '$2' in: $1"; }
generation_of() {
  [[ -s "$1" ]] && sqlite3 -readonly "$1" "SELECT generation FROM run_state" 2>/dev/null || echo -1
}
dump() {
  sqlite3 "$1" "SELECT id, generation, parents, hex(genome), genome_base, genome_depth, fitness, terms, valid
                  FROM robots ORDER BY id;
                SELECT * FROM populations ORDER BY generation, rank;
                SELECT generation, best, mean, stddev, worst, diversity FROM generations ORDER BY generation;
                SELECT * FROM run_state;"
}

# Long enough (about 3 s on one idle core at physics revision 9; 10 s evaluations ran 1.3 s) that the run is
# still writing while the copy and the second writers are tried.
GENERATIONS=30
cat > exp.json <<JSON
{"name": "rundb-faults", "seed": 7,
 "ea": {"mu": 4, "lambda": 4, "generations": $GENERATIONS},
 "body": {"minParts": 3, "maxParts": 6},
 "sim": {"seconds": 20.0},
 "arena": "open", "fitness": {"name": "distance"}}
JSON

# --- a run being written: copied alone, and a second writer -------------------------------------------
"$CLI" evolve exp.json --threads 1 -o run.db > run.log 2>&1 &
pid=$!
for _ in $(seq 1 1500); do
  [[ $(generation_of run.db) -ge 2 ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
kill -0 "$pid" 2>/dev/null || fail "the run ended before the checks: $(cat run.log)"

# The main file alone (no -wal beside the copy) is a valid run with every committed generation.
mkdir copy
seen=$(generation_of run.db)
cp run.db copy/run.db
# A copy that overlapped the few milliseconds of a checkpoint may be torn (pages of two generations); that
# is not the fault tested here, so such a copy is taken again (an incomplete main file is not torn: it
# fails below).
for _ in 1 2 3; do
  [[ $(sqlite3 -readonly copy/run.db "PRAGMA quick_check" 2>/dev/null || true) != ok &&
     $(sqlite3 -readonly copy/run.db "SELECT count(*) FROM sqlite_master" 2>/dev/null || echo 0) -gt 0 ]] || break
  echo "copy taken during a checkpoint, copying again"
  cp run.db copy/run.db
done
run_cli 0 stats copy/run.db
expect_lacks "$out" "not a ReCoLab run database"
copied=$(sqlite3 -readonly copy/run.db "SELECT generation FROM run_state")
[[ $copied -ge $seen ]] || fail "the copy of run.db holds generation $copied, the run had committed $seen"
[[ $(sqlite3 -readonly copy/run.db "SELECT count(*) FROM generations") -eq $((copied + 1)) ]] ||
  fail "the copy lacks generations"
run_cli 0 best copy/run.db

# A second writer is refused at once, names the writer, and deletes nothing.
t0=$(date +%s)
run_cli 1 evolve exp.json --threads 1 -o run.db --force
expect_contains "$out" "another process is writing"
expect_contains "$out" "PID $pid"
expect_lacks "$out" "finished"
run_cli 1 resume run.db --threads 1
expect_contains "$out" "another process is writing"
expect_contains "$out" "PID $pid"
expect_lacks "$out" "resuming"
(($(date +%s) - t0 <= 5)) || fail "the second writers were not refused at once"
kill -0 "$pid" 2>/dev/null || fail "the first run ended before the second writers were tried; make it longer"
[[ -s run.db ]] || fail "--force deleted the database being written"

set +e
wait "$pid"
rc=$?
set -e
pid=
[[ $rc -eq 0 ]] || fail "the first run failed ($rc): $(cat run.log)"
expect_contains "$(cat run.log)" "finished generation $GENERATIONS"
for f in run.db-wal run.db-shm run.db-journal run.db.lock; do
  [[ ! -e $f ]] || fail "$f left beside a finished run"
done
[[ $(sqlite3 -readonly run.db "PRAGMA journal_mode") == delete ]] || fail "a finished run is still in WAL mode"
# Intact: identical to the same run computed alone.
"$CLI" evolve exp.json --threads 2 -o ref.db > /dev/null
[[ "$(dump run.db)" == "$(dump ref.db)" ]] || fail "the run written beside refused writers differs from a run alone"
echo "copy mid-run and second writers: ok"

# --- a writer killed with SIGKILL leaves no lock behind --------------------------------------------------
"$CLI" evolve exp.json --threads 1 -o killed.db > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 1500); do
  [[ $(generation_of killed.db) -ge 1 ]] && break
  sleep 0.02
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
pid=
# Kept as the crash left it (main file and -wal) for the read-only checks below.
mkdir crash
cp killed.db crash/crashed.db
[[ -e killed.db-wal ]] && cp killed.db-wal crash/crashed.db-wal
run_cli 0 resume killed.db --threads 2 --generations 3
expect_contains "$out" "resuming"
echo "SIGKILL releases the writer lock: ok"

# --- read-only storage, read by a user who may not write there -------------------------------------------
if [[ $(id -u) -eq 0 ]] && command -v setpriv >/dev/null; then
  as_nobody() { setpriv --reuid=nobody --regid=nogroup --clear-groups -- "$@"; }
  chmod 755 "$WORK"
  best_id=$(sqlite3 -readonly run.db "SELECT robot_id FROM populations WHERE generation = $GENERATIONS AND rank = 0")
  mkdir ro
  cp run.db ro/run.db
  # A crashed run (WAL mode, its -wal beside it), and a run finished by an earlier version (WAL mode).
  cp crash/* ro/
  cp "${RECOLAB_SOURCE_DIR:?}/tests/data/runs/revision3-robot-full.db" ro/earlier.db
  chmod 444 ro/*
  chmod 555 ro
  listing=$(ls ro)
  as_nobody true || fail "cannot run as nobody"
  for db in ro/run.db ro/crashed.db ro/earlier.db; do
    set +e
    s=$(as_nobody "$CLI" stats "$db" 2>&1)
    rc_s=$?
    b=$(as_nobody "$CLI" best "$db" --json 2>&1)
    rc_b=$?
    set -e
    [[ $rc_s -eq 0 ]] || fail "stats on read-only $db: $s"
    [[ $rc_b -eq 0 ]] || fail "best on read-only $db: $b"
  done
  expect_contains "$(as_nobody "$CLI" stats ro/run.db)" "last complete $GENERATIONS, status finished"
  expect_contains "$(as_nobody "$CLI" lineage ro/run.db "$best_id")" "in the lineage of $best_id"
  [[ $(ls ro) == "$listing" ]] || fail "reading changed the read-only directory: $(ls ro)"
  echo "read-only storage: ok"
else
  echo "read-only storage: skipped (needs root and setpriv to read as another user)"
fi

# --- damage is detected and named ------------------------------------------------------------------------
cp ref.db header.db
printf 'garbage garbage!' | dd of=header.db bs=1 seek=0 conv=notrunc status=none
for c in stats best resume; do
  run_cli 1 "$c" header.db
  expect_contains "$out" "header.db: damaged SQLite file"
  expect_lacks "$out" "not a ReCoLab run database"
done

# A damaged page (the b-tree of the parent index): resume refuses it, and leaves the file as it was.
cp ref.db broken.db
page_size=$(sqlite3 broken.db "PRAGMA page_size")
root=$(sqlite3 broken.db "SELECT rootpage FROM sqlite_master WHERE name = 'robot_parents_by_parent'")
head -c 16 /dev/zero | tr '\0' '\377' | dd of=broken.db bs=1 seek=$(((root - 1) * page_size)) conv=notrunc status=none
cp broken.db broken.orig
run_cli 1 resume broken.db --generations $((GENERATIONS + 2))
expect_contains "$out" "broken.db: damaged SQLite file"
expect_contains "$out" "integrity check"
cmp -s broken.db broken.orig || fail "resume changed a damaged database"
[[ ! -e broken.db-wal && ! -e broken.db.lock ]] || fail "resume left files beside a damaged database"

# A compressed genome that does not decompress: its tail cut, 977 NUL bytes instead; the robot is named.
cp ref.db genome.db
best_id=$(sqlite3 genome.db "SELECT robot_id FROM populations WHERE generation = $GENERATIONS AND rank = 0")
[[ $(sqlite3 genome.db "SELECT typeof(genome) FROM robots WHERE id = $best_id") == blob ]] || fail "the genome is not stored compressed"
sqlite3 genome.db "UPDATE robots SET genome = CAST(substr(genome, 1, length(genome) / 2) || zeroblob(977) AS BLOB) WHERE id = $best_id"
[[ $(sqlite3 genome.db "SELECT typeof(genome) = 'blob' AND length(genome) > 977 FROM robots WHERE id = $best_id") == 1 ]] || fail "could not damage the genome"
run_cli 1 best genome.db
expect_contains "$out" "genome.db: robot $best_id"
expect_contains "$out" "damaged"
run_cli 1 lineage genome.db "$best_id"
expect_contains "$out" "genome.db: robot $best_id"
# A text genome (as runs written before genomes were compressed store it) that does not parse: the same.
cp "$SRC/tests/data/runs/revision5-robot-full.db" textgenome.db
text_id=$(sqlite3 textgenome.db "SELECT robot_id FROM populations WHERE rank = 0 ORDER BY generation DESC LIMIT 1")
sqlite3 textgenome.db "UPDATE robots SET genome = CAST(substr(genome, 1, length(genome) / 2) || CAST(zeroblob(977) AS TEXT) AS TEXT) WHERE id = $text_id"
[[ $(sqlite3 textgenome.db "SELECT typeof(genome) = 'text' AND length(CAST(genome AS BLOB)) > 977 FROM robots WHERE id = $text_id") == 1 ]] || fail "could not damage the text genome"
run_cli 1 best textgenome.db
expect_contains "$out" "textgenome.db: robot $text_id"
expect_contains "$out" "damaged"
echo "damage detected and named: ok"
echo "rundb.sh: all checks passed"
