// SPDX-License-Identifier: GPL-3.0-or-later
// The assembly sheet: every part in exactly one step with its parent first (against the robot's tree), the
// sheet's pins read back from its HTML equal the ones in the sketch's recolab_robot.h, the pictures are
// well-formed XML, a step's highlighted part covers where the simulator puts it at t = 0 (projected
// independently here), the servo neutral is the simulator's joint zero through the sketch's constants, the
// print estimates and the core's free space against hand-computed values, and clear errors.

#include "recolab/export/sheet.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <vector>
// GCC 12 reports std::regex's own std::function members as maybe-uninitialized in the sanitizer build
// (-O1 -fsanitize=address,undefined): a false positive inside libstdc++, not in this file.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <regex>
#pragma GCC diagnostic pop
#include <sstream>

#include "core/export/sim_poses.hpp"
#include "core/export/stl_check.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/export/export.hpp"
#include "support/fixtures.hpp"
#include "support/sanitizer.hpp"

namespace recolab::exporter {
namespace {

using body::PartType;
using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

std::string readText(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

FirmwareSize notMeasured() {
  FirmwareSize f;
  f.why = "not measured in this test";
  return f;
}

// The robot's tree walked here: part id -> (parent id, slot, orientation).
void walk(const body::BodyNode& n, const std::string& parent,
          std::map<std::string, std::tuple<std::string, int, int>>& out) {
  out[n.id] = {parent, n.parentSlot, n.orientation};
  for (const auto& c : n.children) walk(c, n.id, out);
}

class SheetSteps : public ::testing::TestWithParam<const char*> {};

TEST_P(SheetSteps, EveryPartOnceParentsFirst) {
  const robot::Robot r = robot::loadRobot(test::robogenRobot(GetParam()));
  const auto pieces = printedPieces(r.body);
  const AssemblySheet sheet = assemblySheet(r, "r", pieces, ArduinoOptions{}, notMeasured());
  std::map<std::string, std::tuple<std::string, int, int>> tree;
  walk(r.body.root, "", tree);
  ASSERT_EQ(sheet.steps.size(), tree.size());
  std::map<std::string, int> stepOf;
  for (const auto& st : sheet.steps) {
    EXPECT_TRUE(stepOf.emplace(st.partId, st.number).second) << st.partId << " in two steps";
    ASSERT_TRUE(tree.count(st.partId)) << st.partId;
    const auto& [parent, slot, orientation] = tree.at(st.partId);
    EXPECT_EQ(st.parentId, parent) << st.partId;
    if (parent.empty()) continue;
    EXPECT_EQ(st.parentSlot, slot) << st.partId;
    EXPECT_EQ(st.orientation, orientation) << st.partId;
    // Hinges and sensors are turned as the file says (bricks and bars follow RoboGen's planar rule).
    if (st.type == PartType::ActiveHinge || st.type == PartType::PassiveHinge || body::isSensor(st.type)) {
      EXPECT_EQ(st.turn, orientation) << st.partId;
    }
    ASSERT_TRUE(stepOf.count(parent)) << st.partId << " comes before its parent " << parent;
    EXPECT_LT(stepOf.at(parent), st.number);
  }
  // Each printed piece is counted once in the parts to print.
  int counted = 0;
  for (const auto& g : sheet.prints) counted += g.count();
  EXPECT_EQ(counted, static_cast<int>(pieces.size()));
}

// Under ASan the robots with parametric bars (built by OpenSCAD, the slowest) run in the plain build only.
INSTANTIATE_TEST_SUITE_P(
    RobogenAndEvolved, SheetSteps,
    ::testing::ValuesIn(test::kUnderAsan
                            ? std::vector<const char*>{"walkingStarfish", "gait-sensor-snake", "gait-hexapod"}
                            : std::vector<const char*>{"walkingStarfish", "gait-sensor-snake", "gait-hexapod",
                                                       "gait-param-legs", "evolved-s11-g30"}));

// Wiring rows of the sheet's HTML: part id -> pin.
std::map<std::string, std::string> sheetPins(const std::string& html) {
  std::map<std::string, std::string> out;
  const std::regex row(
      R"(<tr><td><code>([^<]+)</code></td><td>([^<]+)</td><td class="pin">([^<]+)</td></tr>)");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string what = (*it)[2];
    if (what.find("MPU-6050") != std::string::npos) continue;
    out[(*it)[1]] = (*it)[3];
  }
  return out;
}

// Pin-map comments of recolab_robot.h ("D9: active hinge 'H1'", "A0: light sensor 'L1'"): part id -> pin.
std::map<std::string, std::string> headerPins(const std::string& header) {
  std::map<std::string, std::string> out;
  const std::regex comment(R"(/\* ([DA][0-9]+): [a-zA-Z ]+ '([^']+)' \*/)");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), comment); it != std::sregex_iterator();
       ++it)
    out[(*it)[2]] = (*it)[1];
  return out;
}

TEST(Sheet, PinsAreTheSketchPins) {
  // Under ASan one robot with RoboGen's pins (its servos and sensors); the plain build runs both robots with
  // both pin maps (every sheet is drawn with its pictures, a minute under ASan).
  const std::vector<const char*> robots =
      test::kUnderAsan ? std::vector<const char*>{"gait-sensor-snake"}
                       : std::vector<const char*>{"gait-sensor-snake", "walkingStarfish"};
  const std::vector<PinMap> pinMaps =
      test::kUnderAsan ? std::vector<PinMap>{PinMap{}}
                       : std::vector<PinMap>{PinMap{}, PinMap{{12, 4, 7, 8, 9, 10, 11, 5}, {5, 3, 1, 0}}};
  for (const char* name : robots) {
    const robot::Robot r = robot::loadRobot(test::robogenRobot(name));
    for (const PinMap& pins : pinMaps) {
      ArduinoOptions o;
      o.pins = pins;
      const auto dir = test::scratchDir(std::string("sheet-pins-") + name);
      const auto pieces = printedPieces(r.body);
      const SheetFiles files =
          writeSheet(dir / "sheet", r, assemblySheet(r, "r", pieces, o, notMeasured()), pieces);
      writeSketch(dir / "sketch", r, "r", o);
      const auto fromSheet = sheetPins(readText(files.index));
      const auto fromHeader = headerPins(readText(dir / "sketch" / "recolab_robot.h"));
      const body::BodyStats st = body::stats(r.body);
      EXPECT_EQ(static_cast<int>(fromHeader.size()), st.motors + st.sensors) << name;
      EXPECT_EQ(fromSheet, fromHeader) << name;
    }
  }
}

// A minimal XML well-formedness check: one root, tags balanced and nested, attributes quoted.
void expectWellFormedXml(const std::string& text, const std::string& what) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t i = text.find('<');
  ASSERT_EQ(text.compare(0, 5, "<?xml"), 0) << what;
  i = text.find("?>") + 2;
  const std::regex tag(R"(^<(/?)([A-Za-z][A-Za-z0-9:_-]*)((\s+[A-Za-z:_-]+="[^"<]*")*)\s*(/?)>)");
  while ((i = text.find('<', i)) != std::string::npos) {
    std::smatch m;
    const std::string rest = text.substr(i, std::min<std::size_t>(4000, text.size() - i));
    ASSERT_TRUE(std::regex_search(rest, m, tag)) << what << ": bad tag at " << rest.substr(0, 80);
    const bool closing = m[1] == "/", empty = m[5] == "/";
    if (closing) {
      ASSERT_FALSE(open.empty()) << what;
      ASSERT_EQ(open.back(), m[2]) << what;
      open.pop_back();
    } else {
      if (open.empty()) ++roots;
      if (!empty) open.push_back(m[2]);
      if (open.empty() && empty) ++roots;
    }
    i += static_cast<std::size_t>(m.length(0));
  }
  EXPECT_TRUE(open.empty()) << what;
  EXPECT_EQ(roots, 1) << what;
}

double attrNumber(const std::string& svg, const std::string& name, int index) {
  const auto at = svg.find(name + "=\"");
  EXPECT_NE(at, std::string::npos) << name;
  std::istringstream s(svg.substr(at + name.size() + 2));
  double v = 0;
  for (int k = 0; k <= index; ++k) s >> v;
  return v;
}

// Bounds of the points of every path of class "new".
std::pair<Vector2d, Vector2d> highlightBounds(const std::string& svg) {
  Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  const std::regex path(R"xx(<path class="new [^"]*" d="([^"]+)")xx");
  const std::regex number(R"([-0-9.]+)");
  int n = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), path); it != std::sregex_iterator(); ++it) {
    const std::string d = (*it)[1];
    std::vector<double> v;
    for (auto jt = std::sregex_iterator(d.begin(), d.end(), number); jt != std::sregex_iterator(); ++jt)
      v.push_back(std::stod((*jt)[0]));
    for (std::size_t k = 0; k + 1 < v.size(); k += 2) {
      lo = lo.cwiseMin(Vector2d(v[k], v[k + 1]));
      hi = hi.cwiseMax(Vector2d(v[k], v[k + 1]));
    }
    ++n;
  }
  EXPECT_GT(n, 0);
  return {lo, hi};
}

TEST(Sheet, PicturesAreXmlAndTheNewPartIsWhereTheSimulatorPutsIt) {
  const robot::Robot r = robot::loadRobot(test::robogenRobot("walkingStarfish"));
  const auto pieces = printedPieces(r.body);
  const auto dir = test::scratchDir("sheet-pictures");
  const AssemblySheet sheet = assemblySheet(r, "r", pieces, ArduinoOptions{}, notMeasured());
  const SheetFiles files = writeSheet(dir, r, sheet, pieces);
  ASSERT_EQ(files.pictures.size(), sheet.steps.size() + 1);
  std::uintmax_t total = 0;
  for (const auto& p : files.pictures) {
    expectWellFormedXml(readText(p), p.string());
    total += std::filesystem::file_size(p);
  }
  std::cout << "[ sheet ] walkingStarfish: " << files.pictures.size() << " pictures, " << total / 1024
            << " KiB in all, robot.svg " << std::filesystem::file_size(files.pictures[0]) / 1024 << " KiB\n";
  if (test::haveProgram("xmllint")) {
    for (const auto& p : files.pictures) {
      const auto [status, out] = test::runCommand("xmllint --noout '" + p.string() + "'");
      EXPECT_EQ(status, 0) << p << ": " << out;
    }
  }

  // The simulator's pose of every part at t = 0, relative to the core.
  const std::vector<Isometry3d> simPoses = test::simulatedPartPoses(r);
  const body::Assembly assembly = body::assemble(r.body);
  int checked = 0;
  for (std::size_t k = 0; k < assembly.parts.size(); ++k) {
    const auto& part = assembly.parts[k];
    const Isometry3d& simPose = simPoses.at(k);
    if (part.node->type != PartType::ActiveHinge || checked >= 2) continue;
    // Every vertex of the part's printed pieces and every corner of its simulated servo box, placed by the
    // simulator's pose, projected with the picture's own projection.
    const std::string svg = readText(dir / sheet.steps[k].picture);
    const double scale = attrNumber(svg, "data-scale", 0);
    const Vector2d offset(attrNumber(svg, "data-offset", 0), attrNumber(svg, "data-offset", 1));
    const Vector3d right(attrNumber(svg, "data-right", 0), attrNumber(svg, "data-right", 1),
                         attrNumber(svg, "data-right", 2));
    const Vector3d up(attrNumber(svg, "data-up", 0), attrNumber(svg, "data-up", 1),
                      attrNumber(svg, "data-up", 2));
    std::vector<Vector3d> points;
    for (const auto& p : pieces) {
      if (p.partId != part.node->id) continue;
      for (const auto& v : p.mesh.vertices) points.push_back(simPose * (p.partFromPrint * v));
    }
    for (const auto& l : part.geometry.links) {
      for (const auto& b : l.boxes) {
        if (!test::isServoBox(b)) continue;
        for (int c = 0; c < 8; ++c) {
          const Vector3d corner((c & 1 ? 1 : -1) * b.halfExtents.x(), (c & 2 ? 1 : -1) * b.halfExtents.y(),
                                (c & 4 ? 1 : -1) * b.halfExtents.z());
          points.push_back(simPose * (1000.0 * (b.center + b.axes * corner)));
        }
      }
    }
    Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& p : points) {
      const Vector2d q(offset.x() + scale * p.dot(right), offset.y() - scale * p.dot(up));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const auto [glo, ghi] = highlightBounds(svg);
    // 0.1 px rounding of the picture, and the simulator's float poses (< 1 mm · scale is far more).
    const double tol = 0.15 + 0.01 * scale;
    EXPECT_LT((glo - lo).cwiseAbs().maxCoeff(), tol)
        << part.node->id << ": " << glo.transpose() << " vs " << lo.transpose();
    EXPECT_LT((ghi - hi).cwiseAbs().maxCoeff(), tol)
        << part.node->id << ": " << ghi.transpose() << " vs " << hi.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

// avr-style defines of recolab_robot.h: "#define NAME 1500.0f".
double define(const std::string& header, const std::string& name) {
  const std::regex d("#define " + name + " ([-0-9.e]+)f?");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(header, m, d)) << name;
  return m.empty() ? 0.0 : std::stod(m[1]);
}

// The values of a table of recolab_robot.h, in order.
std::vector<double> table(const std::string& header, const std::string& name) {
  const auto at = header.find(name + "[");
  EXPECT_NE(at, std::string::npos) << name;
  const auto open = header.find('{', at), close = header.find("};", at);
  std::vector<double> out;
  const std::string body = header.substr(open + 1, close - open - 1);
  const std::regex value(R"((^|\n)\s*([-0-9.e]+)f?[, ])");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), value); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[2]));
  return out;
}

TEST(Sheet, ServoNeutralIsTheSimulatorsJointZero) {
  const robot::Robot r = robot::loadRobot(test::robogenRobot("walkingStarfish"));
  for (const auto& [range, trims] :
       {std::pair{45.0, std::vector<double>{}}, std::pair{60.0, std::vector<double>{12.5, -30, 0, 7}}}) {
    ArduinoOptions o;
    o.servoRangeDeg = range;
    o.servoTrimUs = trims;
    const auto dir = test::scratchDir("sheet-neutral");
    writeSketch(dir, r, "r", o);
    const std::string h = readText(dir / "recolab_robot.h");
    // The simulator's target is (2y − 1) · range (sim/simulation.cpp): zero at y = 0.5; the firmware's pulse
    // for y is centre + trim + (2y − 1) · range · µs per degree (recolab_robot.h's constants and tables).
    const double y0 = 0.5;
    const double pulse = define(h, "RN_SERVO_CENTER_US") +
                         (2 * y0 - 1) * define(h, "RN_SERVO_RANGE_DEG") * define(h, "RN_SERVO_US_PER_DEG");
    EXPECT_NEAR(define(h, "RN_SERVO_NEUTRAL_OUTPUT"), y0, 1e-7);
    const std::vector<double> trim = table(h, "rn_servo_trim_us");
    const auto pins = headerPins(h);
    const std::vector<double> servoPins = table(h, "rn_servo_pin");
    ASSERT_EQ(trim.size(), servoPins.size());
    std::map<std::string, double> trimOf;  // part id -> trim, through the pin tables
    for (const auto& [part, pin] : pins) {
      for (std::size_t i = 0; i < servoPins.size(); ++i)
        if (pin == "D" + std::to_string(static_cast<int>(servoPins[i]))) trimOf[part] = trim[i];
    }
    const AssemblySheet sheet = assemblySheet(r, "r", printedPieces(r.body), o, notMeasured());
    int hinges = 0;
    for (const auto& st : sheet.steps) {
      if (st.type != PartType::ActiveHinge) {
        EXPECT_FALSE(st.neutralPulseUs) << st.partId;
        continue;
      }
      ++hinges;
      ASSERT_TRUE(st.neutralPulseUs) << st.partId;
      ASSERT_TRUE(trimOf.count(st.partId)) << st.partId;
      EXPECT_NEAR(*st.neutralPulseUs, pulse + trimOf.at(st.partId), 1e-5) << st.partId;
      EXPECT_NEAR(*st.neutralOutput, y0, test::kExact);
      EXPECT_NEAR(*st.neutralAngleDeg, 0.0, test::kExact);
    }
    EXPECT_EQ(hinges, body::stats(r.body).motors);
    if (!trims.empty()) {
      EXPECT_NEAR(trimOf.at("Knee2"), -30.0, 1e-6);  // the second servo (D10)
    }
  }
  ArduinoOptions bad;
  bad.servoTrimUs = {250};
  test::expectError([&] { generateSketch(r, "r", bad); }, {"servo trim 1", "200"});
  bad.servoTrimUs = std::vector<double>(9, 0.0);
  test::expectError([&] { generateSketch(r, "r", bad); }, {"9 servo trims", "8 servos"});
}

TEST(Sheet, PrintEstimateOfACube) {
  Solid cube;
  cube.add.push_back({Vector3d::Zero(), Eigen::Matrix3d::Identity(), Vector3d(10, 10, 10)});  // 20 mm cube
  const PrintEstimate e = estimatePrint(meshSolid(cube));
  // Hand-computed: V = 8000 mm³, A = 2400 mm², walls 2400 · 0.8 = 1920 mm³, infill 0.2 · 6080 = 1216 mm³.
  EXPECT_NEAR(e.volumeMm3, 8000.0, 1e-6);
  EXPECT_NEAR(e.surfaceMm2, 2400.0, 1e-6);
  EXPECT_NEAR(e.plasticMm3, 3136.0, 1e-6);
  EXPECT_NEAR(e.massG, 3.136 * 1.24, test::kTight);
  EXPECT_NEAR(e.minutes, 3136.0 / 4.5 / 60.0, test::kTight);
  // A thin plate is all wall: never more plastic than the solid has.
  Solid plate;
  plate.add.push_back({Vector3d::Zero(), Eigen::Matrix3d::Identity(), Vector3d(10, 10, 0.25)});
  const PrintEstimate p = estimatePrint(meshSolid(plate));
  EXPECT_NEAR(p.plasticMm3, p.volumeMm3, 1e-6);
}

TEST(Sheet, FreeBoxOfAHollowCubeAndOfRobogensCore) {
  // A 40 mm cube with 2 mm walls: outer faces outwards, inner faces inwards (reversed).
  Solid outer, inner;
  outer.add.push_back({Vector3d::Zero(), Eigen::Matrix3d::Identity(), Vector3d(20, 20, 20)});
  inner.add.push_back({Vector3d(1, 0, 0), Eigen::Matrix3d::Identity(), Vector3d(18, 18, 18)});
  Mesh shell = meshSolid(outer);
  Mesh hole = meshSolid(inner);
  for (auto& t : hole.triangles) std::swap(t[1], t[2]);
  shell.append(hole);
  const Bounds free = freeBoxAtCentre(shell);
  // The hole is −17..19 in x, −18..18 in y and z.
  EXPECT_NEAR(free.min.x(), -17.0, 0.25);
  EXPECT_NEAR(free.max.x(), 19.0, 0.25);
  EXPECT_NEAR(free.min.y(), -18.0, 0.25);
  EXPECT_NEAR(free.max.z(), 18.0, 0.25);
  // A solid centre is refused.
  EXPECT_THROW(freeBoxAtCentre(meshSolid(outer)), Error);

  const ElectronicsFit fit = coreElectronicsFit();
  std::cout << "[ core ] outside " << fit.outsideMm.transpose() << " mm, free inside "
            << fit.cavityMm.transpose() << " mm\n";
  for (const auto& [c, ok] : fit.components)
    std::cout << "[ core ] " << c.name << ": " << (ok ? "fits" : "does not fit") << "\n";
  // The free space is inside the core's outside, and the Leonardo's board (68.6 mm) is longer than the core.
  EXPECT_LT(fit.cavityMm.x(), fit.outsideMm.x());
  EXPECT_GT(fit.cavityMm.minCoeff(), 0.0);
  EXPECT_FALSE(fitsIn(Vector3d(68.6, 53.3, 12.0), fit.outsideMm));
  EXPECT_FALSE(fit.allFit);
  EXPECT_TRUE(fitsIn(Vector3d(1, 2, 3), Vector3d(3, 2, 1)));
  EXPECT_FALSE(fitsIn(Vector3d(1, 2, 4), Vector3d(3, 2, 1)));
}

TEST(Sheet, ClearErrors) {
  const robot::Robot r = robot::loadRobot(test::robogenRobot("walkingStarfish"));
  const auto dir = test::scratchDir("sheet-errors");
  writeTextFile(dir / "taken", "a file");
  ExportOptions o;
  o.sheetDir = dir / "taken";
  o.measureFirmware = false;
  test::expectError([&] { exportRobot(r, o); }, {"taken", "not a directory", "--sheet"});
  const auto pieces = printedPieces(r.body);
  test::expectError(
      [&] { writeSheet(dir / "taken", r, assemblySheet(r, "r", pieces, {}, notMeasured()), pieces); },
      {"taken", "not a directory"});
  ArduinoOptions few;
  few.pins.servoPins = {9};
  test::expectError([&] { assemblySheet(r, "r", pieces, few, notMeasured()); }, {"gets no servo pin"});
}

TEST(Firmware, AvrSizeIsParsedAndBadOutputRefused) {
  const auto [flash, ram] = parseAvrSize(
      "   text\t   data\t    bss\t    dec\t    hex\tfilename\n  11022\t    380\t    218\t  11620\t   "
      "2d64\tr.elf\n");
  EXPECT_EQ(flash, 11022 + 380);
  EXPECT_EQ(ram, 380 + 218);
  test::expectError([] { parseAvrSize("avr-size: 'x.elf': No such file"); }, {"avr-size", "text data bss"});
  FirmwareSize s;
  s.measured = true;
  s.flashBytes = 14336;
  s.ramBytes = 640;
  EXPECT_EQ(s.describe(), "flash 14,336 of 28,672 bytes (50.0%), RAM 640 of 2,560 bytes (25.0%)");
  s.ramBytes = 3000;
  EXPECT_FALSE(s.fits());
  EXPECT_NE(s.describe().find("does not fit"), std::string::npos);
}

}  // namespace
}  // namespace recolab::exporter
