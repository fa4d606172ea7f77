#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Debian package: cpack builds recolab_<version>_amd64.deb with computed Depends; unpacked into a scratch root
# (dpkg -x), the installed programs work from the installed files alone (the source tree is hidden).
set -euo pipefail
: "${RECOLAB_BUILD_DIR:?}" "${RECOLAB_SOURCE_DIR:?}"
work=$(mktemp -d /tmp/recolab-package.XXXXXX)
trap 'rm -rf "$work"' EXIT

cd "$RECOLAB_BUILD_DIR"
cpack -G DEB -B "$work/out" > "$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/out/recolab_*_amd64.deb)
echo "built $(basename "$deb")"

# Depends must be computed (shlibdeps) and name the runtime libraries we link.
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libbullet libqt6widgets6 libsqlite3 libtbb libassimp libopenscenegraph; do
  echo "$depends" | grep -q "$lib" || { echo "FAIL: Depends lacks $lib"; exit 1; }
done

# Contents: binaries, data, desktop file, icon, man pages.
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/recolab ./usr/bin/recolab-cli ./usr/share/recolab/arenas/open.json \
         ./usr/share/recolab/arenas/thesis-obstacles.json ./usr/share/applications/recolab.desktop \
         ./usr/share/icons/hicolor/scalable/apps/recolab.svg ./usr/share/man/man1/recolab-cli.1.gz; do
  echo "$contents" | grep -q " $f\$" || { echo "FAIL: package lacks $f"; exit 1; }
done
echo "$contents" | grep -q " ./usr/share/recolab/presets/" || { echo "FAIL: no presets"; exit 1; }
echo "$contents" | grep -q " ./usr/share/recolab/examples/" || { echo "FAIL: no example robots"; exit 1; }

root="$work/root"
dpkg -x "$deb" "$root"
export RECOLAB_NO_SOURCE_DATA=1
cd "$work"  # no source tree around

"$root/usr/bin/recolab-cli" --version | grep -q "recolab-cli " || { echo "FAIL: --version"; exit 1; }

robot=$(ls "$root"/usr/share/recolab/examples/*.json | grep -v robogen | head -1)
out=$("$root/usr/bin/recolab-cli" simulate "$robot" --arena thesis-obstacles --seconds 2 --json)
echo "simulate: $out"
echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert "final" in json.dumps(d) or "distance" in json.dumps(d), d'

if [ -n "${DISPLAY:-}" ]; then
  "$root/usr/bin/recolab" --screenshot "$work/shot.png" --view arena
  python3 - "$work/shot.png" <<'PY'
import sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
assert len(data) > 5000, 'screenshot suspiciously small: %d bytes' % len(data)
print('screenshot ok, %d bytes' % len(data))
PY
else
  echo "no DISPLAY: the test command runs ctest under xvfb-run; skipping the GUI check only"
fi
echo "package OK"
