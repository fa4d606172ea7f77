#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Records the runs of an earlier physics revision that tests/cli/revisions.sh resumes: for each experiment in
# tools/revisionN/ (revN-robot, revN-bullet, revN-learning, as present), a complete run and the same run stopped
# after its first generation, written by the last build of that revision, into
# tests/data/runs/revisionN-<name>-{full,partial}.db. The builds:
#   revision 3: ReCoLab 0.1 at commit 7c93dbb (the last before robots were built as RoboGen builds them)
#   revision 4: ReCoLab 0.1 at commit 2807619 (the last with swept hinges and persistent contact points)
#   revision 5: ReCoLab 0.2.0 at commit 3dde0e4 (the last with contacts solved on the free bodies)
#   revision 6: ReCoLab 0.3.0 at commit a16f353 (the last with Bullet's own contacts on the bullet engine)
#   revision 10: ReCoLab 0.9.2 (0.9.3 at commit ed5ba42 computes the same; the last with the articulated rows
#                coupled from their responses)
#
# Not run by CI (CI only reads the stored files). Needs a build of that commit's recolab-cli, e.g.:
#   git worktree add /tmp/recolab-2807619 2807619
#   cmake -S /tmp/recolab-2807619 -B /tmp/recolab-2807619/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
#     -DRECOLAB_BUILD_GUI=OFF -DRECOLAB_BUILD_TESTS=OFF -DRECOLAB_WITH_MPI=OFF
#   ninja -C /tmp/recolab-2807619/build recolab-cli
# Usage: bash tools/record-revision-runs.sh REVISION PATH-TO-THAT-REVISION'S-recolab-cli
set -euo pipefail
REV=${1:?usage: record-revision-runs.sh REVISION PATH-TO-recolab-cli}
OLD=${2:?usage: record-revision-runs.sh REVISION PATH-TO-recolab-cli}
here=$(cd "$(dirname "$0")" && pwd)
out="$here/../tests/data/runs"
mkdir -p "$out"
for exp in "$here"/revision"$REV"/rev"$REV"-*.json; do
  name=revision$REV-$(basename "$exp" .json | sed "s/^rev$REV-//")
  rm -f "$out/$name-full.db" "$out/$name-partial.db"
  "$OLD" evolve "$exp" -o "$out/$name-full.db" --threads 2 > /dev/null
  "$OLD" evolve "$exp" -o "$out/$name-partial.db" --generations 1 --threads 2 > /dev/null
  echo "recorded $name"
done
