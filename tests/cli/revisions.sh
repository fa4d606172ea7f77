#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs stored with earlier physics revisions resume on their own physics with identical results: revision 3
# (ReCoLab 0.1 at commit 7c93dbb, before robots were built as RoboGen builds them), revision 4 (at commit
# 2807619, before hinges were solved directly and contact points found anew each step) and revision 5
# (ReCoLab 0.2.0 at commit 3dde0e4, before contacts were solved on the articulated robot), revision 6 on the
# bullet engine (ReCoLab 0.3.0 at commit a16f353, before the bullet engine had RoboGen's contacts) and revision 10
# (ReCoLab 0.9.2, before the articulated rows were coupled through the hinge factor). tests/data/runs/
# holds, for each of a few tiny experiments (recolab engine, bullet engine, lifetime learning), a complete run
# (<name>-full.db) and the same run stopped after its first generation (<name>-partial.db), both written by
# that revision's build (tools/record-revision-runs.sh). Resuming the partial run with this build must give
# exactly the complete one, and say nothing about other physics.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" revisions  # CLI, SRC, WORK (the working directory), fail
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 command-line tool is needed" >&2; exit 1; }

dump() {  # everything that must be identical (timing columns and the run's status left out)
  sqlite3 "$1" "SELECT id, generation, parents, operators, origin, genome, fitness, terms, reached_goal, reach_time,
                       valid, reason, fitness_before, fitness_after, learning, hex(episode_rewards) FROM robots ORDER BY id;
                SELECT * FROM populations ORDER BY generation, rank;
                SELECT generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, invalid
                  FROM generations ORDER BY generation;
                SELECT * FROM run_state;"
}

for name in revision3-robot revision3-bullet revision3-learning revision4-robot revision4-learning revision5-robot \
  revision5-learning revision6-bullet revision10-robot revision10-learning; do
  rev=${name#revision}
  rev=${rev%%-*}
  full="$SRC/tests/data/runs/$name-full.db"
  [[ -f "$full" && -f "$SRC/tests/data/runs/$name-partial.db" ]] || fail "missing recorded run $name"
  cp "$SRC/tests/data/runs/$name-partial.db" resumed.db
  [[ $(sqlite3 resumed.db "SELECT value FROM meta WHERE key = 'physics_revision'") == "$rev" ]] || fail "$name: not a revision $rev run"
  generations=$(sqlite3 "$full" "SELECT MAX(generation) FROM generations")
  "$CLI" resume resumed.db --generations "$generations" --threads 2 > resume.out 2> resume.err ||
    { cat resume.err >&2; fail "$name: resume failed"; }
  ! grep -q "warning" resume.err || fail "$name: resuming a revision $rev run warned: $(cat resume.err)"
  grep -q "computed with physics revision $rev[ ;].*resumes and replays on that revision's physics" resume.err ||
    fail "$name: resuming did not say which physics it resumes on: $(cat resume.err)"
  # It stays as its build wrote it: that build's schema version (1 before 0.3.0: genomes as JSON text; 2:
  # compressed), so the dumps compare the genomes as they are, byte for byte, and that build can still read
  # the resumed run.
  schema=$(sqlite3 "$full" "SELECT value FROM meta WHERE key = 'schema_version'")
  [[ $(sqlite3 resumed.db "SELECT value FROM meta WHERE key = 'schema_version'") == "$schema" ]] ||
    fail "$name: resuming changed the run's schema version from $schema"
  [[ $schema != 1 || $(sqlite3 resumed.db "SELECT COUNT(*) FROM robots WHERE typeof(genome) != 'text'") == 0 ]] ||
    fail "$name: resuming changed how the run stores its genomes"
  dump "$full" > full.dump
  dump resumed.db > resumed.dump
  [[ $(wc -l < full.dump) -gt 10 ]] || fail "$name: the recorded run is nearly empty"
  diff full.dump resumed.dump > /dev/null ||
    { diff full.dump resumed.dump | head -20 >&2; fail "$name: resumed revision $rev run differs from the recorded one"; }
  # Its best robot can still be written out.
  "$CLI" best resumed.db -o best.json > /dev/null
  echo "ok $name: generations 1..$generations recomputed identically"
done
