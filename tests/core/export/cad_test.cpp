// SPDX-License-Identifier: GPL-3.0-or-later
// CAD export: every printed piece at its parameter extremes is one closed genus-0 solid of the hand-computed
// volume (own STL checks and admesh), and the assembly places parts without overlaps.

#include "recolab/export/cad.hpp"

#include <gtest/gtest.h>

#include "core/export/stl_check.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/export/export.hpp"
#include "recolab/robot/robot.hpp"
#include "support/fixtures.hpp"
#include "support/scenes.hpp"

namespace recolab::exporter {
namespace {

using body::Body;
using body::BodyNode;
using body::PartType;

// Hand-computed volumes (mm³) from SPEC §9 sizes. Slot plate 34 × 34 × 1.5, key recess 10 × 10 × 0.5.
constexpr double kPlate = 34.0 * 34.0 * 1.5;
constexpr double kRecess = 10.0 * 10.0 * 0.5;

BodyNode node(std::string id, PartType type, int slot, std::vector<double> params = {}, int orientation = 0) {
  BodyNode n;
  n.id = std::move(id);
  n.type = type;
  n.parentSlot = slot;
  n.params = std::move(params);
  n.orientation = orientation;
  return n;
}

// These tests pin ReCoLab's generated box pieces (the fallback where RoboGen has no design, and the whole
// export with robogenDesigns off); designs_test.cpp covers RoboGen's designs.
CadOptions boxes() {
  CadOptions o;
  o.robogenDesigns = false;
  return o;
}

// Writes the pieces of a lone part (hung off a core) and checks every file.
std::vector<PrintedPiece> checkPart(const BodyNode& part, const std::string& tag) {
  Body b;
  b.root.children.push_back(part);
  const auto pieces = printedPieces(b, boxes());
  const auto dir = test::scratchDir("export-cad-" + tag);
  const CadFiles files = writeCad(dir, b, "t", pieces, boxes());
  for (const auto& f : files.pieces) {
    test::expectClosedSolid(f);
    test::expectAdmeshClean(f);
  }
  test::expectClosedSolid(files.assemblyStl);
  test::expectAdmeshClean(files.assemblyStl);
  return pieces;
}

double stlVolume(const std::filesystem::path& file) {
  return test::topology(test::readBinaryStl(file)).volume;
}

TEST(PrintedPieces, FixedBrickIsOneBlockWithFourKeyRecesses) {
  const auto pieces = checkPart(node("B", PartType::FixedBrick, 0), "brick");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].fileName("t"), "t-B-fixed_brick.stl");
  EXPECT_NEAR(pieces[0].volume, 41.0 * 41.0 * 35.5 - 4 * kRecess, 1e-6);
}

TEST(PrintedPieces, ActiveHingeIsTwoPiecesWithoutTheServo) {
  const auto pieces = checkPart(node("H", PartType::ActiveHinge, 0), "active");
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].fileName("t"), "t-H-active_hinge-parent.stl");
  EXPECT_EQ(pieces[1].fileName("t"), "t-H-active_hinge-child.stl");
  EXPECT_NEAR(pieces[0].volume, kPlate + 20.5 * 36.0 * 13.0 - kRecess, 1e-6);  // slot plate + servo frame
  EXPECT_NEAR(pieces[1].volume, kPlate - kRecess, 1e-6);                       // slot plate on the horn
}

TEST(PrintedPieces, PassiveHingeIsTwoLeavesWithSlots) {
  const auto pieces = checkPart(node("Q", PartType::PassiveHinge, 0), "passive");
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& p : pieces) EXPECT_NEAR(p.volume, kPlate + 20.5 * 20.0 * 2.0 - kRecess, 1e-6);
}

TEST(PrintedPieces, SensorsAndCoreAreNotPrinted) {
  Body b;
  b.root.children.push_back(node("L", PartType::LightSensor, 0));
  b.root.children.push_back(node("I", PartType::IrSensor, 1));
  EXPECT_TRUE(printedPieces(b, boxes()).empty());
}

// Parametric joint (RoboGen's ParametricBrickModel, geometry.cpp): slot plate (x 0-1.5 mm), fixed bar 6 × 20
// × 10 (x 1.5-7.5), the cylinder boxed 10 × 20 × 10 centred at x = 7.5 (its half beyond the fixed bar adds
// 5 × 20 × 10), the bar (L + 5) × 20 × 10 from the cylinder centre (its first 5 mm inside the cylinder box:
// adds L × 20 × 10), end slot plate; two recesses. The cylinder box is square in x-z, so for tilts of 0 and
// ±90° the union is the same and grid-exact.
struct BarCase {
  double lengthParam, tiltParam, lengthMm, tiltDeg;
};

class ParametricJointPieces : public ::testing::TestWithParam<BarCase> {};

TEST_P(ParametricJointPieces, AreClosedWithTheEvolvedLengthAndTilt) {
  const BarCase c = GetParam();
  const std::string tag = "bar-" + std::to_string(static_cast<int>(c.lengthMm)) + "-" +
                          std::to_string(static_cast<int>(c.tiltDeg + 90));
  const auto pieces = checkPart(node("J", PartType::ParametricJoint, 0, {c.lengthParam, c.tiltParam}), tag);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].fileName("t"), "t-J-parametric_joint.stl");
  const double expected = 2 * kPlate + 6.0 * 20 * 10 + 5.0 * 20 * 10 + 20.0 * 10 * c.lengthMm - 2 * kRecess;
  if (c.tiltDeg == 0.0 || std::abs(c.tiltDeg) == 90.0) {
    EXPECT_NEAR(pieces[0].volume, expected, 1e-3);
  } else {
    // Staircased parent plate and clipped knuckle corner: within a few percent.
    EXPECT_NEAR(pieces[0].volume, expected, 0.04 * expected);
  }
  // The end of the bar (the far slot face) is where the tilt puts it: bounds of the piece, mm.
  Mesh m = pieces[0].mesh;  // in print orientation: back on the part frame
  m.transform(pieces[0].partFromPrint);
  const Bounds bb = bounds(m);
  const double reach = c.lengthMm + 5.0 + 1.5;  // cylinder centre to the outer face of the end plate
  const double cylinderX = 1.5 + 6.0;
  const double tilt = c.tiltDeg * std::numbers::pi / 180.0;
  // Positive tilt turns the bar down (-z).
  const double endZ = -std::sin(tilt) * reach;
  if (c.tiltDeg > 1) {
    EXPECT_NEAR(bb.min.z(), std::min(-17.0, endZ - 17.0 * std::abs(std::cos(tilt))), 1.0);
  }
  if (c.tiltDeg < -1) {
    EXPECT_NEAR(bb.max.z(), std::max(17.0, endZ + 17.0 * std::abs(std::cos(tilt))), 1.0);
  }
  if (c.tiltDeg == 0.0) {
    EXPECT_NEAR(bb.max.x(), cylinderX + reach, 1e-6);
  }
  // Nothing reaches behind the connection face within the slot footprint (that is inside the parent); a
  // fully tilted end plate may pass behind it further out. The 45° cut is staircased at the 0.5 mm pitch.
  const double slack = (c.tiltDeg == 0.0 || std::abs(c.tiltDeg) == 90.0) ? 1e-6 : 0.5;
  for (const auto& v : m.vertices) {
    if (std::abs(v.y()) < 17.0 - 1e-6 && std::abs(v.z()) < 17.0 - 1e-6) {
      ASSERT_GE(v.x(), -slack) << "vertex behind the connection face: " << v.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Extremes, ParametricJointPieces,
                         ::testing::Values(BarCase{0.0, 0.0, 20, -90}, BarCase{0.0, 0.5, 20, 0},
                                           BarCase{0.0, 1.0, 20, 90}, BarCase{1.0, 0.0, 100, -90},
                                           BarCase{1.0, 0.5, 100, 0}, BarCase{1.0, 1.0, 100, 90},
                                           BarCase{0.5, 0.75, 60, 45}));

// A body touching every part type, all at quarter-turn orientations so every solid is grid-exact.
Body mixedBody() {
  Body b;
  BodyNode hinge = node("H", PartType::ActiveHinge, 0, {}, 1);
  BodyNode brick = node("B", PartType::FixedBrick, 0);
  brick.children.push_back(node("L", PartType::LightSensor, 0));
  hinge.children.push_back(brick);
  BodyNode bar = node("J", PartType::ParametricJoint, 1, {0.25, 0.5});
  bar.children.push_back(node("I", PartType::IrSensor, 0, {}, 2));
  BodyNode passive = node("Q", PartType::PassiveHinge, 2);
  BodyNode down = node("K", PartType::ParametricJoint, 3, {0.0, 1.0});
  b.root.children = {hinge, bar, passive, down};
  return b;
}

TEST(Assembly, PartsDoNotOverlapAndFuseIntoOneClosedSolid) {
  const Body b = mixedBody();
  ASSERT_FALSE(body::findOverlap(body::assemble(b)).has_value()) << *body::findOverlap(body::assemble(b));
  const auto parts = placedPartMeshes(b);
  ASSERT_EQ(parts.size(), 8u);
  // Second method for "no overlap beyond slot contacts": the axis-aligned bounds of any two part solids
  // that are not parent and child (exact here: every part is at a quarter turn) intersect in zero volume.
  // A parent and its child overlap by design, the child's slot plate sitting in the parent's pocket as in
  // RoboGen: the volume identity below checks them...
  const body::Assembly assembly = body::assemble(b);
  auto related = [&](std::size_t i, std::size_t j) {
    return assembly.parts[i].parentIndex == static_cast<int>(j) ||
           assembly.parts[j].parentIndex == static_cast<int>(i);
  };
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = i + 1; j < parts.size(); ++j) {
      if (related(i, j)) continue;
      const Bounds a = bounds(parts[i].mesh), c = bounds(parts[j].mesh);
      const Eigen::Vector3d lo = a.min.cwiseMax(c.min), hi = a.max.cwiseMin(c.max);
      const double overlap = (hi - lo).cwiseMax(0.0).prod();
      // Bars are boxed as a union, so their bounds may pass around their neighbour; their solids are
      // checked by the volume identity below.
      if (parts[i].name == "J" || parts[j].name == "J" || parts[i].name == "K" || parts[j].name == "K")
        continue;
      EXPECT_LT(overlap, 1e-6) << parts[i].name << " and " << parts[j].name;
    }
  }
  // ...and the fused solid's volume is the sum of the parts' volumes (any interpenetration would be
  // counted once in the union but twice in the sum).
  double sum = 0.0;
  for (const auto& p : parts) sum += signedVolume(p.mesh);
  const Mesh fused = assembledMesh(b);
  EXPECT_NEAR(signedVolume(fused), sum, 1e-6 * sum);
  const MeshCheck c = checkMesh(fused);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.shells, 1);
  EXPECT_EQ(c.euler, 2);
}

TEST(Assembly, FilesAreClosedAndCleanForAdmesh) {
  const Body b = mixedBody();
  const auto dir = test::scratchDir("export-cad-assembly");
  const CadFiles files = writeCad(dir, b, "mixed", printedPieces(b, boxes()), boxes());
  // Printed: brick, bar J, bar K, active hinge (2 pieces), passive hinge (2 pieces).
  EXPECT_EQ(files.pieces.size(), 7u);
  for (const auto& f : files.pieces) {
    test::expectClosedSolid(f);
    test::expectAdmeshClean(f);
  }
  test::expectClosedSolid(files.assemblyStl);
  test::expectAdmeshClean(files.assemblyStl);
  EXPECT_TRUE(std::filesystem::exists(files.assemblyObj));
  // The fused STL spans the placed parts: core centred at the origin, 41 mm wide.
  const auto t = test::topology(test::readBinaryStl(files.assemblyStl));
  EXPECT_LE(t.min[2], -17.75 + 1e-4);
  EXPECT_GE(t.max[0], 20.5 + 51.0 - 1e-4);  // active hinge on the +x face reaches at least 51 mm out
  EXPECT_NEAR(stlVolume(files.assemblyStl), signedVolume(assembledMesh(b)), 1.0);
}

TEST(Assembly, RandomRobotsExportClosedSolids) {
  // Random orientations and tilts: the staircased lattice path for pieces and for the fused assembly.
  for (std::uint64_t seed : {3u, 4u}) {
    const robot::Robot r = test::randomRobot(seed, 5, 8);
    const auto dir = test::scratchDir("export-cad-random" + std::to_string(seed));
    const CadFiles files = writeCad(dir, r.body, "r", printedPieces(r.body, boxes()), boxes());
    for (const auto& f : files.pieces) {
      test::expectClosedSolid(f);
      test::expectAdmeshClean(f);
    }
    // Branches of a random tree may touch each other, closing a loop: genus is not checked for the fused
    // solid.
    test::expectClosedSolid(files.assemblyStl, false);
    test::expectAdmeshClean(files.assemblyStl);
  }
}

}  // namespace
}  // namespace recolab::exporter
