# SPDX-License-Identifier: GPL-3.0-or-later
# Sourced by the tests/cli scripts, after their `set -euo pipefail`:
#   . "$(dirname "$0")/../support/cli.sh" NAME
# The tools under test (CLI, SRC: from the test's environment), a scratch directory WORK (named after NAME,
# the working directory from here on, removed on exit) and the checks the scripts share.
CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-$1-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_contains() { grep -qF -- "$2" <<<"$1" || fail "expected '$2' in: $1"; }
# run_cli EXPECTED-STATUS ARGS...: runs recolab-cli, sets $out (stdout+stderr), checks the exit status.
run_cli() {
  local expected=$1
  shift
  set +e
  out=$("$CLI" "$@" 2>&1)
  local rc=$?
  set -e
  [[ $rc -eq $expected ]] || fail "recolab-cli $*: expected exit status $expected, got $rc: $out"
}
