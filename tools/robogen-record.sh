#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Records RoboGen reference data (golden files) into tests/data/robogen/ for ReCoLab's RoboGen-fidelity tests.
#
# NOT run by CI: CI only reads the stored files. Re-run it by hand when the robot set or the trace format changes.
#
# Needs: RoboGen (lis-epfl/robogen 8b710b9) built with the trace patch by /work/shared/robogen/build-robogen.sh
# (binaries in ${ROBOGEN_DIR:-~/.cache/robogen}/build/), /work/shared/robogen/conf8.txt (flat terrain, racing,
# 8 s, dt 0.005 s, 25 Hz actuation), python3, c++ (builds tools/robogen/verify_body.cpp against RoboGen's
# librobogen.a into $ROBOGEN_DIR/build/robogen-verify-body: RoboGen's own self-intersection check).
#
# Usage:
#   bash tools/robogen-record.sh              # full set: rebuilds tests/data/robogen/ from scratch:
#                                             #   walkingStarfish (RoboGen's examples/walkingStarfish.json),
#                                             #   rand-NNN (tools/robogen/make_robots.py --seed 1 --count 60),
#                                             #   gait-* (hand-designed gaits from make_robots.py),
#                                             #   recolab-* (tools/robogen/recolab-exports/: random ReCoLab
#                                             #   robots written by `recolab-cli random --format robogen`),
#                                             #   evolved-* (tools/robogen/evolved/: best robots of short
#                                             #   robogen-evolver runs, configs evolConf-s*.txt there)
#   bash tools/robogen-record.sh --parts      # the part-type set: tests/data/robogen-parts/ from scratch, robots
#                                             #   from tools/robogen/make_part_robots.py (wheels, whegs,
#                                             #   rotators, the IMU-less core) and parts-cart.json
#                                             #   (RoboGen's example cart)
#   bash tools/robogen-record.sh A.json ...   # record (add or replace) just these robots; name = file name
#
# Per robot, tests/data/robogen/<name>/ holds robot.json, geom.txt, trace.csv (25 Hz), final.txt, fitness.txt;
# tests/data/robogen/index.csv lists name,parts,motors,sensors,fitness,displacement,moves (core xy displacement
# between the first and last trace rows, moves = displacement >= 0.05 m); skipped.txt lists robots RoboGen
# refused, that stopped early, blew up or self-intersect (see tools/robogen/record.py).
# Env: RG_OUT (output directory, default tests/data/robogen), ROBOGEN_DIR, RG_CONF (default /work/shared/robogen/conf8.txt), RG_SEED (1), RG_COUNT (60).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
D=${ROBOGEN_DIR:-$HOME/.cache/robogen}
viewer=$D/build/robogen-file-viewer
conf=${RG_CONF:-/work/shared/robogen/conf8.txt}
out=${RG_OUT:-$repo/tests/data/robogen}
[ -x "$viewer" ] || { echo "no $viewer: build RoboGen with /work/shared/robogen/build-robogen.sh first"; exit 1; }
[ -f "$conf" ] || { echo "no configuration $conf"; exit 1; }
# RoboGen's self-intersection check (BodyVerifier) for .json robots, built against the RoboGen build
verifier=$D/build/robogen-verify-body
if [ ! -x "$verifier" ] || [ "$here/robogen/verify_body.cpp" -nt "$verifier" ]; then
  echo "building $verifier"
  c++ -O2 -std=c++11 -DUSE_BOOST_RANDOM -I"$D/patched/src" -I"$D/build" "$here/robogen/verify_body.cpp" \
    -o "$verifier" "$D/build/librobogen.a" -lode -losg -losgViewer -losgDB -losgGA -losgUtil -losgTerrain \
    -lOpenThreads -lboost_date_time -lboost_graph -lboost_system -lboost_program_options -lboost_regex \
    -lboost_filesystem -lboost_timer -lboost_thread -lboost_serialization -lboost_chrono -lprotobuf -lpng -lz \
    -ljansson 2> "$D/build/verify-body.log" || { echo "cannot build it (see $D/build/verify-body.log)"; exit 1; }
fi
rec() { python3 "$here/robogen/record.py" --viewer "$viewer" --verifier "$verifier" --conf "$conf" --out "$out" "$@"; }
if [ "${1:-}" = "--parts" ]; then
  out=${RG_OUT:-$repo/tests/data/robogen-parts}
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  python3 "$here/robogen/make_part_robots.py" --out "$tmp"
  # RoboGen's example cart (tests/data/robogen-text/cart.txt) as RoboGen JSON (recolab-cli convert --to
  # robogen, without the "recolab" block RoboGen's reader would refuse)
  cp "$here/robogen/parts-cart.json" "$tmp/parts-cart.json"
  rec --reset "$tmp"/*.json
  exit
fi
if [ $# -gt 0 ]; then
  rec "$@"
  exit
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$D/src/examples/walkingStarfish.json" "$tmp/walkingStarfish.json"
cp "$here"/robogen/evolved/evolved-*.json "$tmp/"
cp "$here"/robogen/recolab-exports/recolab-*.json "$tmp/"
python3 "$here/robogen/make_robots.py" --out "$tmp" --seed "${RG_SEED:-1}" --count "${RG_COUNT:-60}"
rec --reset "$tmp"/*.json
