#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Debian package: cpack builds recolab_<version>_amd64.deb with computed Depends and a real maintainer;
# unpacked into a scratch root (dpkg -x), the installed programs work from the installed files alone (the source
# tree is hidden), --help/--version work without a display, the man pages document every option and command,
# the desktop entry registers only ReCoLab's own MIME types, and the licence, copyright and AppStream files are
# installed.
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
  grep -q "$lib" <<<"$depends" || { echo "FAIL: Depends lacks $lib"; exit 1; }
done

# The maintainer is the project's contact, not a placeholder.
recommends=$(dpkg-deb -f "$deb" Recommends)
echo "Recommends: $recommends"
grep -qw ffmpeg <<<"$recommends" || { echo "FAIL: Recommends lacks ffmpeg (video export)"; exit 1; }

maintainer=$(dpkg-deb -f "$deb" Maintainer)
echo "Maintainer: $maintainer"
[[ "$maintainer" == *"<recolab-dev@lists.recolab.org>"* ]] || { echo "FAIL: Maintainer is '$maintainer'"; exit 1; }
version=$(dpkg-deb -f "$deb" Version)

# Contents: binaries, data, desktop file, MIME types, icon, man pages, copyright, AppStream metadata.
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/recolab ./usr/bin/recolab-cli ./usr/share/recolab/arenas/open.json \
         ./usr/share/recolab/arenas/thesis-obstacles.json ./usr/share/applications/recolab.desktop \
         ./usr/share/icons/hicolor/scalable/apps/recolab.svg ./usr/share/man/man1/recolab-cli.1.gz \
         ./usr/share/man/man1/recolab.1.gz ./usr/share/mime/packages/recolab.xml \
         ./usr/share/doc/recolab/copyright ./usr/share/metainfo/org.recolab.ReCoLab.metainfo.xml; do
  grep -q " $f\$" <<<"$contents" || { echo "FAIL: package lacks $f"; exit 1; }
done
grep -q " ./usr/share/recolab/presets/" <<<"$contents" || { echo "FAIL: no presets"; exit 1; }
grep -q " ./usr/share/recolab/examples/" <<<"$contents" || { echo "FAIL: no example robots"; exit 1; }
grep -q " ./usr/share/recolab/studies/ch3-distance.json" <<<"$contents" || { echo "FAIL: no studies"; exit 1; }
grep -q " ./usr/share/recolab/tools/study-report.py" <<<"$contents" || { echo "FAIL: no study report script"; exit 1; }
for module in __init__ summaries stats text figures; do
  grep -q " ./usr/share/recolab/tools/study_report/$module.py$" <<<"$contents" ||
    { echo "FAIL: the study report script's module $module.py is not packaged"; exit 1; }
done
grep -q " ./usr/share/bash-completion/completions/recolab-cli$" <<<"$contents" || { echo "FAIL: no bash completion"; exit 1; }
grep -q " ./usr/share/recolab/docs/guide.md$" <<<"$contents" || { echo "FAIL: the guide is not installed (Help menu)"; exit 1; }

root="$work/root"
dpkg -x "$deb" "$root"
export RECOLAB_NO_SOURCE_DATA=1
cd "$work"  # no source tree around

"$root/usr/bin/recolab-cli" --version | grep -q "recolab-cli " || { echo "FAIL: --version"; exit 1; }

# `study report` runs the installed report script and its modules (a committed study's summaries; the robots
# are not pictured, as no recolab-cli is on PATH here).
mkdir "$work/study"
cp -r "$RECOLAB_SOURCE_DIR/docs/results/goal-c-closest/study.json" "$RECOLAB_SOURCE_DIR/docs/results/goal-c-closest/runs" \
  "$work/study/"
[[ -x /usr/bin/python3 ]] && export RECOLAB_PYTHON=/usr/bin/python3
"$root/usr/bin/recolab-cli" study report "$work/study" > "$work/report.log" 2>&1 ||
  { echo "FAIL: the installed study report"; cat "$work/report.log"; exit 1; }
grep -q "^## Results" "$work/study/report.md" || { echo "FAIL: the installed study report wrote no results"; exit 1; }
[ -s "$work/study/figures/success.svg" ] || { echo "FAIL: the installed study report drew no success figure"; exit 1; }
echo "the installed study report works"

# --version and --help of both programs without a display (no X, no Wayland, no runtime dir): the answer on
# stdout, nothing on stderr.
for prog in recolab recolab-cli; do
  for opt in --version --help; do
    env -u DISPLAY -u WAYLAND_DISPLAY -u XDG_RUNTIME_DIR -u QT_QPA_PLATFORM "$root/usr/bin/$prog" $opt \
      > "$work/out.txt" 2> "$work/err.txt" || { echo "FAIL: $prog $opt exits $?"; cat "$work/err.txt"; exit 1; }
    [ -s "$work/err.txt" ] && { echo "FAIL: $prog $opt wrote to stderr:"; cat "$work/err.txt"; exit 1; }
    grep -q "QStandardPaths\|XDG_RUNTIME_DIR" "$work/out.txt" && { echo "FAIL: $prog $opt: Qt diagnostics"; exit 1; }
    if [ "$opt" = --version ]; then
      grep -qx "$prog $version" "$work/out.txt" || { echo "FAIL: $prog --version: $(cat "$work/out.txt")"; exit 1; }
    else
      grep -qi "usage" "$work/out.txt" || { echo "FAIL: $prog --help has no usage"; exit 1; }
    fi
  done
done
echo "--help and --version work without a display"

# Man pages: generated from the programs' help, they name every command and every option of each command.
zcat "$root/usr/share/man/man1/recolab-cli.1.gz" > "$work/cli.1"
zcat "$root/usr/share/man/man1/recolab.1.gz" > "$work/gui.1"
for page in "$work/cli.1" "$work/gui.1"; do
  grep -q "QStandardPaths\|XDG_RUNTIME_DIR" "$page" && { echo "FAIL: Qt diagnostics in $(basename "$page")"; exit 1; }
  grep -q "^\.TH RECOLAB.* \"ReCoLab $version\"" "$page" || { echo "FAIL: $(basename "$page") header"; head -3 "$page"; exit 1; }
  # Renders without groff warnings.
  if command -v man >/dev/null; then
    warnings=$(LC_ALL=C.UTF-8 MANWIDTH=100 man --warnings -l "$page" 2>&1 >/dev/null || true)
    [ -z "$warnings" ] || { echo "FAIL: man warnings for $(basename "$page"): $warnings"; exit 1; }
  fi
done
# Options appear in roff as \-\-name; compare as plain text.
plain() { sed 's/\\-/-/g; s/\\f[BIR]//g' "$1"; }
plain "$work/cli.1" > "$work/cli.txt"
plain "$work/gui.1" > "$work/gui.txt"
mapfile -t cmds < <("$root/usr/bin/recolab-cli" --help | awk '/^commands:/{on=1; next} on && /^  [a-z]/{print $1} on && /^$/{exit}')
[ ${#cmds[@]} -ge 10 ] || { echo "FAIL: only ${#cmds[@]} commands in recolab-cli --help"; exit 1; }
nopts=0
for c in "${cmds[@]}"; do
  grep -q "^\.SS \"$c\"" "$work/cli.1" || { echo "FAIL: recolab-cli.1 has no section for '$c'"; exit 1; }
  # The command's section holds every option its --help lists.
  awk -v c="$c" '$0 == ".SS \"" c "\"" {on=1; next} /^\.S[SH] / {on=0} on' "$work/cli.1" | plain /dev/stdin \
    > "$work/section.txt"
  for o in $("$root/usr/bin/recolab-cli" "$c" --help | grep -oE '^ {2,4}(-[a-z], )?--[a-z][a-z-]*' | grep -oE -- '--[a-z-]+'); do
    grep -q -- "$o" "$work/section.txt" || { echo "FAIL: recolab-cli.1: '$c' lacks $o"; exit 1; }
    nopts=$((nopts + 1))
  done
done
[ $nopts -ge 40 ] || { echo "FAIL: only $nopts command options found in the man page"; exit 1; }
for o in --generations --preset --arena --seconds --episodes --json --force --engine; do
  grep -q -- "$o" "$work/cli.txt" || { echo "FAIL: recolab-cli.1 lacks $o"; exit 1; }
done
for o in --open --view --screenshot --preset --group --help --version; do
  grep -q -- "$o" "$work/gui.txt" || { echo "FAIL: recolab.1 lacks $o"; exit 1; }
done
grep -qi "run database" "$work/gui.txt" || { echo "FAIL: recolab.1 does not describe FILE"; exit 1; }
echo "man pages: ${#cmds[@]} commands, $nopts command options, the workbench's options"

# Desktop integration: only ReCoLab's own MIME types, each defined by the installed MIME package.
desktop="$root/usr/share/applications/recolab.desktop"
mimes=$(sed -n 's/^MimeType=//p' "$desktop")
[[ "$mimes" == *application/x-recolab-run* ]] || { echo "FAIL: desktop entry lacks application/x-recolab-run"; exit 1; }
for m in ${mimes//;/ }; do
  [[ "$m" == application/x-recolab-* ]] || { echo "FAIL: desktop entry claims $m"; exit 1; }
  grep -q "<mime-type type=\"$m\">" "$root/usr/share/mime/packages/recolab.xml" || { echo "FAIL: $m undefined"; exit 1; }
done
grep -q '^Exec=recolab %f$' "$desktop" || { echo "FAIL: Exec line"; exit 1; }
python3 -c 'import sys, xml.dom.minidom as m; [m.parse(f) for f in sys.argv[1:]]' \
  "$root/usr/share/mime/packages/recolab.xml" "$root/usr/share/metainfo/org.recolab.ReCoLab.metainfo.xml"
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net "$root/usr/share/metainfo/org.recolab.ReCoLab.metainfo.xml" > "$work/as.txt" 2>&1 \
    || { cat "$work/as.txt"; echo "FAIL: AppStream metadata"; exit 1; }
  echo "AppStream metadata valid"
fi
grep -q "^License: GPL-3.0+" "$root/usr/share/doc/recolab/copyright" || { echo "FAIL: copyright file"; exit 1; }

robot=$(ls "$root"/usr/share/recolab/examples/*.json | grep -v robogen | head -1)
out=$("$root/usr/bin/recolab-cli" simulate "$robot" --arena thesis-obstacles --seconds 2 --json)
echo "simulate: $out"
echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert "final" in json.dumps(d) or "distance" in json.dumps(d), d'

# A small run database: its SQLite header carries ReCoLab's application id, which the MIME type matches.
python3 - "$root/usr/share/recolab/presets/default.json" "$work/tiny.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e["ea"].update(mu=2, **{"lambda": 2, "generations": 1})
e["sim"]["seconds"] = 1.0
json.dump(e, open(sys.argv[2], "w"))
PY
"$root/usr/bin/recolab-cli" evolve "$work/tiny.json" -o "$work/run.db" > "$work/evolve.log"
python3 - "$work/run.db" <<'PY'
import sys
head = open(sys.argv[1], 'rb').read(72)
assert head[:16] == b'SQLite format 3\0' and head[68:72] == b'RCoL', head
print('run database carries the application id RCoL')
PY
# A study from the installed files: a shipped study's runs are listed, and a tiny study runs and is reported
# with the installed report script.
"$root/usr/bin/recolab-cli" study "$root/usr/share/recolab/studies/ch3-distance.json" -o "$work/ch3" --list |
  grep -q "0 of 20 runs done" || { echo "FAIL: study --list of the installed ch3 study"; exit 1; }
printf '%s\n' '{"format": "recolab-study", "name": "tiny", "base": {"preset": "default"},' \
  ' "budget": {"generations": 1, "evaluationSeconds": 1}, "seeds": [1],' \
  ' "factors": [{"name": "mu", "pointer": "/ea/mu", "levels": [{"label": "2", "value": 2}]}]}' > "$work/tiny-study.json"
"$root/usr/bin/recolab-cli" study "$work/tiny-study.json" -o "$work/tiny-study" > "$work/study.log"
"$root/usr/bin/recolab-cli" study report "$work/tiny-study" > "$work/report.log" 2>&1 ||
  { cat "$work/report.log"; echo "FAIL: study report with the installed script"; exit 1; }
grep -q "^# Study: tiny" "$work/tiny-study/report.md" || { echo "FAIL: installed study report"; exit 1; }
echo "study and study report work from the installed files"

if command -v update-mime-database >/dev/null && command -v gio >/dev/null; then
  # The installed MIME package on top of the system's: the run, an experiment and a plain JSON file.
  mkdir -p "$work/xdg/mime/packages"
  cp /usr/share/mime/packages/freedesktop.org.xml "$root/usr/share/mime/packages/recolab.xml" "$work/xdg/mime/packages/"
  update-mime-database "$work/xdg/mime" >/dev/null 2>&1
  cp "$work/run.db" "$work/some-run.db"
  cp "$root/usr/share/recolab/presets/default.json" "$work/default.recolab.json"
  echo '{"name": "x"}' > "$work/plain.json"
  mimetype() { XDG_DATA_HOME="$work/xdg" XDG_DATA_DIRS="$work/xdg" gio info -a standard::content-type "$1" |
               sed -n 's/^ *standard::content-type: //p'; }
  # GIO trusts a unique glob match (*.json) without reading the file, so experiments are recognised by their
  # *.recolab.json name there; run databases by their content whatever their name.
  for pair in "some-run.db application/x-recolab-run" \
              "default.recolab.json application/x-recolab-experiment" "plain.json application/json"; do
    set -- $pair
    got=$(mimetype "$work/$1")
    [ "$got" = "$2" ] || { echo "FAIL: $1 is $got, expected $2"; exit 1; }
  done
  echo "MIME types: a run database by content, an experiment by name; plain JSON stays application/json"
fi

if [ -n "${DISPLAY:-}" ]; then
  "$root/usr/bin/recolab" --screenshot "$work/shot.png" --view arena
  python3 - "$work/shot.png" <<'PY'
import sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
assert len(data) > 5000, 'screenshot suspiciously small: %d bytes' % len(data)
print('screenshot ok, %d bytes' % len(data))
PY
  # `recolab FILE` opens an experiment, an arena and a run database given as the argument.
  for f in "$root/usr/share/recolab/presets/default.json" "$root/usr/share/recolab/arenas/maze.json" "$work/run.db"; do
    "$root/usr/bin/recolab" "$f" --screenshot "$work/file.png" || { echo "FAIL: recolab $(basename "$f")"; exit 1; }
    [ -s "$work/file.png" ] || { echo "FAIL: no screenshot for $(basename "$f")"; exit 1; }
    rm -f "$work/file.png"
  done
  "$root/usr/bin/recolab" "$work/plain.json" --screenshot "$work/file.png" 2>/dev/null &&
    { echo "FAIL: recolab opened a JSON file that is neither an experiment nor an arena"; exit 1; }
  echo "recolab FILE opens an experiment, an arena and a run database"
else
  echo "no DISPLAY: the test command runs ctest under xvfb-run; skipping the GUI check only"
fi
echo "package OK"
