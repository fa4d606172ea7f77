#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Records RoboGen's t = 0 body poses at full precision: tests/data/robogen/<robot>/geom-precise.txt for every
# recorded robot (every <robot>/robot.json under the data directory), for the float-build tests
# (tests/core/body/robogen_build_test.cpp: body::robogenBuildPoses against RoboGen's own numbers).
#
# NOT run by CI: CI only reads the stored files. Re-run it by hand when the robot set changes (after
# tools/robogen-record.sh) or the format below changes.
#
# Needs: RoboGen (lis-epfl/robogen 8b710b9) built with the trace patch by /work/shared/robogen/build-robogen.sh
# plus tools/robogen/geom-precise.patch (see its header; the script applies it and rebuilds the viewer when
# the patched source lacks it), /work/shared/robogen/conf8.txt. About 0.1 s per robot: with RG_GEOM_ONLY the
# viewer exits right after writing the geometry, before the first physics step.
#
# Usage:
#   bash tools/robogen-record-geometry.sh            # every robot under tests/data/robogen/
#   bash tools/robogen-record-geometry.sh --parts    # every robot under tests/data/robogen-parts/
#   bash tools/robogen-record-geometry.sh DIR ...    # just these robot directories (each holding robot.json)
#
# geom-precise.txt (all numbers %.17g, world coordinates after Scenario::init, i.e. after RoboGen's two
# connect passes, the placement on the ground and the fixed-joint merging):
#   B part index  gx gy gz  gqx gqy gqz gqw  bx by bz  bqx bqy bqz bqw
#     every part body (geom) in RoboGen's order: centre and attitude (quaternion x y z w) of the geom, then
#     centre and attitude of the ODE body it is on (the composite body's centre of mass after merging);
#   H part  body1_part body1_index  body2_part body2_index  a1x a1y a1z  a2x a2y a2z  axx axy axz  angle
#     every hinge joint once (ActiveHinge / PassiveHinge parts): its two ODE bodies (each named by the first
#     part body on it), the anchor relative to body 1 and relative to body 2 as ODE stores them (world
#     coordinates; they differ when the joint starts violated), the axis relative to body 1, the hinge angle.
# Env: ROBOGEN_DIR (default ~/.cache/robogen), RG_CONF (default /work/shared/robogen/conf8.txt).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
D=${ROBOGEN_DIR:-$HOME/.cache/robogen}
viewer=$D/build/robogen-file-viewer
conf=${RG_CONF:-/work/shared/robogen/conf8.txt}
[ -x "$viewer" ] || { echo "no $viewer: build RoboGen with /work/shared/robogen/build-robogen.sh first"; exit 1; }
[ -f "$conf" ] || { echo "no configuration $conf"; exit 1; }
if ! grep -q RG_GEOM_PRECISE "$D/patched/src/Simulator.cpp"; then
  echo "applying tools/robogen/geom-precise.patch to $D/patched and rebuilding the viewer"
  (cd "$D/patched" && patch -p1 -s < "$here/robogen/geom-precise.patch")
  make -C "$D/build" robogen-file-viewer > "$D/build/geom-precise-make.log" 2>&1 \
    || { echo "build failed (see $D/build/geom-precise-make.log)"; exit 1; }
fi
if [ "${1:-}" = "--parts" ]; then
  set -- "$repo"/tests/data/robogen-parts/*/
elif [ $# -eq 0 ]; then
  set -- "$repo"/tests/data/robogen/*/
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0
for dir in "$@"; do
  dir=${dir%/}
  [ -f "$dir/robot.json" ] || continue
  rm -f "$tmp/geom"
  (cd "$tmp" && RG_TRACE="$tmp/trace" RG_GEOM_PRECISE="$tmp/geom" RG_GEOM_ONLY=1 \
    "$viewer" "$dir/robot.json" "$conf" --no-visualization > "$tmp/log" 2>&1) || true
  if [ ! -s "$tmp/geom" ]; then
    echo "FAILED $(basename "$dir") (viewer output: $(tail -n 3 "$tmp/log" | tr '\n' ' '))"
    exit 1
  fi
  cp "$tmp/geom" "$dir/geom-precise.txt"
  n=$((n + 1))
done
echo "recorded geom-precise.txt for $n robots"
