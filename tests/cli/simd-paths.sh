#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The recolab engine's vectorised solver gives the same bits on AVX as on SSE2 (RECOLAB_SIMD=sse2 forces the
# SSE2 path on a CPU that has AVX): the trajectories of RoboGen's starfish, a robot RoboGen evolved, a
# chaotic random robot and the rotator rolling a brick, 8 s each, and a 100 s chapter 4 evaluation, are
# written identically by both paths. A chaotic robot turns any difference of one bit into visible digits.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" simd  # CLI, SRC, WORK (the working directory), fail

grep -qw avx /proc/cpuinfo || echo "note: this CPU has no AVX, so both runs take the SSE2 path"
data=$SRC/tests/data
for robot in robogen/walkingStarfish robogen/evolved-s11-g20 robogen/rand-015 robogen-parts/parts-mixed; do
  arena=$data/${robot%%/*}/flat-arena.json
  "$CLI" simulate "$data/$robot/robot.json" --arena "$arena" --trajectory avx.csv > avx.out
  RECOLAB_SIMD=sse2 "$CLI" simulate "$data/$robot/robot.json" --arena "$arena" --trajectory sse2.csv > sse2.out
  [[ $(wc -l < avx.csv) -gt 100 ]] || fail "$robot: the trajectory is nearly empty"
  cmp -s avx.csv sse2.csv || { diff avx.csv sse2.csv | head -5 >&2; fail "$robot: AVX and SSE2 paths differ"; }
  cmp -s <(grep -v '^trajectory:' avx.out) <(grep -v '^trajectory:' sse2.out) ||
    fail "$robot: AVX and SSE2 paths report differently"
  echo "ok $robot: AVX and SSE2 trajectories identical"
done
# A random 14-part body that travels 0.8 m in 100 s among the thesis arena's obstacles: many contact rows.
"$CLI" random --seed 7 --parts 14:16 -o random.json > /dev/null
"$CLI" simulate random.json --arena thesis-obstacles --seconds 100 --trajectory avx.csv > avx.out
RECOLAB_SIMD=sse2 "$CLI" simulate random.json --arena thesis-obstacles --seconds 100 --trajectory sse2.csv > sse2.out
cmp -s avx.csv sse2.csv || fail "random robot, 100 s: AVX and SSE2 paths differ"
echo "ok random robot, 100 s: AVX and SSE2 trajectories identical"
