// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The assembly sheet (`recolab-cli export --sheet DIR`): a self-contained HTML page with SVG
/// pictures that takes a builder from the parts to print to the wired robot. Its contents come from the
/// same code as the other outputs: the printed pieces (cad.hpp), the bill of materials (bom.hpp), the pin
/// map and servo law of the sketch (arduino.hpp), the parts placed where the simulator has them at t = 0
/// (placedPieceMeshes), and the core's measured free space (enclosure.hpp).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "recolab/export/arduino.hpp"
#include "recolab/export/bom.hpp"
#include "recolab/export/cad.hpp"
#include "recolab/export/enclosure.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::exporter {

/// Identical printed pieces (same design or generator, same piece, same mesh volume) counted together.
struct PrintGroup {
  std::string what;  ///< e.g. "active_hinge parent piece (RoboGen design ActiveHinge_Frame.stl)"
  std::vector<std::string> files;  ///< the STL files `--stl` writes for them, one per piece
  PrintEstimate each;              ///< estimate for one piece
  int count() const { return static_cast<int>(files.size()); }
};

/// One assembly step: one part, mounted on its parent (the core is the first step, on nothing).
struct AssemblyStep {
  int number = 0;  ///< 1-based
  std::string partId;
  body::PartType type = body::PartType::Core;
  std::string parentId;    ///< empty for the core
  int parentSlot = 0;      ///< the parent's child slot
  std::string slotFacing;  ///< where that slot faces in the robot frame, e.g. "+x (forward)"
  int orientation = 0;     ///< quarter turns about the slot's axis, as in the robot file
  /// Quarter turns about the slot's axis the part really has, from its assembled pose (RoboGen's planar
  /// build keeps a fixed brick level with the core and a bar bending in the plane, whatever the file says).
  int turn = 0;
  /// Position servos (active hinges): the network output the simulator treats as the joint's zero, its angle
  /// and the pulse the sketch sends for it (its trim included).
  std::optional<double> neutralOutput, neutralAngleDeg, neutralPulseUs;
  std::string pin;      ///< "D9", "A0" for motors and sensors (the sketch's pin map); empty otherwise
  std::string picture;  ///< file name of its SVG in the sheet directory
};

/// One wire of the wiring table.
struct Wire {
  std::string partId;
  std::string what;  ///< e.g. "active hinge servo (signal)"
  std::string pin;   ///< board pin
};

struct AssemblySheet {
  std::string name;
  std::vector<PrintGroup> prints;
  BillOfMaterials bom;
  std::vector<AssemblyStep> steps;
  std::vector<Wire> wiring;
  FirmwareSize firmware;
  ElectronicsFit electronics;
  ArduinoOptions arduino;
};

/// The sheet's contents for `robot` (name: the file-name-safe name), its printed `pieces` and the sketch's
/// options; `firmware` is the measured size of its sketch (measureFirmware). Throws Error if pins cannot be
/// assigned (naming the part).
AssemblySheet assemblySheet(const robot::Robot& robot, const std::string& name,
                            const std::vector<PrintedPiece>& pieces, const ArduinoOptions& arduino,
                            const FirmwareSize& firmware);

/// Files written by writeSheet.
struct SheetFiles {
  std::filesystem::path index;                  ///< DIR/index.html
  std::vector<std::filesystem::path> pictures;  ///< DIR/robot.svg, then one per step (DIR/step-NN.svg)
};

/// Writes DIR/index.html and its pictures (created; files of an earlier sheet are overwritten). Throws Error
/// naming DIR if it exists and is not a directory, or a file cannot be written.
SheetFiles writeSheet(const std::filesystem::path& dir, const robot::Robot& robot, const AssemblySheet& sheet,
                      const std::vector<PrintedPiece>& pieces, const CadOptions& cad = {});

}  // namespace recolab::exporter
