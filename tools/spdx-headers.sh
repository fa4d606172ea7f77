#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Licence headers: every source file of the project (C++, CMake, shell and Python under app/ core/ widgets/
# tests/ tools/ cmake/ packaging/, and the top-level CMakeLists.txt) starts with a one-line
# SPDX-License-Identifier comment; after a shebang line when there is one.
#
#   bash tools/spdx-headers.sh          # add the line to the files that lack it
#   bash tools/spdx-headers.sh --check  # list the files that lack it; exit 1 if any (tests/lint/spdx.sh)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
id="SPDX-License-Identifier: GPL-3.0-or-later"
check=0
[ "${1:-}" = "--check" ] && check=1

dirs=(app core widgets tests tools cmake packaging)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- "${dirs[@]/%//*.cpp}" "${dirs[@]/%//*.hpp}" "${dirs[@]/%//*.sh}" \
    "${dirs[@]/%//*.py}" "${dirs[@]/%//*.cmake}" "${dirs[@]/%//CMakeLists.txt}" CMakeLists.txt)
else
  mapfile -t files < <(find "${dirs[@]}" \( -name '*.cpp' -o -name '*.hpp' -o -name '*.sh' -o -name '*.py' \
    -o -name '*.cmake' -o -name CMakeLists.txt \) -not -path 'tests/data/*'; echo CMakeLists.txt)
fi

missing=()
for f in "${files[@]}"; do
  [[ "$f" == tests/data/* ]] && continue
  head -n 3 "$f" | grep -q "SPDX-License-Identifier:" && continue
  missing+=("$f")
  [ "$check" = 1 ] && continue
  case "$f" in
    *.cpp | *.hpp) line="// $id" ;;
    *) line="# $id" ;;
  esac
  if head -n 1 "$f" | grep -q '^#!'; then
    sed -i "1a $line" "$f"
  else
    sed -i "1i $line" "$f"
  fi
done

if [ "$check" = 1 ]; then
  if [ ${#missing[@]} -gt 0 ]; then
    printf 'no SPDX-License-Identifier line: %s\n' "${missing[@]}" >&2
    exit 1
  fi
  echo "ok: ${#files[@]} files carry an SPDX-License-Identifier line"
else
  echo "added the SPDX line to ${#missing[@]} of ${#files[@]} files"
fi
