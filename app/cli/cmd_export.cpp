// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli export: CAD files, Arduino sketch and bill of materials for building a robot.

#include <iostream>
#include <limits>
#include <sstream>

#include "cli.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/range.hpp"
#include "recolab/export/export.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::cli {
namespace {

const char* const kExportUsage =
    R"(usage: recolab-cli export ROBOT.json [--stl DIR] [--arduino DIR] [--bom FILE] [--sheet DIR] [--name NAME]
                          [--sim SIMCONFIG.json] [--actuation-hz HZ] [--servo-range DEG]
                          [--servo-pins LIST] [--sensor-pins LIST] [--servo-trim LIST]
                          [--pitch MM] [--no-build]

Writes what is needed to build ROBOT.json (ReCoLab or RoboGen JSON) for real. At least one of --stl,
--arduino, --bom and --sheet is required.

  --stl DIR          one binary STL per printed piece, in millimetres and print orientation, named
                     NAME-PARTID-TYPE.stl (two-piece parts: NAME-PARTID-TYPE-PIECE.stl): RoboGen's print
                     designs where RoboGen has one, parametric bars made by OpenSCAD from RoboGen's
                     templates (without 'openscad': ReCoLab's generated piece, with a warning), plus the
                     assembled robot as NAME-assembly.stl (one fused solid) and NAME-assembly.obj (one
                     object per part, placed as simulated)
  --arduino DIR      an Arduino Leonardo sketch: NAME.ino, recolab_robot.h (network tables and pin map),
                     recolab_net.h (network step) and a Makefile for arduino-mk ('make' in DIR builds it);
                     the sketch is built and its flash and RAM use reported (needs arduino-mk, gcc-avr)
  --bom FILE         bill of materials, written as FILE with .csv and with .md extensions
  --sheet DIR        assembly sheet: DIR/index.html with SVG pictures (parts to print with estimates, bill
                     of materials, one step per part from the core outwards, servo neutral, wiring)
  --no-build         do not build the sketch to measure its size
  --name NAME        name used in file names (default: the robot's name; unsafe characters become '_')
  --sim FILE         simulation config JSON: its actuation rate and servo range are used by the sketch
  --actuation-hz HZ  control rate of the sketch (default 25, or the --sim file's effective rate)
  --servo-range DEG  network output [0,1] maps to +-DEG degrees (default 45, or the --sim file's)
  --servo-pins LIST  comma-separated Leonardo digital pins for the servos (default RoboGen's order,
                     9,10,5,6,11,13,16,14)
  --sensor-pins LIST comma-separated analog inputs for the sensors (default A0,A1,A2,A3)
  --servo-trim LIST  comma-separated microseconds added to each servo's pulses, in servo-pin order (its
                     calibration: the pulse that centres it; missing ones are 0; at most +-200)
  --pitch MM         lattice pitch for tilted faces of printed pieces (default 0.5)

Exit status: 0 on success, 1 for bad input (the message names the file, field or part), 2 for misuse.
)";

std::vector<int> parsePins(const std::string& option, const std::string& text, bool analog) {
  std::vector<int> pins;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::string digits = item;
    if (analog && !digits.empty() && (digits[0] == 'A' || digits[0] == 'a')) digits = digits.substr(1);
    if (!analog && !digits.empty() && (digits[0] == 'D' || digits[0] == 'd')) digits = digits.substr(1);
    std::size_t used = 0;
    int pin = -1;
    try {
      pin = std::stoi(digits, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (digits.empty() || used != digits.size()) {
      throw UsageError(option + ": expected a comma-separated list of " +
                       (analog ? "analog inputs (A0,A1)" : "pins") + ", got '" + item + "'");
    }
    pins.push_back(pin);
  }
  return pins;
}

int runExport(Args& args) {
  exporter::ExportOptions options;
  if (auto v = args.option("--stl")) options.stlDir = *v;
  if (auto v = args.option("--arduino")) options.arduinoDir = *v;
  if (auto v = args.option("--bom")) options.bomFile = *v;
  if (auto v = args.option("--sheet")) options.sheetDir = *v;
  options.measureFirmware = !args.flag("--no-build");
  options.name = args.string("--name", "");
  if (auto simFile = args.option("--sim")) {
    const Json j = readJsonFile(*simFile);
    requireFileKind(j, *simFile, "simulation settings");
    const sim::SimConfig sim =
        decodeDocument(j, *simFile, [](const JsonCursor& c) { return sim::simConfigFromJson(c); });
    // The rate the simulator really runs the brain at (a whole number of physics steps per control step).
    options.arduino.actuationHz = 1.0 / sim.controlPeriod();
    options.arduino.servoRangeDeg = sim.servo.rangeDeg;
  }
  options.arduino.actuationHz = args.number("--actuation-hz", options.arduino.actuationHz);
  options.arduino.servoRangeDeg =
      args.numberIn("--servo-range", options.arduino.servoRangeDeg, 0, 360, /*lowOpen=*/true);
  if (auto v = args.option("--servo-pins"))
    options.arduino.pins.servoPins = parsePins("--servo-pins", *v, false);
  if (auto v = args.option("--sensor-pins"))
    options.arduino.pins.sensorChannels = parsePins("--sensor-pins", *v, true);
  if (auto v = args.option("--servo-trim")) {
    std::stringstream in(*v);
    std::string item;
    while (std::getline(in, item, ',')) {
      std::size_t used = 0;
      double trim = 0.0;
      try {
        trim = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (item.empty() || used != item.size())
        throw UsageError("--servo-trim: expected a comma-separated list of microseconds, got '" + item + "'");
      options.arduino.servoTrimUs.push_back(trim);
    }
  }
  options.cad.meshing.pitch = args.number("--pitch", options.cad.meshing.pitch);
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected exactly one robot file");
  if (!options.stlDir && !options.arduinoDir && !options.bomFile && !options.sheetDir) {
    throw UsageError("nothing to export: give at least one of --stl, --arduino, --bom and --sheet");
  }
  const ValueRange positive{0.0, std::numeric_limits<double>::infinity(), true};
  if (const std::string why = positive.problem(options.arduino.actuationHz, false, "Hz"); !why.empty())
    throw UsageError("--actuation-hz: " + why);
  if (const std::string why = positive.problem(options.cad.meshing.pitch, false, "mm"); !why.empty())
    throw UsageError("--pitch: " + why);

  const robot::Robot robot = robot::loadRobot(pos[0]);
  const exporter::ExportResult result = exporter::exportRobot(robot, options);
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  for (const auto& f : result.files) std::cout << f.string() << "\n";
  if (options.arduinoDir || options.sheetDir) {
    if (result.firmware.measured)
      std::cout << "firmware: " << result.firmware.describe() << "\n";
    else if (options.measureFirmware)
      std::cerr << "warning: firmware " << result.firmware.describe() << "\n";
  }
  if (options.bomFile || options.sheetDir) {
    std::cout << "parts " << result.bom.parts << ", servos " << result.bom.servos << ", sensors "
              << result.bom.sensors << ", mass " << result.bom.totalMassG << " g, print volume "
              << result.bom.printVolumeCm3 << " cm3\n";
  }
  return 0;
}

const bool kExportRegistered = registerCommand(
    {"export",
     "write STL/OBJ files, an Arduino sketch, a bill of materials and an assembly sheet for a robot",
     kExportUsage, runExport});
}  // namespace
}  // namespace recolab::cli
