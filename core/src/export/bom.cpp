// SPDX-License-Identifier: GPL-3.0-or-later
// Bill of materials: counted from the body, masses from the simulated geometry, volumes from the meshes.

#include "recolab/export/bom.hpp"

#include <algorithm>
#include <iomanip>
#include <map>
#include <sstream>

#include "recolab/body/geometry.hpp"
#include "recolab/common/text.hpp"
#include "recolab/export/enclosure.hpp"

namespace recolab::exporter {

namespace {

using body::PartType;

// RFC 4180 quoting where needed.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string mdCell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

PrintEstimate estimatePrint(const Mesh& mesh, const PrintAssumptions& a) {
  PrintEstimate e;
  e.volumeMm3 = signedVolume(mesh);
  e.surfaceMm2 = surfaceArea(mesh);
  const double walls = std::min(e.volumeMm3, e.surfaceMm2 * a.wallMm);
  e.plasticMm3 = walls + a.infill * (e.volumeMm3 - walls);
  e.massG = e.plasticMm3 / kCubicMmPerCm3 * a.density;
  e.minutes = e.plasticMm3 / a.flowMm3PerS / 60.0;
  return e;
}

std::string describe(const PrintAssumptions& a) {
  return "PLA at " + formatFixed(a.density, 2) + " g/cm³; walls and top/bottom skins " +
         formatFixed(a.wallMm, 1) + " mm thick over the whole surface, " + formatFixed(100.0 * a.infill, 0) +
         "% infill inside; " + formatFixed(a.flowMm3PerS, 1) +
         " mm³/s of plastic (50 mm/s, 0.45 mm lines, 0.2 mm layers); travel, heating and supports not "
         "counted";
}

BillOfMaterials billOfMaterials(const robot::Robot& robot, const std::string& robotName,
                                const std::vector<PrintedPiece>& pieces) {
  BillOfMaterials bom;
  bom.robotName = robotName;
  const body::Assembly assembly = body::assemble(robot.body);
  std::map<PartType, std::pair<int, double>> perType;  // count, mass kg
  // An active hinge holds an angle (a position servo); a rotator, an active wheel or a wheg turns at a
  // commanded speed (the simulator drives them by velocity), which takes a continuous-rotation servo of the
  // same size: two items to buy, each counted.
  int positionServos = 0, rotationServos = 0;
  for (const auto& p : assembly.parts) {
    double m = 0.0;
    for (const auto& l : p.geometry.links) m += l.mass();
    auto& e = perType[p.node->type];
    ++e.first;
    e.second += m;
    bom.totalMassG += m * kGramsPerKg;
    ++bom.parts;
    if (body::isMotor(p.node->type)) ++bom.servos;
    positionServos += p.node->type == PartType::ActiveHinge;
    rotationServos += body::isRotationMotor(p.node->type);
    if (body::isSensor(p.node->type)) ++bom.sensors;
  }
  for (const auto& [type, e] : perType) {
    const auto& spec = body::partSpec(type);
    bom.lines.push_back(
        {"part", std::string(spec.name), e.first, e.second * kGramsPerKg, 0.0,
         std::string(spec.robogenType) + (spec.printable ? ", printed" : ", bought/assembled")});
  }
  if (positionServos > 0)
    bom.lines.push_back({"servo", "hobby servo 27.5 x 36.5 x 16.25 mm (>= 0.177 N m, 50 rpm)", positionServos,
                         0.0, 0.0, "one per active hinge; mass counted in its part"});
  if (rotationServos > 0)
    bom.lines.push_back(
        {"servo", "continuous-rotation hobby servo 27.5 x 36.5 x 16.25 mm (>= 0.177 N m, 50 rpm)",
         rotationServos, 0.0, 0.0, "one per rotator, active wheel and wheg; mass counted in its part"});
  for (PartType t : {PartType::LightSensor, PartType::IrSensor}) {
    const auto it = perType.find(t);
    if (it == perType.end()) continue;
    bom.lines.push_back({"sensor",
                         t == PartType::LightSensor ? "light sensor (photo-transistor, analog)"
                                                    : "IR distance sensor (analog, ~0.25 m range)",
                         it->second.first, 0.0, 0.0, "mass counted in its part"});
  }
  // The electronics, and where each goes: inside the core if it fits its measured free space.
  const ElectronicsFit fit = coreElectronicsFit();
  for (const auto& [component, inside] : fit.components) {
    bom.lines.push_back(
        {"electronics", component.name, 1, 0.0, 0.0,
         std::string(inside ? "inside the core" : "on top of the core (does not fit inside)") +
             "; mass counted in core"});
  }
  for (const auto& p : pieces) {
    const double cm3 = p.volume / kCubicMmPerCm3;
    bom.printVolumeCm3 += cm3;
    ++bom.printedPieces;
    bom.lines.push_back({"print", p.fileName(robotName), 1, cm3 * kPlaDensity, cm3,
                         "part " + p.partId + (p.piece.empty() ? "" : ", " + p.piece + " piece") + "; " +
                             pieceSourceName(p.source) + (p.design.empty() ? "" : " " + p.design)});
  }
  bom.filamentG = bom.printVolumeCm3 * kPlaDensity;
  return bom;
}

std::string bomCsv(const BillOfMaterials& bom) {
  std::ostringstream s;
  s << "category,item,quantity,mass_g,volume_cm3,notes\n";
  for (const auto& l : bom.lines) {
    s << csvField(l.category) << ',' << csvField(l.item) << ',' << l.quantity << ','
      << formatFixed(l.massG, 3) << ',' << formatFixed(l.volumeCm3, 3) << ',' << csvField(l.notes) << '\n';
  }
  s << "total,parts," << bom.parts << ',' << formatFixed(bom.totalMassG, 3)
    << ",0.000,mass of all parts as simulated\n";
  s << "total,printed pieces," << bom.printedPieces << ',' << formatFixed(bom.filamentG, 3) << ','
    << formatFixed(bom.printVolumeCm3, 3) << ",PLA at " << kPlaDensity << " g/cm3; solid infill\n";
  return s.str();
}

std::string bomMarkdown(const BillOfMaterials& bom) {
  std::ostringstream s;
  s << "# Bill of materials: " << mdCell(bom.robotName) << "\n\n"
    << "- parts: " << bom.parts << " (servos: " << bom.servos << ", sensors: " << bom.sensors << ")\n"
    << "- total mass: " << formatFixed(bom.totalMassG, 1) << " g (parts table, as simulated)\n"
    << "- printed pieces: " << bom.printedPieces << ", print volume " << formatFixed(bom.printVolumeCm3, 2)
    << " cm³ (≈ " << formatFixed(bom.filamentG, 1) << " g of PLA at solid infill)\n";
  const std::pair<const char*, const char*> sections[] = {{"part", "Parts"},
                                                          {"servo", "Servos"},
                                                          {"sensor", "Sensors"},
                                                          {"electronics", "Electronics"},
                                                          {"print", "Printed pieces"}};
  for (const auto& [category, title] : sections) {
    bool any = false;
    for (const auto& l : bom.lines) any = any || l.category == category;
    if (!any) continue;
    s << "\n## " << title
      << "\n\n| item | quantity | mass (g) | volume (cm³) | notes |\n|---|---:|---:|---:|---|\n";
    for (const auto& l : bom.lines) {
      if (l.category != category) continue;
      s << "| " << mdCell(l.item) << " | " << l.quantity << " | " << formatFixed(l.massG, 2) << " | "
        << formatFixed(l.volumeCm3, 2) << " | " << mdCell(l.notes) << " |\n";
    }
  }
  return s.str();
}

}  // namespace recolab::exporter
