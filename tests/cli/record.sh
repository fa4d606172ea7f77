#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Headless video export: `recolab --record FILE --open RUN.db --robot ID` under Xvfb replays the robot and
# writes the video through ffmpeg; ffprobe reads it back with the frame count (seconds × fps) and size asked
# for, and --printed-parts changes the picture. Without ffmpeg in PATH the error names the program and its Debian package; an unknown robot, a bad
# size or an unknown video type are refused.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
GUI=${RECOLAB_GUI:-}
if [[ -z "$GUI" || ! -x "$GUI" ]]; then
  echo "SKIP: the workbench (recolab) is not built"
  exit 0
fi
for tool in ffmpeg ffprobe xvfb-run sqlite3; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is needed (packaging/debian-packages.txt)" >&2; exit 1; }
done
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-record-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
# gui EXPECTED-STATUS ARGS...: runs the workbench on the display (else under Xvfb), sets $out (stderr),
# checks the exit status.
gui() {
  local expected=$1
  shift
  set +e
  if [[ -n "${DISPLAY:-}" ]]; then  # the suite runs under Xvfb already
    out=$("$GUI" "$@" 2>&1 >/dev/null)
  else
    out=$(xvfb-run -a -s "-screen 0 1280x800x24" "$GUI" "$@" 2>&1 >/dev/null)
  fi
  local rc=$?
  set -e
  [[ $rc -eq $expected ]] || fail "recolab $*: expected exit status $expected, got $rc: $out"
}

cat > exp.json <<JSON
{"name": "record", "seed": 5,
 "ea": {"mu": 2, "lambda": 2, "generations": 1},
 "body": {"minParts": 3, "maxParts": 5},
 "sim": {"seconds": 2.0},
 "arena": "open", "fitness": {"name": "distance"}}
JSON
"$CLI" evolve exp.json --threads 1 -o run.db > evolve.log 2>&1 || fail "evolve: $(cat evolve.log)"
id=$(sqlite3 -readonly run.db "SELECT id FROM robots ORDER BY id DESC LIMIT 1")
[[ -n "$id" ]] || fail "no robot in run.db"

# 1.5 s of simulated time at 20 fps, 160×120: 30 frames.
gui 0 --record clip.mp4 --open run.db --robot "$id" --seconds 1.5 --size 160x120 --fps 20
probe=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,nb_read_frames \
  -of csv=p=0 clip.mp4)
[[ "$probe" == "h264,160,120,30" ]] || fail "clip.mp4: ffprobe says '$probe', expected h264,160,120,30"

# --printed-parts draws RoboGen's designs instead of boxes: the same replay, another picture.
gui 0 --record boxes.gif --open run.db --robot "$id" --seconds 0.2 --size 160x120 --fps 10
gui 0 --record parts.gif --open run.db --robot "$id" --seconds 0.2 --size 160x120 --fps 10 --printed-parts
for f in boxes.gif parts.gif; do
  n=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$f")
  [[ "$n" == 2 ]] || fail "$f: $n frames, expected 2"
done
! cmp -s boxes.gif parts.gif || fail "--printed-parts drew the same picture as the boxes"

# Without ffmpeg: the program and the package are named, nothing is written. (Checked before any window
# is made, as are the usage errors below: Qt's offscreen platform is enough for them.)
set +e
out=$(QT_QPA_PLATFORM=offscreen PATH="$WORK/nothing" "$GUI" --record none.mp4 --open run.db 2>&1 >/dev/null)
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "without ffmpeg: expected exit status 1, got $rc: $out"
grep -qF "'ffmpeg'" <<<"$out" && grep -qF "package 'ffmpeg'" <<<"$out" || fail "without ffmpeg: $out"
[[ ! -e none.mp4 ]] || fail "without ffmpeg a file was written"
offscreen() {
  local expected=$1
  shift
  set +e
  out=$(QT_QPA_PLATFORM=offscreen "$GUI" "$@" 2>&1 >/dev/null)
  local rc=$?
  set -e
  [[ $rc -eq $expected ]] || fail "recolab $*: expected exit status $expected, got $rc: $out"
}
offscreen 2 --record clip.mp4 --open run.db --size 161x120
grep -qF "even" <<<"$out" || fail "odd size: $out"
offscreen 2 --record clip.avi --open run.db
grep -qF ".mp4, .webm or .gif" <<<"$out" || fail "unknown type: $out"
offscreen 2 --record clip.mp4 --open exp.json
grep -qF "needs a run database" <<<"$out" || fail "not a run database: $out"
# The offscreen platform has no OpenGL: said instead of crashing.
offscreen 1 --record clip3.mp4 --open run.db
grep -qF "needs an OpenGL display" <<<"$out" || fail "offscreen platform: $out"
# A robot the run does not hold.
gui 1 --record clip2.mp4 --open run.db --robot 999999 --seconds 0.5 --size 64x48
grep -qF "robot 999999 is not in" <<<"$out" || fail "unknown robot: $out"
[[ ! -e clip2.mp4 ]] || fail "a video was written for an unknown robot"
echo "record: ok"
