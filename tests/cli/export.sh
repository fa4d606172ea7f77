#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli export end to end: STL pieces + assembly that admesh finds clean, a sketch directory, a bill of
# materials in CSV and Markdown, the assembly sheet (pictures well-formed, its pins the sketch's), the
# firmware's measured size (avr-size read here too), the --sim actuation rate, and clear errors for misuse,
# bad files and pins.
set -euo pipefail
: "${RECOLAB_CLI:?}"
work=$(mktemp -d /tmp/recolab-export.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# A two-hinge walker with a light sensor on a 45° tilted bar, in ReCoLab's robot JSON.
cat > "$work/walker.json" <<'EOF'
{
  "format": "recolab-robot", "version": 1, "name": "walker",
  "body": {"id": "Core", "type": "core", "orientation": 0, "children": [
    {"id": "H1", "type": "active_hinge", "slot": 0, "orientation": 0},
    {"id": "H2", "type": "active_hinge", "slot": 2, "orientation": 1},
    {"id": "J1", "type": "parametric_joint", "slot": 1, "orientation": 0, "params": [0.5, 0.75],
     "children": [{"id": "L1", "type": "light_sensor", "slot": 0, "orientation": 0}]}
  ]},
  "brain": {"kind": "recurrent", "neurons": [
    {"id": "I0", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 0},
    {"id": "I1", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 1},
    {"id": "I2", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 2},
    {"id": "I3", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 3},
    {"id": "I4", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 4},
    {"id": "I5", "layer": "input", "type": "linear", "bodyPartId": "Core", "ioId": 5},
    {"id": "I6", "layer": "input", "type": "linear", "bodyPartId": "L1", "ioId": 0},
    {"id": "O1", "layer": "output", "type": "oscillator", "bodyPartId": "H1", "ioId": 0,
     "gain": 0.9, "period": 1.0, "phaseOffset": 0.25},
    {"id": "O2", "layer": "output", "type": "sigmoid", "bodyPartId": "H2", "ioId": 0, "bias": 0.1, "gain": 1.0}
  ], "connections": [
    {"src": "O1", "dest": "O2", "weight": 1.5}, {"src": "I6", "dest": "O2", "weight": -0.5}
  ]}
}
EOF

# --help is a real usage text.
"$RECOLAB_CLI" export --help | grep -q "usage: recolab-cli export ROBOT.json" || fail "export --help"

# No output requested: misuse, exit 2, and says what is missing.
set +e
"$RECOLAB_CLI" export "$work/walker.json" > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "no outputs: exit $rc, expected 2"
grep -q -- "--stl" "$work/err" || fail "no outputs: message does not name the options"

# Everything.
"$RECOLAB_CLI" export "$work/walker.json" --stl "$work/stl" --arduino "$work/sketch" --bom "$work/bom.csv" \
  --sheet "$work/sheet" > "$work/out" 2> "$work/err" || fail "export failed: $(cat "$work/out" "$work/err")"
# RoboGen's print designs for the core, the hinges and the light sensor; the bar's two halves from OpenSCAD
# (RoboGen's templates), or ReCoLab's generated bar without it.
for f in walker-Core-core.stl walker-H1-active_hinge-parent.stl walker-H1-active_hinge-child.stl \
         walker-H2-active_hinge-parent.stl walker-H2-active_hinge-child.stl walker-L1-light_sensor.stl \
         walker-assembly.stl walker-assembly.obj; do
  [ -s "$work/stl/$f" ] || fail "missing $f"
done
if command -v openscad > /dev/null; then
  for f in walker-J1-parametric_joint-parent.stl walker-J1-parametric_joint-child.stl; do
    [ -s "$work/stl/$f" ] || fail "missing $f"
  done
  [ "$(ls "$work"/stl/*.stl | wc -l)" -eq 9 ] || fail "expected 9 STL files, got: $(ls "$work/stl")"
  grep -q "^print,walker-J1-parametric_joint-child.stl,.*OpenSCAD" "$work/bom.csv" || fail "BOM: bar source"
else
  [ -s "$work/stl/walker-J1-parametric_joint.stl" ] || fail "missing the generated bar"
fi
grep -q "^print,walker-Core-core.stl,.*RoboGen design Core_FDM.stl" "$work/bom.csv" || fail "BOM: design source"
if command -v admesh > /dev/null; then
  for f in "$work"/stl/*.stl; do
    report=$(admesh "$f")
    for field in "Degenerate facets" "Edges fixed" "Facets removed" "Facets added" "Facets reversed" "Backwards edges" "Normals fixed"; do
      grep -Eq "^$field +: +0\$" <<<"$report" || fail "admesh $(basename "$f"): $field not 0
$report"
    done
    grep -Eq "Number of parts +: +1 " <<<"$report" || fail "admesh $(basename "$f"): not one part"
    grep -Eq "Volume +: +[0-9]*[1-9]" <<<"$report" || fail "admesh $(basename "$f"): volume not positive"
  done
fi
for f in walker.ino recolab_robot.h recolab_net.h Makefile; do
  [ -s "$work/sketch/$f" ] || fail "sketch lacks $f"
done
grep -q "#define RN_N_SERVOS 2" "$work/sketch/recolab_robot.h" || fail "servo count"
grep -q "#define RN_N_SENSORS 1" "$work/sketch/recolab_robot.h" || fail "sensor count"
grep -q "#define RN_CONTROL_PERIOD_US 40000UL" "$work/sketch/recolab_robot.h" || fail "default 25 Hz"
grep -q "active hinge 'H2'" "$work/sketch/recolab_robot.h" || fail "pin map comments name the parts"
[ -s "$work/bom.csv" ] && [ -s "$work/bom.md" ] || fail "bill of materials not written as .csv and .md"
head -1 "$work/bom.csv" | grep -q "^category,item,quantity,mass_g,volume_cm3,notes$" || fail "CSV header"
grep -q "^servo,.*,2," "$work/bom.csv" || fail "BOM servo count"
grep -q "^part,active_hinge,2," "$work/bom.csv" || fail "BOM hinge count"
grep -q "^# Bill of materials: walker" "$work/bom.md" || fail "Markdown title"

# The assembly sheet: one picture per part plus the robot, well-formed XML; the same pins as the sketch.
[ -s "$work/sheet/index.html" ] && [ -s "$work/sheet/robot.svg" ] || fail "sheet: index.html or robot.svg missing"
[ "$(ls "$work"/sheet/step-*.svg | wc -l)" -eq 5 ] || fail "sheet: expected 5 step pictures: $(ls "$work/sheet")"
if command -v xmllint > /dev/null; then
  for f in "$work"/sheet/*.svg; do xmllint --noout "$f" || fail "sheet: $(basename "$f") is not well-formed XML"; done
  xmllint --html --noout "$work/sheet/index.html" 2> "$work/xmlerr" || true
  [ ! -s "$work/xmlerr" ] || fail "sheet: index.html: $(cat "$work/xmlerr")"
fi
sed -n 's|.*/\* \([DA][0-9]*\): [a-zA-Z ]* '"'"'\([^'"'"']*\)'"'"' \*/.*|\2 \1|p' "$work/sketch/recolab_robot.h" | sort > "$work/pins.h"
sed -n 's#<tr><td><code>\([^<]*\)</code></td><td>[^<]*\(servo\|sensor\)[^<]*</td><td class="pin">\([^<]*\)</td></tr>#\1 \3#p' \
  "$work/sheet/index.html" | sort > "$work/pins.sheet"
[ "$(wc -l < "$work/pins.h")" -eq 3 ] || fail "sketch pin map: expected 3 pins: $(cat "$work/pins.h")"
diff "$work/pins.h" "$work/pins.sheet" > /dev/null || fail "sheet pins differ from the sketch's:
$(diff "$work/pins.h" "$work/pins.sheet")"
grep -q "H1 D9" "$work/pins.sheet" || fail "first servo not on RoboGen's first pin D9: $(cat "$work/pins.sheet")"
# The firmware's size, when the toolchain is here: the same numbers as avr-size's own, also in the sheet.
if command -v avr-size > /dev/null && command -v avr-gcc > /dev/null && [ -f /usr/share/arduino/Arduino.mk ]; then
  read -r text data bss _ < <(avr-size "$work/sketch/build-leonardo/walker.elf" | tail -1)
  grep "^firmware:" "$work/out" | tr -d , | grep -q "flash $((text + data)) of 28672 bytes .*RAM $((data + bss)) of 2560 bytes" \
    || fail "firmware size not reported as avr-size has it ($text + $data, $data + $bss): $(grep firmware "$work/out")"
  tr -d , < "$work/sheet/index.html" | grep -q "flash $((text + data)) of 28672 bytes" || fail "sheet: firmware size not shown"
fi

# --sheet onto an existing file: exit 1, naming it.
echo x > "$work/taken"
set +e
"$RECOLAB_CLI" export "$work/walker.json" --sheet "$work/taken" --no-build > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "--sheet onto a file: exit $rc, expected 1"
grep -q "taken.*not a directory" "$work/err" || fail "--sheet onto a file: $(cat "$work/err")"

# Without OpenSCAD the bar is ReCoLab's generated piece, and a warning names the package to install; without
# the Arduino toolchain the firmware's size is not measured, and the warning names Debian's packages.
PATH=/nonexistent "$RECOLAB_CLI" export "$work/walker.json" --stl "$work/stl-noscad" --arduino "$work/sk-notools" \
  > /dev/null 2> "$work/err" || fail "export without openscad failed: $(cat "$work/err")"
grep -q "warning: .*'openscad'" "$work/err" || fail "no warning without openscad: $(cat "$work/err")"
grep -q "warning: firmware size not measured: the Arduino toolchain is not installed.*arduino-mk" "$work/err" \
  || fail "no warning without the Arduino toolchain: $(cat "$work/err")"
[ -s "$work/stl-noscad/walker-J1-parametric_joint.stl" ] || fail "no generated bar without openscad"

# The simulator's actuation rate (here 20 Hz) reaches the sketch through --sim; --name renames the files.
echo '{"actuationHz": 20.0, "servo": {"rangeDeg": 60.0}}' > "$work/sim.json"
"$RECOLAB_CLI" export "$work/walker.json" --arduino "$work/sketch20" --sim "$work/sim.json" --name fast \
  --servo-trim 10,-5.5 --no-build > /dev/null
grep -q "#define RN_CONTROL_PERIOD_US 50000UL" "$work/sketch20/recolab_robot.h" || fail "--sim rate not used"
grep -q "#define RN_SERVO_RANGE_DEG 60.0f" "$work/sketch20/recolab_robot.h" || fail "--sim servo range not used"
[ -s "$work/sketch20/fast.ino" ] || fail "--name not used"
tr -d '\n ' < "$work/sketch20/recolab_robot.h" | grep -q "rn_servo_trim_us\[[^]]*\]PROGMEM={10.0f,-5.5f}" \
  || fail "--servo-trim not in the sketch"

# Too few servo pins: exit 1, naming the hinge that gets none.
set +e
"$RECOLAB_CLI" export "$work/walker.json" --arduino "$work/sk2" --servo-pins 5 > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "too few pins: exit $rc, expected 1"
grep -q "'H2'" "$work/err" || fail "too few pins: message does not name H2: $(cat "$work/err")"

# A bad robot file: exit 1 with the file and field.
echo '{"format": "recolab-robot", "version": 1, "name": "x", "body": {"id": "Core", "type": "wheel"}, "brain": {"neurons": []}}' \
  > "$work/bad.json"
set +e
"$RECOLAB_CLI" export "$work/bad.json" --bom "$work/b.csv" > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "bad robot: exit $rc, expected 1"
grep -q "bad.json" "$work/err" || fail "bad robot: message does not name the file: $(cat "$work/err")"

# A malformed pin list is misuse.
set +e
"$RECOLAB_CLI" export "$work/walker.json" --arduino "$work/sk3" --sensor-pins A0,B7 > /dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad --sensor-pins: exit $rc, expected 2"
set +e
"$RECOLAB_CLI" export "$work/walker.json" --arduino "$work/sk4" --servo-trim 10,x --no-build > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad --servo-trim: exit $rc, expected 2"
grep -q -- "--servo-trim.*'x'" "$work/err" || fail "bad --servo-trim: $(cat "$work/err")"

# RoboGen's wheels and whegs (tests/data/robogen-parts/): the turning pieces are RoboGen's models scaled to
# the evolved radius, the parent-side plates ReCoLab's generated pieces; the rotators (parts-rotators) two
# generated pieces each; every piece admesh-clean.
for robot in parts-car parts-whegs parts-rotators; do
  "$RECOLAB_CLI" export "$RECOLAB_SOURCE_DIR/tests/data/robogen-parts/$robot/robot.json" --stl "$work/$robot" \
    --bom "$work/$robot.csv" > /dev/null 2> "$work/err" || fail "export $robot failed: $(cat "$work/err")"
  for f in "$work/$robot"/robot-*-{active_wheel,active_wheg,passive_wheel,rotator}-*.stl; do
    [ -e "$f" ] || continue
    if command -v admesh > /dev/null; then
      report=$(admesh "$f")
      for field in "Degenerate facets" "Edges fixed" "Facets removed" "Facets added" "Facets reversed" "Backwards edges" "Normals fixed"; do
        grep -Eq "^$field +: +0\$" <<<"$report" || fail "admesh $robot/$(basename "$f"): $field not 0"
      done
      grep -Eq "Number of parts +: +1 " <<<"$report" || fail "admesh $robot/$(basename "$f"): not one part"
    fi
  done
done
for f in robot-WheelL-active_wheel-child.stl robot-WheelL-active_wheel-parent.stl \
         robot-CasterL-passive_wheel-child.stl robot-CasterL-passive_wheel-parent.stl; do
  [ -s "$work/parts-car/$f" ] || fail "parts-car: missing $f: $(ls "$work/parts-car")"
done
for f in robot-WheelL-active_wheg-child.stl robot-WheelR-active_wheg-parent.stl; do
  [ -s "$work/parts-whegs/$f" ] || fail "parts-whegs: missing $f: $(ls "$work/parts-whegs")"
done
grep -q "^print,robot-WheelL-active_wheel-child.stl,.*RoboGen design ActiveRotation_Wheel.stl" "$work/parts-car.csv" \
  || fail "BOM: active wheel design"
grep -q "^print,robot-CasterL-passive_wheel-child.stl,.*RoboGen design PassiveRotation_Wheel.stl" "$work/parts-car.csv" \
  || fail "BOM: passive wheel design"
grep -q "^print,robot-WheelL-active_wheg-child.stl,.*RoboGen design ActiveRotation_Wheg.stl" "$work/parts-whegs.csv" \
  || fail "BOM: wheg design"
grep -q "^print,robot-WheelL-active_wheel-parent.stl,.*ReCoLab generated box piece" "$work/parts-car.csv" \
  || fail "BOM: the wheel's plate"
for f in robot-Rot0-rotator-parent.stl robot-Rot0-rotator-child.stl robot-Rot1-rotator-parent.stl \
         robot-Rot1-rotator-child.stl; do
  [ -s "$work/parts-rotators/$f" ] || fail "parts-rotators: missing $f: $(ls "$work/parts-rotators")"
  grep -q "^print,$f,.*ReCoLab generated box piece" "$work/parts-rotators.csv" || fail "BOM: $f"
done

echo "export CLI OK"
