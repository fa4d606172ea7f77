// SPDX-License-Identifier: GPL-3.0-or-later
// exportRobot: CAD, sketch and bill of materials in one call.

#include "recolab/export/export.hpp"

#include <algorithm>
#include <cctype>
#include <climits>

#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/export/process.hpp"

namespace recolab::exporter {

std::string safeName(const std::string& name) {
  std::string s;
  for (unsigned char c : name) s += (std::isalnum(c) || c == '_' || c == '-') ? static_cast<char>(c) : '_';
  if (s.empty()) return "robot";
  if (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '-') s = "robot_" + s;
  return s;
}

namespace {
// A build in a scratch directory is gone once measured: its log path means nothing to the reader.
std::string replaceBuildLog(std::string why) {
  const auto open = why.find(" ("), close = why.find("): ");
  if (open != std::string::npos && close != std::string::npos && close > open)
    why.erase(open, close + 1 - open);
  return why;
}
}  // namespace

ExportResult exportRobot(const robot::Robot& robot, const ExportOptions& options) {
  if (!options.stlDir && !options.arduinoDir && !options.bomFile && !options.sheetDir) {
    throw Error(
        "export: nothing to do (ask for STL files, an Arduino sketch, a bill of materials or an assembly "
        "sheet)");
  }
  if (options.sheetDir) {
    std::error_code ec;
    if (std::filesystem::exists(*options.sheetDir, ec) &&
        !std::filesystem::is_directory(*options.sheetDir, ec))
      throw Error("sheet: '" + options.sheetDir->string() +
                  "' exists and is not a directory (give a directory for --sheet)");
  }
  ExportResult result;
  result.name = safeName(options.name.empty() ? robot.name : options.name);
  // Structure only: limits are reported by the pin assignment, naming the part that does not fit.
  body::BodyConstraints structural;
  structural.maxMotors = INT_MAX;
  structural.maxSensors = INT_MAX;
  structural.checkOverlap = false;
  if (auto why = body::checkBody(robot.body, structural)) {
    throw Error("robot '" + robot.name + "': invalid body: " + *why);
  }
  // The sketch first: it fails fastest on a robot that cannot be built.
  if (options.arduinoDir) {
    for (auto& f : writeSketch(*options.arduinoDir, robot, result.name, options.arduino))
      result.files.push_back(f);
    if (options.measureFirmware) result.firmware = measureFirmware(*options.arduinoDir, result.name);
  } else if (options.sheetDir && options.measureFirmware) {
    const ScratchDir scratch("recolab-sketch");
    writeSketch(scratch.path, robot, result.name, options.arduino);
    result.firmware = measureFirmware(scratch.path, result.name);
    result.firmware.why = replaceBuildLog(result.firmware.why);
  }
  if (!options.measureFirmware) result.firmware.why = "the sketch was not built (asked not to)";
  std::vector<PrintedPiece> pieces;
  if (options.stlDir || options.bomFile || options.sheetDir) pieces = printedPieces(robot.body, options.cad);
  if (options.stlDir) {
    const CadFiles cad = writeCad(*options.stlDir, robot.body, result.name, pieces, options.cad);
    for (const auto& f : cad.pieces) result.files.push_back(f);
    result.files.push_back(cad.assemblyStl);
    result.files.push_back(cad.assemblyObj);
    result.warnings = cad.warnings;
  } else {
    for (const auto& p : pieces) {
      if (!p.warning.empty() &&
          std::find(result.warnings.begin(), result.warnings.end(), p.warning) == result.warnings.end())
        result.warnings.push_back(p.warning);
    }
  }
  if (options.bomFile) {
    result.bom = billOfMaterials(robot, result.name, pieces);
    auto csv = *options.bomFile, md = *options.bomFile;
    csv.replace_extension(".csv");
    md.replace_extension(".md");
    writeTextFile(csv, bomCsv(result.bom));
    writeTextFile(md, bomMarkdown(result.bom));
    result.files.push_back(csv);
    result.files.push_back(md);
  }
  if (options.sheetDir) {
    const AssemblySheet sheet = assemblySheet(robot, result.name, pieces, options.arduino, result.firmware);
    if (!options.bomFile) result.bom = sheet.bom;
    const SheetFiles files = writeSheet(*options.sheetDir, robot, sheet, pieces, options.cad);
    result.files.push_back(files.index);
    for (const auto& f : files.pictures) result.files.push_back(f);
  }
  return result;
}

}  // namespace recolab::exporter
