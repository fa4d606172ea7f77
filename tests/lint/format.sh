#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# House style: every C++ file of the project is formatted with the repository's .clang-format.
# Fails naming each file clang-format would change (fix with: clang-format -i FILE).
set -euo pipefail
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
command -v "$CLANG_FORMAT" >/dev/null || { echo "FAIL: $CLANG_FORMAT is needed (package clang-format)" >&2; exit 1; }
cd "$SRC"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else
  mapfile -t files < <(find app core widgets tests -name '*.cpp' -o -name '*.hpp')
fi
[[ ${#files[@]} -gt 100 ]] || { echo "FAIL: only ${#files[@]} C++ files found under $SRC" >&2; exit 1; }
# Checked in batches (one clang-format process per file costs a start-up each: 33 s against 2 s for the
# tree); a file it would change is reported as "FILE:LINE:COL: error: code should be clang-formatted".
log=$(printf '%s\0' "${files[@]}" | xargs -0 -P "$(nproc)" -n 40 "$CLANG_FORMAT" --dry-run -Werror 2>&1 >/dev/null) || true
mapfile -t bad < <(printf '%s\n' "$log" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)
if [[ ${#bad[@]} -gt 0 ]]; then
  printf 'not formatted: %s\n' "${bad[@]}" >&2
  exit 1
fi
if [[ -n $log ]]; then
  printf '%s\n' "$log" >&2
  echo "FAIL: $CLANG_FORMAT reported a problem" >&2
  exit 1
fi
echo "ok: ${#files[@]} files formatted"
