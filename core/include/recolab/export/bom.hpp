// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Bill of materials of a robot (SPEC §8): part counts per type with their masses (parts table),
/// servos, sensors, electronics, and the print volume of the printed pieces (from their meshes).

#include <string>
#include <vector>

#include "recolab/export/cad.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::exporter {

/// PLA density used for the filament estimate, g/cm³.
inline constexpr double kPlaDensity = 1.24;
inline constexpr double kCubicMmPerCm3 = 1000.0;
inline constexpr double kGramsPerKg = 1000.0;

/// How a printed piece's plastic and print time are estimated from its mesh (the sheet's parts to print):
/// the one home of these assumptions. A piece prints as walls (perimeters and top/bottom skins) of
/// `wallMm` over its whole surface, plus `infill` of the volume inside them; the extruder lays
/// `flowMm3PerS` of plastic per second (50 mm/s with 0.45 mm lines of 0.2 mm layers), travel and heating
/// not counted.
struct PrintAssumptions {
  double wallMm = 0.8;       ///< two 0.4 mm perimeters; top and bottom skins as thick
  double infill = 0.20;      ///< fraction of the interior filled
  double flowMm3PerS = 4.5;  ///< 50 mm/s × 0.45 mm × 0.2 mm
  double density = kPlaDensity;
};
inline constexpr PrintAssumptions kPrintAssumptions{};

/// Estimate for one piece.
struct PrintEstimate {
  double volumeMm3 = 0.0;   ///< the solid's volume
  double surfaceMm2 = 0.0;  ///< its surface
  double plasticMm3 = 0.0;  ///< walls (surface × wall, at most the volume) + infill × the rest
  double massG = 0.0;       ///< plasticMm3 × density
  double minutes = 0.0;     ///< plasticMm3 / flow
};
PrintEstimate estimatePrint(const Mesh& mesh, const PrintAssumptions& assumptions = kPrintAssumptions);
/// One line naming the assumptions, for the sheet and logs.
std::string describe(const PrintAssumptions& assumptions);

/// One line of the bill.
struct BomLine {
  std::string category;  ///< "part", "servo", "sensor", "electronics", "print"
  std::string item;
  int quantity = 0;
  double massG = 0.0;      ///< total mass of the line, g (0 when it is counted in a part's mass)
  double volumeCm3 = 0.0;  ///< printed volume of the line, cm³ (print lines only)
  std::string notes;
  bool operator==(const BomLine&) const = default;
};

struct BillOfMaterials {
  std::string robotName;
  std::vector<BomLine> lines;
  int parts = 0, servos = 0, sensors = 0, printedPieces = 0;
  double totalMassG = 0.0;      ///< sum of the parts' masses (the parts table, as simulated), g
  double printVolumeCm3 = 0.0;  ///< sum of the printed pieces' mesh volumes, cm³
  double filamentG = 0.0;       ///< printVolumeCm3 × kPlaDensity (solid infill), g
  bool operator==(const BillOfMaterials&) const = default;
};

/// The bill for `robot` whose printed pieces are `pieces` (printedPieces(robot.body)).
BillOfMaterials billOfMaterials(const robot::Robot& robot, const std::string& robotName,
                                const std::vector<PrintedPiece>& pieces);

/// CSV: header `category,item,quantity,mass_g,volume_cm3,notes`, one row per line, then total rows.
std::string bomCsv(const BillOfMaterials& bom);
/// Markdown: a summary and one table per category.
std::string bomMarkdown(const BillOfMaterials& bom);

}  // namespace recolab::exporter
