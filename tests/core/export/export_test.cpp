// SPDX-License-Identifier: GPL-3.0-or-later
// exportRobot and the bill of materials: hand-counted parts, masses from the SPEC §9 table, volumes from
// the hand-computed piece volumes, and the files written for each requested output.

#include "recolab/export/export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/export/stl_check.hpp"
#include "support/fixtures.hpp"

namespace recolab::exporter {
namespace {

using body::BodyNode;
using body::PartType;

// A part hanging from its parent's `slot`; a parametric bar gets 20 mm and no tilt.
BodyNode partNode(std::string id, PartType type, int slot) {
  BodyNode n;
  n.id = std::move(id);
  n.type = type;
  n.parentSlot = slot;
  if (type == PartType::ParametricJoint) n.params = {0.0, 0.5};  // 20 mm, no tilt
  return n;
}

// Core + active hinge + fixed brick (with a light sensor) + 20 mm bar (with an IR sensor).
robot::Robot smallRobot() {
  robot::Robot r;
  r.name = "small bot";
  BodyNode hinge = partNode("H", PartType::ActiveHinge, 0);
  BodyNode brick = partNode("B", PartType::FixedBrick, 1);
  brick.children.push_back(partNode("L", PartType::LightSensor, 0));
  BodyNode bar = partNode("J", PartType::ParametricJoint, 2);
  bar.children.push_back(partNode("I", PartType::IrSensor, 0));
  r.body.root.children = {hinge, brick, bar};
  Rng rng(5);
  r.brain = brain::randomBrain(brain::BrainKind::Recurrent, r.body, rng, brain::BrainMutationConfig{});
  return r;
}

std::vector<std::vector<std::string>> readCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted) {
        row.push_back(cell);
        cell.clear();
      } else
        cell += c;
    }
    row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST(SafeName, KeepsFileNameCharactersOnly) {
  EXPECT_EQ(safeName("small bot"), "small_bot");
  EXPECT_EQ(safeName("a/b..c"), "a_b__c");
  EXPECT_EQ(safeName("7up"), "robot_7up");
  EXPECT_EQ(safeName(""), "robot");
  EXPECT_EQ(safeName("ok-Name_1"), "ok-Name_1");
}

TEST(BillOfMaterials, CountsMassesAndPrintVolume) {
  const robot::Robot r = smallRobot();
  CadOptions boxes;  // ReCoLab's generated pieces, whose volumes are hand-computed below
  boxes.robogenDesigns = false;
  const auto pieces = printedPieces(r.body, boxes);
  const BillOfMaterials bom = billOfMaterials(r, "small", pieces);
  EXPECT_EQ(bom.parts, 6);
  EXPECT_EQ(bom.servos, 1);
  EXPECT_EQ(bom.sensors, 2);
  EXPECT_EQ(bom.printedPieces, 4);  // hinge (2), brick, bar
  // RoboGen's masses (parts.hpp dims), g: core 44.5, brick 10.2, active hinge 2 + 2 + 1 + 13, bar: two
  // 1 g slot plates and 1.37 g per cm of the 0.6 cm fixed bar, the cylinder (weighed as one 0.5 cm radius)
  // and the 2 cm bar lengthened by the 0.5 cm radius; light 2, IR 2.
  const double bar = 2.0 + 1.37 * (0.6 + 0.5 + 2.0 + 0.5);
  EXPECT_NEAR(bom.totalMassG, 44.5 + 10.2 + 18.0 + bar + 2.0 + 2.0, test::kTight);
  // Hand-computed piece volumes (mm³): recess 50, slot plate 1734.
  const double hinge = (1734 + 20.5 * 36 * 13 - 50) + (1734 - 50);
  const double brick = 41 * 41 * 35.5 - 4 * 50;
  // Bar: two plates, the 6 x 20 x 10 fixed bar, the cylinder box's 5 x 20 x 10 beyond it, the 2 cm bar
  // 20 x 10 in section beyond the cylinder box (cad_test.cpp, ParametricJointPieces).
  const double barV = 2 * 1734 + 1200 + 1000 + 200 * 20 - 2 * 50;
  EXPECT_NEAR(bom.printVolumeCm3, (hinge + brick + barV) / 1000.0, 1e-6);
  EXPECT_NEAR(bom.filamentG, bom.printVolumeCm3 * kPlaDensity, test::kTight);
}

// Position servos and continuous-rotation servos are two items to buy: a hand-built body of two active
// hinges, a rotator, an active wheel and a wheg (each a velocity-driven motor).
TEST(BillOfMaterials, CountsPositionAndContinuousRotationServosApart) {
  robot::Robot r = smallRobot();
  BodyNode rotator = partNode("R", PartType::Rotator, 3);
  rotator.children.push_back(partNode("H2", PartType::ActiveHinge, 0));
  r.body.root.children.push_back(rotator);
  r.body.root.children[1].children.push_back(partNode("W", PartType::ActiveWheel, 1));
  r.body.root.children[1].children.push_back(partNode("G", PartType::ActiveWheg, 2));
  const BillOfMaterials bom = billOfMaterials(r, "motors", printedPieces(r.body, CadOptions{}));
  EXPECT_EQ(bom.servos, 5);
  int position = -1, rotation = -1;
  for (const auto& l : bom.lines) {
    if (l.category != "servo") continue;
    if (l.item.starts_with("continuous-rotation"))
      rotation = l.quantity;
    else
      position = l.quantity;
  }
  EXPECT_EQ(position, 2);  // H, H2
  EXPECT_EQ(rotation, 3);  // R, W, G
  // A robot without rotational motors has one servo line.
  const BillOfMaterials small = billOfMaterials(smallRobot(), "small", {});
  EXPECT_EQ(std::count_if(small.lines.begin(), small.lines.end(),
                          [](const BomLine& l) { return l.category == "servo"; }),
            1);
}

TEST(ExportRobot, NothingRequestedIsAnError) {
  EXPECT_THROW(exportRobot(smallRobot(), ExportOptions{}), Error);
}

TEST(ExportRobot, WritesEveryRequestedOutput) {
  const auto dir = test::scratchDir("export-all");
  ExportOptions o;
  o.stlDir = dir / "stl";
  o.arduinoDir = dir / "sketch";
  o.bomFile = dir / "bom.csv";
  const ExportResult res = exportRobot(smallRobot(), o);
  EXPECT_EQ(res.name, "small_bot");
  // RoboGen's designs (the core too); the bar's files depend on OpenSCAD (designs_test.cpp).
  for (const char* f : {"small_bot-Core-core.stl", "small_bot-H-active_hinge-parent.stl",
                        "small_bot-H-active_hinge-child.stl", "small_bot-B-fixed_brick.stl",
                        "small_bot-assembly.stl", "small_bot-assembly.obj"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "stl" / f)) << f;
  }
  for (const auto& e : std::filesystem::directory_iterator(dir / "stl")) {
    if (e.path().extension() == ".stl") {
      test::expectClosedSolid(e.path(), false);  // RoboGen's parts have screw holes
      test::expectAdmeshClean(e.path());
    }
  }
  for (const char* f : {"small_bot.ino", "recolab_robot.h", "recolab_net.h", "Makefile"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "sketch" / f)) << f;
  }
  const auto rows = readCsv(dir / "bom.csv");
  ASSERT_GT(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], "category");
  int servos = -1;
  double total = -1;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 6u) << "every CSV row has six fields";
    if (row[0] == "servo") servos = std::stoi(row[2]);
    if (row[0] == "total" && row[1] == "parts") total = std::stod(row[3]);
  }
  EXPECT_EQ(servos, 1);
  EXPECT_NEAR(total, res.bom.totalMassG, 1e-3);
  const std::string md = readTextFile(dir / "bom.md");
  EXPECT_NE(md.find("# Bill of materials: small_bot"), std::string::npos);
  EXPECT_NE(md.find("| active_hinge | 1 |"), std::string::npos);
}

TEST(ExportRobot, TooManySensorsFailsNamingThePart) {
  robot::Robot r = smallRobot();
  // Three more sensors on the last free core slot chain: 5 in total, one more than RoboGen's 4 analog pins.
  BodyNode brick = partNode("B2", PartType::FixedBrick, 3);
  brick.children.push_back(partNode("L2", PartType::LightSensor, 0));
  brick.children.push_back(partNode("L3", PartType::LightSensor, 1));
  brick.children.push_back(partNode("L4", PartType::LightSensor, 2));
  r.body.root.children.push_back(brick);
  Rng rng(6);
  r.brain = brain::randomBrain(brain::BrainKind::Recurrent, r.body, rng, brain::BrainMutationConfig{});
  ExportOptions o;
  o.arduinoDir = test::scratchDir("export-too-many");
  try {
    exportRobot(r, o);
    FAIL() << "a robot with 5 sensors was exported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'L4'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace recolab::exporter
