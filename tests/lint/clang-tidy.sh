#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Static analysis: clang-tidy with the repository's .clang-tidy over the sources of core/, widgets/ and app/
# (and the project headers they include), using the build's compile_commands.json. Any warning fails the
# test.
# Not core/src/export/ (the CAD, Arduino and assembly-sheet writers): 12 of core's 72 files, code that runs
# outside evolution and whose outputs the export tests check end to end (admesh, OpenSCAD, xmllint,
# avr-gcc). Check them too with RECOLAB_TIDY_ALL=1 (clean with ReCoLab 0.9.1).
#
# The files of an area that are compiled with the same flags are checked as one translation unit that
# includes them in turn (as CMake's unity builds do), so the standard library, Eigen and nlohmann-json that
# every file includes are parsed and matched once per area instead of once per file: clang-tidy 14's checks
# walk the whole syntax tree, headers included, and that walk was nine tenths of its time (a file took 7 to
# 12 s of CPU whatever its own length: core's 60 files took 6.7 CPU-minutes, as 12 units 2.1). Every source
# must therefore also compile after the others of its area: no two files of an area define the same name in
# their anonymous namespaces (the command-line program's files name their registrations after their
# command: kBestUsage, kBestRegistered). The one check
# that cannot apply to a unit, bugprone-suspicious-include (it flags the unit's includes of .cpp files), is
# left out.
# Runs the units in parallel on RECOLAB_TIDY_JOBS processes (default: all cores).
set -euo pipefail
SRC=${RECOLAB_SOURCE_DIR:?RECOLAB_SOURCE_DIR must point at the source tree}
BUILD=${RECOLAB_BUILD_DIR:?RECOLAB_BUILD_DIR must point at a configured build (compile_commands.json)}
CLANG_TIDY=${CLANG_TIDY:-clang-tidy}
JOBS=${RECOLAB_TIDY_JOBS:-$(nproc)}
command -v "$CLANG_TIDY" >/dev/null || { echo "FAIL: $CLANG_TIDY is needed (package clang-tidy)" >&2; exit 1; }
[[ -f $BUILD/compile_commands.json ]] || { echo "FAIL: no $BUILD/compile_commands.json" >&2; exit 1; }
cd "$SRC"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files 'core/*.cpp' 'widgets/*.cpp' 'app/*.cpp')
else
  mapfile -t files < <(find core widgets app -name '*.cpp' | sort)
fi
if [[ -z ${RECOLAB_TIDY_ALL:-} ]]; then
  mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -v -e '^core/src/export/')
fi
[[ ${#files[@]} -gt 80 ]] || { echo "FAIL: only ${#files[@]} sources found under $SRC" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The units and their compile commands. Without the precompiled headers (cmake/RecolabPch.cmake): clang
# cannot read GCC's. One command per file: a core source is compiled twice (recolab_<area> and the sanitizer
# variant recolab_<area>_asan), and the sanitizer variant's would only repeat the same diagnostics.
printf '%s\n' "${files[@]}" >"$out/files"
python3 - "$BUILD/compile_commands.json" "$SRC" "$out" <<'PY'
import collections, json, os, re, shlex, sys
database, src, out = sys.argv[1:4]
wanted = [os.path.join(src, f) for f in open(os.path.join(out, "files")).read().split()]
commands = {}
for c in json.load(open(database)):
    if c["file"] in wanted and "_asan.dir/" not in c["command"] and c["file"] not in commands:
        commands[c["file"]] = c
missing = [f for f in wanted if f not in commands]
if missing:
    sys.exit("FAIL: no compile command for " + ", ".join(missing))
units = collections.defaultdict(list)
for f, c in commands.items():
    area = os.path.dirname(os.path.relpath(f, src)).replace(os.sep, "-")  # core-src-sim, widgets, app-cli
    flags, args = [], shlex.split(c["command"])
    i = 0
    while i < len(args):
        if args[i] in ("-o", "-c") or (args[i] == "-include" and args[i + 1].endswith("cmake_pch.hxx")):
            i += 2
            continue
        if args[i] != "-Winvalid-pch":
            flags.append(args[i])
        i += 1
    units[(area, c["directory"], tuple(flags))].append(f)
# At most 20 files a unit, so the large directories are spread over the processes.
database_out, names = [], []
for (area, directory, flags), sources in sorted(units.items()):
    sources = sorted(sources)
    parts = -(-len(sources) // 20)
    for k in range(parts):
        unit = os.path.join(out, f"{area}-{len(names)}.cpp")
        with open(unit, "w") as u:
            for f in sources[k::parts]:
                u.write(f'#include "{f}"\n')
        database_out.append({"directory": directory, "file": unit,
                             "command": shlex.join(list(flags) + ["-c", unit])})
        names.append(unit)
json.dump(database_out, open(os.path.join(out, "compile_commands.json"), "w"))
open(os.path.join(out, "units"), "w").write("\n".join(names) + "\n")
PY
# The units live outside the tree, so the configuration is named (clang-tidy looks for it beside the main file).
# One log per unit; a unit whose run reports anything (or fails) is listed with its log.
# -Wno-unknown-warning-option: the compile commands are GCC's, and clang does not know all its warnings.
xargs -P "$JOBS" -I{} sh -c \
  '"$0" -p "$1" --config-file="$3/.clang-tidy" --quiet --checks=-bugprone-suspicious-include \
     --warnings-as-errors="*" --extra-arg=-Wno-unknown-warning-option "$2" >"$2.log" 2>&1 || echo "$2" >>"$1/failed"' \
  "$CLANG_TIDY" "$out" {} "$SRC" <"$out/units"
if [[ -s $out/failed ]]; then
  while read -r u; do
    echo "== $(basename "$u" .cpp): $(sed 's/^#include "\(.*\)"$/\1/' "$u" | sed "s|^$SRC/||" | tr '\n' ' ')"
    grep -v -e '^[0-9]* warnings\? \(and [0-9]* errors\? \)\?generated' -e '^Suppressed ' -e '^Use -header-filter' "$u.log" || true
  done < <(sort "$out/failed") >&2
  echo "FAIL: clang-tidy reports problems in $(wc -l <"$out/failed") of $(wc -l <"$out/units") units (${#files[@]} files)" >&2
  exit 1
fi
echo "ok: ${#files[@]} files in $(wc -l <"$out/units") units, no clang-tidy warnings"
