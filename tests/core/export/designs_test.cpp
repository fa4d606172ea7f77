// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's print designs in the CAD export: each written piece is admesh-clean and lies on the printer's
// bed; the assembled OBJ places every part's real mesh where the simulator has the part at t = 0 (within
// 1 mm, RoboGen's example robots and its rotational parts); each design's connection plate lies on the
// simulated slot face; the rotator's generated pieces lie on its simulated plates around the servo; the
// parametric bar's OpenSCAD halves reach the evolved end slot; without OpenSCAD the bar falls back to the
// generated piece with a warning naming the package, and without a warning or OpenSCAD when the options
// ask for ReCoLab's bar; design meshes read through a DesignMeshCache are read once per file, from any
// thread, and give the same pieces.

#include "recolab/export/designs.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "core/export/sim_poses.hpp"
#include "core/export/stl_check.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"
#include "recolab/export/cad.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/fixtures.hpp"
#include "support/sanitizer.hpp"

namespace recolab::exporter {
namespace {

using body::PartType;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kMm = 1.0;  // the issue's tolerance for part placement, mm

bool haveOpenScad() {
  return findExecutable("openscad").has_value();
}

// Objects of an OBJ file written by writeObj: name -> vertices (mm).
std::map<std::string, std::vector<Vector3d>> readObj(const std::filesystem::path& file) {
  std::map<std::string, std::vector<Vector3d>> out;
  std::vector<Vector3d> all;
  std::vector<std::pair<std::string, std::vector<int>>> faces;
  std::ifstream in(file);
  std::string line, current;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      double x, y, z;
      s >> x >> y >> z;
      all.emplace_back(x, y, z);
    } else if (tag == "o" || tag == "g") {
      s >> current;
    } else if (tag == "f") {
      std::string ref;
      while (s >> ref) {
        const int i = std::stoi(ref.substr(0, ref.find('/')));
        out[current].push_back(
            all.at(static_cast<std::size_t>(i > 0 ? i - 1 : static_cast<int>(all.size()) + i)));
      }
    }
  }
  return out;
}

Bounds boundsOf(const std::vector<Vector3d>& v) {
  Bounds b;
  b.min = b.max = v.front();
  for (const auto& p : v) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

class AssemblyPlacement : public ::testing::TestWithParam<const char*> {};

// RoboGen's example robots (tests/data/robogen/) and, for names "parts-*", the robots of its rotational
// parts (tests/data/robogen-parts/: rotators, wheels, whegs).
std::filesystem::path exampleRobot(const std::string& name) {
  if (name.starts_with("parts-"))
    return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen-parts" / name / "robot.json";
  return test::robogenRobot(name);
}

// For every part: the OBJ object, mapped back through the simulator's pose of the part (relative to the
// core, at t = 0), has the bounds of the part's pieces placed by their own partFromPrint: the assembly puts
// each design where the simulated part is.
TEST_P(AssemblyPlacement, EveryPartsMeshSitsOnItsSimulatedPose) {
  const robot::Robot r = robot::loadRobot(exampleRobot(GetParam()));
  const auto pieces = printedPieces(r.body);
  const auto dir = test::scratchDir(std::string("export-designs-") + GetParam());
  const CadFiles files = writeCad(dir, r.body, "r", pieces);
  for (const auto& f : files.pieces) {
    test::expectClosedSolid(f, false);
    test::expectAdmeshClean(f);
    // Print orientation: on the bed (z = 0), centred on the z axis.
    const auto t = test::topology(test::readBinaryStl(f));
    EXPECT_NEAR(t.min[2], 0.0, 1e-4) << f;
    EXPECT_NEAR(t.min[0] + t.max[0], 0.0, 1e-3) << f;
    EXPECT_NEAR(t.min[1] + t.max[1], 0.0, 1e-3) << f;
  }
  // RoboGen's passive wheel has a 9 mm hole where the simulated axle is 5 mm: it turns loose on the axle,
  // a shell of its own in OpenSCAD's union of the printed pieces.
  int looseWheels = 0;
  for (const body::BodyNode* n : body::preorder(r.body)) looseWheels += n->type == PartType::PassiveWheel;
  test::expectAdmeshClean(files.assemblyStl, files.assemblyFromPieces ? 1 + looseWheels : 1);
  const auto objects = readObj(files.assemblyObj);

  const std::vector<Isometry3d> simPoses = test::simulatedPartPoses(r);
  const body::Assembly assembly = body::assemble(r.body);
  int designs = 0;
  for (const auto& part : assembly.parts) {
    const Isometry3d& simPose = simPoses.at(static_cast<std::size_t>(part.index));  // part frame, robot frame
    // Joints are at zero at t = 0: the pose agrees with the assembly's (the simulator builds as RoboGen).
    Isometry3d assembled = part.pose;
    assembled.translation() *= 1000.0;
    EXPECT_LT((simPose.translation() - assembled.translation()).norm(), kMm) << part.node->id;
    Mesh expected;
    for (const auto& p : pieces) {
      if (p.partId != part.node->id) continue;
      Mesh m = p.mesh;
      m.transform(p.partFromPrint);
      expected.append(m);
      designs += p.source != PieceSource::Generated;
    }
    if (expected.triangles.empty()) continue;  // not printed: its simulated solid
    ASSERT_TRUE(objects.count(part.node->id)) << part.node->id;
    std::vector<Vector3d> back;
    for (const auto& v : objects.at(part.node->id)) back.push_back(simPose.inverse() * v);
    const Bounds got = boundsOf(back), want = bounds(expected);
    EXPECT_LT((got.min - want.min).cwiseAbs().maxCoeff(), kMm) << part.node->id;
    EXPECT_LT((got.max - want.max).cwiseAbs().maxCoeff(), kMm) << part.node->id;
    // ...and the design covers the simulated part: bounds of the simulated boxes within a few mm (RoboGen's
    // printed parts have chamfers, screw bosses and a servo horn the boxes do not).
    Bounds sim;
    bool first = true;
    for (const auto& l : part.geometry.links) {
      for (const auto& b : l.boxes) {
        if (test::isServoBox(b)) continue;  // the bought servo
        const Vector3d e = 1000.0 * b.axes.cwiseAbs() * b.halfExtents;
        const Vector3d c = 1000.0 * b.center;
        sim.min = first ? Vector3d(c - e) : Vector3d(sim.min.cwiseMin(c - e));
        sim.max = first ? Vector3d(c + e) : Vector3d(sim.max.cwiseMax(c + e));
        first = false;
      }
    }
    EXPECT_LT((want.min - sim.min).cwiseAbs().maxCoeff(), 6.5)
        << part.node->id << " min " << want.min.transpose() << " vs " << sim.min.transpose();
    EXPECT_LT((want.max - sim.max).cwiseAbs().maxCoeff(), 6.5)
        << part.node->id << " max " << want.max.transpose() << " vs " << sim.max.transpose();
  }
  EXPECT_GT(designs, 0);
}

// Under ASan two of the four robots (the starfish's hinges and bricks, the snake's sensors); the plain build
// runs all four, the bars and the hexapod included.
INSTANTIATE_TEST_SUITE_P(
    RobogenExamples, AssemblyPlacement,
    ::testing::ValuesIn(test::kUnderAsan ? std::vector<const char*>{"walkingStarfish", "gait-sensor-snake"}
                                         : std::vector<const char*>{"walkingStarfish", "gait-param-legs",
                                                                    "gait-sensor-snake", "gait-hexapod"}));
// The rotational parts: an active wheel and a rotator (parts-mixed), two rotators each turning a hinge with a
// brick (parts-rotators: a child on the turning plate), active and passive wheels (parts-car), whegs and
// passive wheels (parts-whegs); under ASan the mixed robot only.
INSTANTIATE_TEST_SUITE_P(RobogenRotationalParts, AssemblyPlacement,
                         ::testing::ValuesIn(test::kUnderAsan
                                                 ? std::vector<const char*>{"parts-mixed"}
                                                 : std::vector<const char*>{"parts-mixed", "parts-rotators",
                                                                            "parts-car", "parts-whegs"}));

// Each design's connection plate: its outer face on the simulated slot face (x = 0 on the parent side, the
// child slot on the other), the plate's 34 mm centred on the slot within RoboGen's own offsets.
// Wheels and wheg: RoboGen's turning piece on link 1, a generated parent-side plate on link 0 (RoboGen's
// holder and frame models are not admesh-clean). Every piece is printed as its print orientation says: the
// parent-side face (−x) down for link 0, the child-side face (+x) down for link 1, the outer face (−x) down
// for a wheel or wheg.
TEST(Designs, ConnectionPlatesLieOnTheSlotFaces) {
  for (PartType type :
       {PartType::ActiveHinge, PartType::PassiveHinge, PartType::LightSensor, PartType::IrSensor,
        PartType::PassiveWheel, PartType::ActiveWheel, PartType::ActiveWheg}) {
    body::BodyNode n;
    n.id = "P";
    n.type = type;
    const auto pieces = printedPieces(n);
    const body::PartGeometry g = body::partGeometry(type, {});
    ASSERT_FALSE(pieces.empty());
    if (body::isWheel(type)) {
      ASSERT_EQ(pieces.size(), 2u) << body::partSpec(type).name;
      EXPECT_EQ(pieces[0].link, 1);
      EXPECT_EQ(pieces[0].piece, "child");
      EXPECT_EQ(pieces[1].link, 0);
      EXPECT_EQ(pieces[1].piece, "parent");
    }
    for (const auto& p : pieces) {
      const bool wheel = body::isWheel(type) && p.link == 1;
      EXPECT_EQ(p.source,
                body::isWheel(type) && p.link == 0 ? PieceSource::Generated : PieceSource::RobogenDesign)
          << p.design;
      const Vector3d up = p.partFromPrint.linear().col(2);  // the print frame's +z (away from the bed)
      EXPECT_LT((up - Vector3d(p.link == 0 || wheel ? 1 : -1, 0, 0)).norm(), 1e-9)
          << p.design << " " << p.piece;
      if (p.piece == "partB") continue;  // the IR sensor's cover has no plate
      if (wheel) continue;               // no slot: WheelsAndWhegSitOnTheirSimulatedCylinders
      Mesh m = p.mesh;
      m.transform(p.partFromPrint);
      const Bounds b = bounds(m);
      if (p.link == 0) {
        EXPECT_NEAR(b.min.x(), 0.0, 0.4) << p.design;
      } else {
        EXPECT_NEAR(b.max.x(), 1000.0 * g.childSlots.at(0).translation().x(), 0.4) << p.design;
      }
      EXPECT_NEAR(b.min.z(), -17.0, 0.5) << p.design;
      EXPECT_NEAR(b.max.z(), 17.0, 0.5) << p.design;
    }
  }
}

// The wheels' and the wheg's designs, scaled by the evolved radius as RoboGen's render models scale them: the
// wheel's disc on the simulated 3 mm disc and of its radius, the active ones' hubs reaching the servo's end
// (the wheg's 0.5 mm short: RoboGen's placement), the wheg's spokes as long as the simulated ones.
TEST(Designs, WheelsAndWhegSitOnTheirSimulatedCylinders) {
  const double servoEnd = 1000.0 * (body::dims::kSlotThickness + body::dims::kRotServoLength);  // 38.3
  for (PartType type : {PartType::PassiveWheel, PartType::ActiveWheel, PartType::ActiveWheg}) {
    for (const double param : {0.0, 0.5, 1.0}) {
      body::BodyNode n;
      n.id = "W";
      n.type = type;
      n.params = {param};
      const auto pieces = printedPieces(n);
      ASSERT_EQ(pieces.size(), 2u);
      const PrintedPiece& p = pieces[0];
      ASSERT_EQ(p.link, 1);
      Mesh m = p.mesh;
      m.transform(p.partFromPrint);
      const Bounds b = bounds(m);
      const double r = 1000.0 * body::wheelRadius(n.params);
      const body::PartGeometry g = body::partGeometry(type, n.params);
      const body::Box& disc = g.links.at(1).boxes.at(0);  // the wheel, or the wheg's hub
      const double centre = 1000.0 * disc.center.x();
      const std::string what = std::string(body::partSpec(type).name) + " r " + std::to_string(r);
      if (type == PartType::ActiveWheg) {
        // Spokes 4 mm thick on the simulated 4 mm (RoboGen's model: 0.5 mm further out); one spoke down (−z)
        // to hub + r = 1.3 r, the mesh's 1.308 r.
        EXPECT_NEAR(b.min.x(), centre - 2.0 + 0.5, 1e-3) << what;
        EXPECT_NEAR(b.max.x(), servoEnd - 0.5, 1e-3) << what;
        EXPECT_NEAR(b.min.z(), -1.3 * r, 0.01 * r) << what;
        EXPECT_NEAR(b.max.y(), -b.min.y(), 1e-3) << what;
      } else {
        EXPECT_NEAR(b.min.x(), centre - 1.5, 1e-3) << what;
        EXPECT_NEAR(b.max.x(), type == PartType::ActiveWheel ? servoEnd : centre + 1.5, 1e-3) << what;
        for (int k : {1, 2}) {
          EXPECT_NEAR(b.max[k], r, 0.01) << what;
          EXPECT_NEAR(b.min[k], -r, 0.01) << what;
        }
      }
      // Printed with its outer face (the part's −x) on the bed.
      EXPECT_NEAR((p.partFromPrint * Vector3d(0, 0, 0)).x(), b.min.x(), 1e-6) << what;
      const auto dir = test::scratchDir("export-designs-wheels");
      writeStl(dir / p.fileName("t"), p.mesh, "t");
      test::expectClosedSolid(dir / p.fileName("t"), false);
      test::expectAdmeshClean(dir / p.fileName("t"));
    }
  }
}

// The rotator's generated pieces on its simulated boxes: the parent piece from the parent face (x = 0) over
// the simulated slot plate, its sleeve leaving room for the active hinge's servo box across (27.5 x 16.25 mm,
// no vertex inside it) up to 28.5 mm; the turning plate exactly the simulated one (29.3..38.3 mm, 34 x 34),
// its outer face on the child slot; each admesh-clean, parent face down and child face down; the volumes
// those of the boxes minus the pockets, holes and recesses (exact: every box is on the meshing grid).
TEST(Designs, RotatorPiecesSitOnItsSimulatedBoxes) {
  body::BodyNode n;
  n.id = "R";
  n.type = PartType::Rotator;
  const auto pieces = printedPieces(n);
  ASSERT_EQ(pieces.size(), 2u);
  const body::PartGeometry g = body::partGeometry(n.type, {});
  const auto dir = test::scratchDir("export-designs-rotator");
  for (const auto& p : pieces) {
    EXPECT_EQ(p.source, PieceSource::Generated);
    EXPECT_EQ(p.link, p.piece == "parent" ? 0 : 1) << p.piece;
    const Vector3d up = p.partFromPrint.linear().col(2);
    EXPECT_LT((up - Vector3d(p.link == 0 ? 1 : -1, 0, 0)).norm(), 1e-9) << p.piece;
    writeStl(dir / p.fileName("t"), p.mesh, "t");
    test::expectClosedSolid(dir / p.fileName("t"), false);
    test::expectAdmeshClean(dir / p.fileName("t"));
    const auto t = test::topology(test::readBinaryStl(dir / p.fileName("t")));
    EXPECT_NEAR(t.min[2], 0.0, 1e-4) << p.piece;
    EXPECT_NEAR(t.min[0] + t.max[0], 0.0, 1e-3) << p.piece;
    EXPECT_NEAR(t.min[1] + t.max[1], 0.0, 1e-3) << p.piece;
  }
  auto placed = [](const PrintedPiece& p) {
    Mesh m = p.mesh;
    m.transform(p.partFromPrint);
    return m;
  };
  const Mesh parent = placed(pieces[0]), child = placed(pieces[1]);
  const Bounds a = bounds(parent), b = bounds(child);
  constexpr double kExact = 1e-6;
  EXPECT_NEAR(a.min.x(), 0.0, kExact);
  EXPECT_NEAR(a.max.x(), 28.5, kExact);
  for (int k : {1, 2}) {
    EXPECT_NEAR(a.min[k], -17.0, kExact);
    EXPECT_NEAR(a.max[k], 17.0, kExact);
    EXPECT_NEAR(b.min[k], -17.0, kExact);
    EXPECT_NEAR(b.max[k], 17.0, kExact);
  }
  const body::Box& turning = g.links.at(1).boxes.at(0);
  EXPECT_NEAR(b.min.x(), 1000.0 * (turning.center.x() - turning.halfExtents.x()), kExact);  // 29.3
  EXPECT_NEAR(b.max.x(), 1000.0 * g.childSlots.at(0).translation().x(), kExact);            // 38.3
  EXPECT_GT(b.min.x() - a.max.x(), 0.5);  // the turning plate clears the sleeve
  // The hinge's servo box, standing on the plate with its shaft along +x, is free of the parent piece.
  const Vector3d servo = 1000.0 * Vector3d(body::dims::kServoLength, body::dims::kServoHeight, 0) / 2;
  int inside = 0;
  for (const Vector3d& v : parent.vertices) {
    inside += v.x() > 1.5 + kExact && v.x() < 28.5 - kExact && std::abs(v.y()) < servo.x() - kExact &&
              std::abs(v.z()) < servo.y() - kExact;
  }
  EXPECT_EQ(inside, 0);
  // Volumes, mm³: plate 1.5 x 34 x 34 minus the 10 x 10 x 0.5 key recess; sleeve 27 mm of a 31.9 x 20.65
  // ring round a 27.9 x 16.65 pocket, minus the 8 x 2 x 5 cable slot. Turning plate 9 x 34 x 34 minus the
  // horn's arms (two 24 x 6 x 2 bars, 6 x 6 x 2 shared), the hub's 8 x 8 x 4.2 less its 60 mm² under the
  // arms (2 mm), the 3 x 3 screw hole past the hub (4.8 mm), two pilot holes past the arms (1.5 x 1.5 x 3)
  // and the child's key recess (10 x 10 x 0.5 less the hole's 3 x 3 x 0.5).
  const double plate = 1.5 * 34 * 34 - 50.0;
  const double sleeve = 27.0 * (31.9 * 20.65 - 27.9 * 16.65) - 80.0;
  EXPECT_NEAR(pieces[0].volume, plate + sleeve, 1e-3);
  const double arms = 2 * 24 * 6 * 2 - 6 * 6 * 2;
  const double hub = 8 * 8 * 4.2 - 60 * 2;
  const double turningPlate = 9.0 * 34 * 34 - arms - hub - 3 * 3 * 4.8 - 2 * 1.5 * 1.5 * 3 - (50.0 - 4.5);
  EXPECT_NEAR(pieces[1].volume, turningPlate, 1e-3);
  // The fused assembly's shell count: the sleeve stops short of the turning plate, but the servo stands on
  // the slot plate and reaches into the turning plate, so OpenSCAD's union of the two pieces and the
  // simulated servo is one shell.
  if (!haveOpenScad()) return;
  std::vector<Mesh> meshes{parent, child};
  for (const auto& box : g.links.at(0).boxes) {
    if (!isServo(box)) continue;
    Solid servoSolid;
    servoSolid.add.push_back({1000.0 * box.center, box.axes, 1000.0 * box.halfExtents});
    meshes.push_back(meshSolid(servoSolid));
  }
  ASSERT_EQ(meshes.size(), 3u);
  writeStl(dir / "fused.stl", scadUnion(*findExecutable("openscad"), meshes), "fused");
  test::expectClosedSolid(dir / "fused.stl", false);
  test::expectAdmeshClean(dir / "fused.stl", 1);
}

TEST(Designs, ParametricBarIsRobogensTwoHalvesFromOpenScad) {
  if (!haveOpenScad()) GTEST_SKIP() << "openscad not installed";
  for (const auto& [params, lengthMm, tiltDeg] : {std::tuple{std::vector<double>{0.0, 0.5}, 20.0, 0.0},
                                                  std::tuple{std::vector<double>{1.0, 1.0}, 100.0, 90.0},
                                                  std::tuple{std::vector<double>{0.5, 0.25}, 60.0, -45.0}}) {
    body::BodyNode n;
    n.id = "J";
    n.type = PartType::ParametricJoint;
    n.params = params;
    const auto pieces = printedPieces(n);
    ASSERT_EQ(pieces.size(), 2u);
    EXPECT_EQ(pieces[0].fileName("t"), "t-J-parametric_joint-parent.stl");
    EXPECT_EQ(pieces[1].fileName("t"), "t-J-parametric_joint-child.stl");
    const auto dir = test::scratchDir("export-designs-bar");
    for (const auto& p : pieces) {
      EXPECT_EQ(p.source, PieceSource::OpenScad);
      writeStl(dir / p.fileName("t"), p.mesh, "t");
      test::expectClosedSolid(dir / p.fileName("t"), false);  // screw and wire holes: not genus 0
      test::expectAdmeshClean(dir / p.fileName("t"));
    }
    // Part B's plate at the parent face; part A's plate outer face on the evolved child slot.
    const body::PartGeometry g = body::partGeometry(PartType::ParametricJoint, params);
    Mesh b = pieces[0].mesh;
    b.transform(pieces[0].partFromPrint);
    EXPECT_NEAR(bounds(b).min.x(), 0.0, 1e-3);
    Mesh a = pieces[1].mesh;
    a.transform(pieces[1].partFromPrint);
    Isometry3d slot = g.childSlots[0];
    slot.translation() *= 1000.0;
    Mesh inSlot = a;
    inSlot.transform(slot.inverse());
    EXPECT_NEAR(bounds(inSlot).max.x(), 0.0, 1e-3) << lengthMm << " mm, " << tiltDeg << " deg";
    EXPECT_NEAR(bounds(inSlot).min.x(), -(lengthMm + 1.5),
                1e-3);  // the shaft reaches 5 mm short of the pivot
  }
}

TEST(Designs, WithoutOpenScadTheBarIsTheGeneratedPieceWithAWarning) {
  body::BodyNode n;
  n.id = "J";
  n.type = PartType::ParametricJoint;
  n.params = {0.5, 0.5};
  CadOptions o;
  o.openscad = "/nonexistent/openscad";
  const auto pieces = printedPieces(n, o);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].source, PieceSource::Generated);
  EXPECT_NE(pieces[0].warning.find("'openscad'"), std::string::npos) << pieces[0].warning;
  body::Body b;
  b.root.children.push_back(n);
  b.root.children.back().parentSlot = 0;
  const CadFiles files = writeCad(test::scratchDir("export-designs-noscad"), b, "t", printedPieces(b, o), o);
  EXPECT_FALSE(files.warnings.empty());
  EXPECT_FALSE(files.assemblyFromPieces);
  test::expectAdmeshClean(files.assemblyStl);
}

TEST(Designs, GeneratedBarsNeverRunOpenScad) {
  body::BodyNode n;
  n.id = "J";
  n.type = PartType::ParametricJoint;
  n.params = {0.5, 0.5};
  CadOptions o;
  o.openScadBars = false;
  o.openscad = "/nonexistent/openscad";  // not looked for
  const auto pieces = printedPieces(n, o);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].source, PieceSource::Generated);
  EXPECT_EQ(pieces[0].warning, "");
  // The same piece the exporter falls back to without OpenSCAD.
  CadOptions fallback;
  fallback.openscad = "/nonexistent/openscad";
  const auto expected = printedPieces(n, fallback);
  ASSERT_EQ(expected.size(), 1u);
  EXPECT_TRUE(pieces[0].mesh == expected[0].mesh);
  // Other parts are RoboGen's designs either way.
  body::BodyNode h;
  h.id = "H";
  h.type = PartType::ActiveHinge;
  for (const auto& p : printedPieces(h, o)) EXPECT_EQ(p.source, PieceSource::RobogenDesign);
}

TEST(Designs, CacheReadsEachDesignFileOnceWithTheSamePieces) {
  const robot::Robot r = robot::loadRobot(test::robogenRobot("gait-hexapod"));
  CadOptions plain;
  plain.openScadBars = false;
  const auto expected = printedPieces(r.body, plain);
  std::set<std::string> files;
  for (const auto& p : expected)
    if (p.source == PieceSource::RobogenDesign) files.insert(p.design);
  ASSERT_GT(files.size(), 1u);
  ASSERT_GT(expected.size(), files.size());  // some files serve several parts

  DesignMeshCache cache;
  CadOptions cached = plain;
  cached.designCache = &cache;
  // Four threads at once, twice each: every file is read once, whoever asks first.
  std::vector<std::vector<PrintedPiece>> got(4);
  {
    std::vector<std::jthread> threads;
    for (auto& g : got)
      threads.emplace_back([&g, &r, &cached] {
        g = printedPieces(r.body, cached);
        g = printedPieces(r.body, cached);
      });
  }
  EXPECT_EQ(cache.reads(), static_cast<int>(files.size()));
  EXPECT_EQ(cache.size(), static_cast<int>(files.size()));
  for (const auto& g : got) {
    ASSERT_EQ(g.size(), expected.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g[i].design, expected[i].design);
      EXPECT_TRUE(g[i].mesh == expected[i].mesh) << i;
      EXPECT_TRUE(g[i].partFromPrint.isApprox(expected[i].partFromPrint, 0.0));
    }
  }
  // preloadDesigns reads only the files not held yet.
  preloadDesigns(cache);
  EXPECT_GE(cache.size(), static_cast<int>(files.size()));
  EXPECT_EQ(cache.reads(), cache.size());
}

TEST(Designs, CacheKeepsNoUnreadableFile) {
  const auto dir = test::scratchDir("export-designs-cache");
  const auto file = dir / "broken.stl";
  std::ofstream(file) << "not a mesh\n";
  DesignMeshCache cache;
  for (int k = 0; k < 2; ++k) {
    try {
      cache.mesh(file);
      ADD_FAILURE() << "read " << file;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(cache.reads(), 2);  // tried again
  EXPECT_EQ(cache.size(), 0);
}

}  // namespace
}  // namespace recolab::exporter
