#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Static analysis: clang-tidy with the repository's .clang-tidy over the sources of core/ (and the core
# headers they include), using the build's compile_commands.json. Any warning fails the test.
# Not core/src/export/ (the CAD, Arduino and assembly-sheet writers): 11 of the 59 files, code that runs
# outside evolution and whose outputs the export tests check end to end (admesh, OpenSCAD, xmllint,
# avr-gcc). The 48 files take about 5.6 minutes of CPU (clang-tidy 14), about 2.8 minutes on two idle
# cores; all 59, with a longer check list, took about 9.4. Check everything with RECOLAB_TIDY_ALL=1.
# Runs the files in parallel on RECOLAB_TIDY_JOBS processes (default: all cores).
set -euo pipefail
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
BUILD=${RECOLAB_BUILD_DIR:?RECOLAB_BUILD_DIR must point at a configured build (compile_commands.json)}
CLANG_TIDY=${CLANG_TIDY:-clang-tidy}
JOBS=${RECOLAB_TIDY_JOBS:-$(nproc)}
command -v "$CLANG_TIDY" >/dev/null || { echo "FAIL: $CLANG_TIDY is needed (package clang-tidy)" >&2; exit 1; }
[[ -f $BUILD/compile_commands.json ]] || { echo "FAIL: no $BUILD/compile_commands.json" >&2; exit 1; }
cd "$SRC"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files 'core/*.cpp')
else
  mapfile -t files < <(find core -name '*.cpp' | sort)
fi
if [[ -z ${RECOLAB_TIDY_ALL:-} ]]; then
  mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -v '^core/src/export/')
fi
[[ ${#files[@]} -gt 40 ]] || { echo "FAIL: only ${#files[@]} core sources found under $SRC" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The compile commands without the precompiled headers (cmake/RecolabPch.cmake): clang cannot read GCC's, and
# without them every file must include what it uses, which this parse then checks.
python3 - "$BUILD/compile_commands.json" "$out/compile_commands.json" <<'PY'
import json, re, sys
commands = json.load(open(sys.argv[1]))
for c in commands:
    c["command"] = re.sub(r" -include \S*cmake_pch\.hxx| -Winvalid-pch", "", c["command"])
json.dump(commands, open(sys.argv[2], "w"))
PY
# One log per file; a file whose run reports anything (or fails) is listed with its log.
# -Wno-unknown-warning-option: the compile commands are GCC's, and clang does not know all its warnings.
printf '%s\n' "${files[@]}" | xargs -P "$JOBS" -I{} sh -c \
  '"$0" -p "$1" --quiet --warnings-as-errors="*" --extra-arg=-Wno-unknown-warning-option "$3" \
     >"$2/$(echo "$3" | tr / _).log" 2>&1 || echo "$3" >>"$2/failed"' \
  "$CLANG_TIDY" "$out" "$out" {}
if [[ -s $out/failed ]]; then
  while read -r f; do
    echo "== $f"
    grep -v -e '^[0-9]* warnings\? generated' -e '^Suppressed ' -e '^Use -header-filter' "$out/$(echo "$f" | tr / _).log" || true
  done < <(sort "$out/failed") >&2
  echo "FAIL: clang-tidy reports problems in $(wc -l <"$out/failed") of ${#files[@]} files" >&2
  exit 1
fi
echo "ok: ${#files[@]} files, no clang-tidy warnings"
