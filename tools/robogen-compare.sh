#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Compares ReCoLab against the RoboGen reference data in tests/data/robogen/ (see its README.md): per robot the
# geometry at t = 0 (part roots, hinge axes), the 8 s core displacement and racing fitness, the per-joint RMS
# of the hinge angles; then the correlations over the robots that move, and over the ones RoboGen reproduces
# itself from every perturbed start of sensitivity.csv (the target: each within +-25 %). A thin wrapper around
# tools/robogen/compare.py, which does the work; every argument is passed on to it.
#
# Needs: a built recolab-cli (cmake --build build --target recolab-cli; default build/app/recolab-cli, else
# pass --cli PATH) and python3. Does NOT need RoboGen: it reads the stored recordings. Recording new reference
# robots does need RoboGen: tools/robogen-record.sh.
#
# The same checks run in CI as tests/core/sim/robogen_fidelity_test.cpp (test_sim, RobogenFidelity.*).
#
# Usage:
#   bash tools/robogen-compare.sh                          # every recorded robot, ReCoLab's engine
#   bash tools/robogen-compare.sh --engine bullet          # the Bullet reference engine
#   bash tools/robogen-compare.sh walkingStarfish rand-006 # just these robots
#   bash tools/robogen-compare.sh --json out.json          # also write the per-robot results as JSON
#   options: [--cli PATH] [--engine recolab|bullet] [--data DIR] [--json OUT] [NAME ...]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
exec python3 "$here/robogen/compare.py" "$@"
