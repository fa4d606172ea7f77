// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file One call that writes everything the physical robot needs (SPEC §8): used by `recolab-cli export`
/// and the GUI's export action.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "recolab/export/arduino.hpp"
#include "recolab/export/bom.hpp"
#include "recolab/export/cad.hpp"
#include "recolab/export/sheet.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::exporter {

struct ExportOptions {
  std::optional<std::filesystem::path> stlDir;      ///< printed pieces + assembly (STL, OBJ)
  std::optional<std::filesystem::path> arduinoDir;  ///< the sketch directory
  /// Bill of materials: both `<stem>.csv` and `<stem>.md` are written next to this path.
  std::optional<std::filesystem::path> bomFile;
  /// The assembly sheet: `index.html` and its SVG pictures (sheet.hpp).
  std::optional<std::filesystem::path> sheetDir;
  /// Build the sketch with arduino-mk and report its flash and RAM (measureFirmware): in the sketch
  /// directory, or for a sheet without one in a scratch directory (about a minute; the CLI does it unless
  /// told `--no-build`).
  bool measureFirmware = false;
  std::string name;  ///< robot name used in file names; empty = the robot's own name
  CadOptions cad;
  ArduinoOptions arduino;
};

struct ExportResult {
  std::string name;  ///< the (sanitised) name used in file names
  std::vector<std::filesystem::path> files;
  BillOfMaterials bom;                ///< filled when a BOM or a sheet was written
  FirmwareSize firmware;              ///< the sketch's size, when measured (see FirmwareSize::why)
  std::vector<std::string> warnings;  ///< fallbacks taken (CadFiles::warnings), for the user
};

/// `name` made safe for file names and the Arduino IDE: letters, digits, '_' and '-' kept, anything else
/// becomes '_'; a leading digit or '-' gets a "robot_" prefix; empty becomes "robot".
std::string safeName(const std::string& name);

/// Writes the requested outputs. Throws Error if none is requested, the sheet's directory is an existing
/// file, the robot is invalid (brain does not
/// match body), a pin cannot be assigned, or a file cannot be written. Checks the body's structure but not
/// its constraints (a robot too big for the Leonardo fails at pin assignment, naming the part).
ExportResult exportRobot(const robot::Robot& robot, const ExportOptions& options);

}  // namespace recolab::exporter
