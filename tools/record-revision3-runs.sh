#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Records the physics-revision-3 runs that tests/cli/revision3.sh resumes: for each experiment in
# tools/revision3/ (rev3-robot, rev3-bullet, rev3-learning), a complete run and the same run stopped after
# its first generation, written by ReCoLab 0.1 at commit 7c93dbb (physics revision 3, the last before robots
# were built as RoboGen builds them), into tests/data/runs/revision3-<name>-{full,partial}.db.
#
# Not run by CI (CI only reads the stored files). Needs a build of that commit's recolab-cli:
#   git worktree add /tmp/recolab-7c93dbb 7c93dbb
#   cmake -S /tmp/recolab-7c93dbb -B /tmp/recolab-7c93dbb/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
#     -DRECOLAB_BUILD_GUI=OFF -DRECOLAB_BUILD_TESTS=OFF -DRECOLAB_WITH_MPI=OFF
#   ninja -C /tmp/recolab-7c93dbb/build recolab-cli
# Usage: bash tools/record-revision3-runs.sh /tmp/recolab-7c93dbb/build/app/recolab-cli
set -euo pipefail
OLD=${1:?usage: record-revision3-runs.sh PATH-TO-REVISION-3-recolab-cli}
here=$(cd "$(dirname "$0")" && pwd)
out="$here/../tests/data/runs"
mkdir -p "$out"
for exp in "$here"/revision3/rev3-*.json; do
  name=revision3-$(basename "$exp" .json | sed 's/^rev3-//')
  rm -f "$out/$name-full.db" "$out/$name-partial.db"
  "$OLD" evolve "$exp" -o "$out/$name-full.db" --threads 2 > /dev/null
  "$OLD" evolve "$exp" -o "$out/$name-partial.db" --generations 1 --threads 2 > /dev/null
  echo "recorded $name"
done
