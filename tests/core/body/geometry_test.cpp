// SPDX-License-Identifier: GPL-3.0-or-later
// Geometry: hand-computed slot positions and masses (RoboGen's layouts, from parts.hpp dims and the layout
// notes at the top of core/src/body/geometry.cpp), overlap of bricks that land on each other, SAT cases
// checked against a second method (point sampling).

#include "recolab/body/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "recolab/common/rng.hpp"
#include "support/fixtures.hpp"

namespace recolab::body {
namespace {

using Eigen::Vector3d;
using test::kTight;

BodyNode node(std::string id, PartType type, int slot, std::vector<BodyNode> children = {},
              int orientation = 0, std::vector<double> params = {}) {
  BodyNode n;
  n.id = std::move(id);
  n.type = type;
  n.parentSlot = slot;
  n.orientation = orientation;
  n.params =
      params.empty() ? std::vector<double>(static_cast<std::size_t>(partSpec(type).paramCount), 0.5) : params;
  n.children = std::move(children);
  return n;
}

Body withChildren(std::vector<BodyNode> children) {
  Body b;
  b.root.children = std::move(children);
  return b;
}

void expectNear(const Vector3d& a, const Vector3d& b) {
  EXPECT_NEAR(a.x(), b.x(), kTight);
  EXPECT_NEAR(a.y(), b.y(), kTight);
  EXPECT_NEAR(a.z(), b.z(), kTight);
}

TEST(Geometry, LoneCoreHasCatalogueMassAndExtent) {
  Assembly a = assemble(Body{});
  ASSERT_EQ(a.parts.size(), 1u);
  EXPECT_NEAR(a.mass(), 0.0445, kTight);
  EXPECT_NEAR(a.minZ(), -0.0355 / 2, kTight);
  EXPECT_NEAR(a.footprintRadius(), std::sqrt(2.0) * 0.0205, kTight);
}

TEST(Geometry, BrickOnCoreSlotsSitsOnTheFace) {
  Body b = withChildren({node("B0", PartType::FixedBrick, 0), node("B1", PartType::FixedBrick, 1),
                         node("B2", PartType::FixedBrick, 2), node("B3", PartType::FixedBrick, 3)});
  Assembly a = assemble(b);
  ASSERT_EQ(a.parts.size(), 5u);
  // Slots 0..3 point +x, +y, -x, -y. The core's slot point is 20.5 - 1.5 = 19 mm out; a brick on a brick
  // or core sits another 2 x 1.5 mm gap out (its part frame at 22 mm), its centre 19 mm further (41 mm:
  // the two 41 mm bricks face to face).
  const Vector3d dirs[] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  for (int i = 0; i < 4; ++i) {
    const PlacedPart& p = a.parts[static_cast<std::size_t>(i + 1)];
    expectNear(p.pose.translation(), 0.022 * dirs[i]);
    expectNear(p.pose.linear() * Vector3d::UnitX(), dirs[i]);
    expectNear(p.pose.linear() * Vector3d::UnitZ(), Vector3d::UnitZ());  // bricks stay level
    expectNear(placedBox(p, p.geometry.links[0].boxes[0]).center, 0.041 * dirs[i]);
    EXPECT_EQ(p.parentIndex, 0);
  }
  EXPECT_NEAR(a.mass(), 0.0445 + 4 * 0.0102, kTight);
  EXPECT_FALSE(findOverlap(a).has_value());
}

TEST(Geometry, BrickChainAndSideSlots) {
  // Core slot 0 -> brick -> its slot 0 (+x) brick, and its slot 1 (+y) brick.
  Body b = withChildren({node("B0", PartType::FixedBrick, 0,
                              {node("B1", PartType::FixedBrick, 0), node("B2", PartType::FixedBrick, 1)})});
  Assembly a = assemble(b);
  ASSERT_EQ(a.parts.size(), 4u);
  // B0's centre at 41 mm; its slot points 19 mm from that, each child 3 mm further out.
  expectNear(a.parts[2].pose.translation(), {0.041 + 0.019 + 0.003, 0, 0});
  expectNear(a.parts[3].pose.translation(), {0.041, 0.019 + 0.003, 0});
  expectNear(placedBox(a.parts[2], a.parts[2].geometry.links[0].boxes[0]).center, {0.082, 0, 0});
  expectNear(placedBox(a.parts[3], a.parts[3].geometry.links[0].boxes[0]).center, {0.041, 0.041, 0});
  // Slot 1 turns the child's +x to world +y; the planar rule keeps the brick level.
  expectNear(a.parts[3].pose.linear() * Vector3d::UnitX(), Vector3d::UnitY());
  expectNear(a.parts[3].pose.linear() * Vector3d::UnitZ(), Vector3d::UnitZ());
}

TEST(Geometry, ActiveHingeChildSlotAndJoint) {
  Body b = withChildren({node("H", PartType::ActiveHinge, 0, {node("B", PartType::FixedBrick, 0)})});
  Assembly a = assemble(b);
  const PartGeometry& g = a.parts[1].geometry;
  ASSERT_TRUE(g.hasJoint);
  ASSERT_EQ(g.links.size(), 2u);
  // Plate 1.5, then the hinge axis 14 mm into the frame: 15.5 mm. The servo reaches 21.5 mm past the axis
  // (37 mm), then the far plate 1.5 mm: child slot at 38.5 mm.
  expectNear(g.jointPivot, {0.0155, 0, 0});
  expectNear(g.jointAxis, Vector3d::UnitY());
  expectNear(g.childSlots[0].translation(), {0.0385, 0, 0});
  EXPECT_EQ(g.childSlotLink[0], 1);
  // Box centres: plate 0.75, frame 1.5 + 10.25 = 11.75 (0.5 mm sideways), servo 37 - 13.75 = 23.25,
  // plate 37.75 mm.
  expectNear(g.links[0].boxes[0].center, {0.00075, 0, 0});
  expectNear(g.links[0].boxes[1].center, {0.01175, 0.0005, 0});
  expectNear(g.links[1].boxes[0].center, {0.02325, 0.0005, 0});
  expectNear(g.links[1].boxes[1].center, {0.03775, 0, 0});
  // The hinge on the core's 19 mm slot point; a brick on a hinge has no gap.
  expectNear(a.parts[1].pose.translation(), {0.019, 0, 0});
  expectNear(a.parts[2].pose.translation(), {0.019 + 0.0385, 0, 0});
  EXPECT_EQ(a.parts[2].parentLink, 1);
  EXPECT_NEAR(g.links[0].mass() + g.links[1].mass(), 0.002 * 2 + 0.001 + 0.013, kTight);
  EXPECT_NEAR(partSpec(PartType::ActiveHinge).mass, 0.018, kTight);
}

TEST(Geometry, OrientationTurnsTheHingeAxis) {
  Body b = withChildren({node("H", PartType::ActiveHinge, 0, {}, 1)});
  Assembly a = assemble(b);
  // Orientation k turns the child k quarter turns about the axis pointing into the parent (-x on slot 0):
  // the hinge axis +y goes to -z.
  expectNear(a.parts[1].pose.linear() * a.parts[1].geometry.jointAxis, -Vector3d::UnitZ());
  // On slot 2 (-x) the same orientation takes it to +z (RoboGen's walking starfish, Hip1: axis +z).
  Body c = withChildren({node("H", PartType::ActiveHinge, 2, {}, 1)});
  Assembly ac = assemble(c);
  expectNear(ac.parts[1].pose.linear() * ac.parts[1].geometry.jointAxis, Vector3d::UnitZ());
}

TEST(Geometry, PassiveHingeChildSlot) {
  const PartGeometry g = partGeometry(PartType::PassiveHinge, {});
  // Plate 1.5; the hinge axis 18.5 mm into the first leaf (x = 20 mm); the second leaf, mirrored, ends
  // 18.5 mm past the axis; plate 1.5: 1.5 + 2 x 18.5 + 1.5 = 40 mm.
  expectNear(g.childSlots[0].translation(), {0.040, 0, 0});
  expectNear(g.jointPivot, {0.020, 0, 0});
  expectNear(g.jointAxis, Vector3d::UnitZ());
  EXPECT_NEAR(g.links[0].mass() + g.links[1].mass(), 0.006, kTight);
}

TEST(Geometry, ParametricBarLengthAndTilt) {
  const std::vector<double> p0{0.0, 0.5};  // 2 cm, straight
  BarParams bp = barParams(p0);
  EXPECT_NEAR(bp.length, 0.02, kTight);
  EXPECT_NEAR(bp.tiltRad, 0.0, kTight);
  PartGeometry g = partGeometry(PartType::ParametricJoint, p0);
  // Plate 1.5 + fixed bar 6 + bar (20 + 5 mm cylinder radius) + plate 1.5 = 34 mm.
  expectNear(g.childSlots[0].translation(), {0.0015 + 0.006 + 0.02 + 0.005 + 0.0015, 0, 0});
  const std::vector<double> p1{1.0, 1.0};  // 10 cm, +90 deg: points down
  bp = barParams(p1);
  EXPECT_NEAR(bp.length, 0.10, kTight);
  EXPECT_NEAR(bp.tiltRad, std::numbers::pi / 2, kTight);
  g = partGeometry(PartType::ParametricJoint, p1);
  // The bar turns about the cylinder's centre (1.5 + 6 = 7.5 mm), then (100 + 5) mm bar + 1.5 mm plate down.
  expectNear(g.childSlots[0].translation(), {0.0075, 0, -(0.10 + 0.005 + 0.0015)});
  expectNear(g.childSlots[0].linear() * Vector3d::UnitX(), -Vector3d::UnitZ());
  double m = 0;
  for (const auto& box : g.links[0].boxes) m += box.mass;
  // Two 1 g plates, 1.37 g/cm of fixed bar (6 mm), cylinder (one radius, 5 mm) and bar (105 mm).
  EXPECT_NEAR(m, 0.002 + 0.137 * (0.006 + 0.005 + 0.105), kTight);
}

TEST(Geometry, TwoBricksOnTopOfEachOtherOverlap) {
  // A ring: core -> B0 (+x) -> B1 (its +y) -> B2 (its +y, i.e. world -x): B2 lands where a brick on the
  // core's slot 1 already is. All four bricks weld into the core's rigid body, but RoboGen's verifier only
  // excuses parent and child, so X and B2 (and B3 and the core) intersect.
  Body ring =
      withChildren({node("B0", PartType::FixedBrick, 0,
                         {node("B1", PartType::FixedBrick, 1, {node("B2", PartType::FixedBrick, 1)})})});
  Assembly a = assemble(ring);
  expectNear(placedBox(a.parts[3], a.parts[3].geometry.links[0].boxes[0]).center, {0, 0.041, 0});
  EXPECT_FALSE(findOverlap(a).has_value());
  ring.root.children.push_back(node("X", PartType::FixedBrick, 1));
  auto r = findOverlap(assemble(ring));
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("'B2'"), std::string::npos) << *r;
  EXPECT_NE(r->find("'X'"), std::string::npos) << *r;
  // Closing the ring one more step lands a brick on the core itself.
  Body closed = withChildren(
      {node("B0", PartType::FixedBrick, 0,
            {node("B1", PartType::FixedBrick, 1,
                  {node("B2", PartType::FixedBrick, 1, {node("B3", PartType::FixedBrick, 1)})})})});
  r = findOverlap(assemble(closed));
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("'Core'"), std::string::npos) << *r;
  EXPECT_NE(r->find("'B3'"), std::string::npos) << *r;
  BodyConstraints c;
  EXPECT_TRUE(checkBody(closed, c).has_value());
  c.checkOverlap = false;
  EXPECT_FALSE(checkBody(closed, c).has_value());
}

TEST(Geometry, BarTiltedIntoNeighbourIsCaught) {
  // A 10 cm bar on core slot 0 (+x): the planar rule turns a parametric joint on the core a quarter turn
  // (whatever its own orientation), so its tilt axis +y becomes world -z and +90 deg swings the bar from +x
  // to world -y, along x = 19 + 7.5 = 26.5 mm (x in [21.5, 31.5] mm, y in [-105, 0] mm). B1 (core slot 3
  // (-y) -> B0 -> B0's slot 1, its +y = world +x) has its centre at (41, -41) mm and occupies x in
  // [20.5, 61.5], y in [-61.5, -20.5] mm, so the bar passes through it. B1 is welded to the core like the
  // bar, but RoboGen's verifier does not excuse that.
  Body b = withChildren({node("P", PartType::ParametricJoint, 0, {}, 1, {1.0, 1.0}),
                         node("B0", PartType::FixedBrick, 3, {node("B1", PartType::FixedBrick, 1)})});
  Assembly a = assemble(b);
  EXPECT_FALSE(findOverlap(assemble(withChildren({b.root.children[1]}))).has_value());
  auto r = findOverlap(a);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("'P'"), std::string::npos) << *r;
  EXPECT_NE(r->find("'B1'"), std::string::npos) << *r;
  expectNear(placedBox(a.parts[3], a.parts[3].geometry.links[0].boxes[0]).center, {0.041, -0.041, 0});
  // Straight, or tilted the other way (toward +y), it misses.
  b.root.children[0].params = {1.0, 0.5};
  EXPECT_FALSE(findOverlap(assemble(b)).has_value());
  b.root.children[0].params = {1.0, 0.0};
  EXPECT_FALSE(findOverlap(assemble(b)).has_value());
}

OrientedBox unitBox(const Vector3d& c, const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  return {c, axes, Vector3d(1, 1, 1)};
}

TEST(Geometry, SatHandCases) {
  EXPECT_TRUE(overlaps(unitBox({0, 0, 0}), unitBox({1.9, 0, 0})));
  EXPECT_FALSE(overlaps(unitBox({0, 0, 0}), unitBox({2.1, 0, 0})));
  // Exactly touching faces do not count.
  EXPECT_FALSE(overlaps(unitBox({0, 0, 0}), unitBox({2.0, 0.5, 0.3})));
  // A box turned 45 deg about z reaches sqrt(2) along x.
  const Eigen::Matrix3d r45 = Eigen::AngleAxisd(std::numbers::pi / 4, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(overlaps(unitBox({0, 0, 0}), unitBox({2.3, 0, 0}, r45)));   // 2.3 - 1.414 < 1
  EXPECT_FALSE(overlaps(unitBox({0, 0, 0}), unitBox({2.5, 0, 0}, r45)));  // 2.5 - 1.414 > 1
  // Edge against edge: A turned 45 deg about z shows an edge along z at x = sqrt(2); B turned 45 deg about
  // y shows an edge along y toward -x. No face normal separates them (hand-checked projections give
  // 2 + delta/sqrt(2) < 2.707); only the cross axis z x y = x does, at centre distance 2 sqrt(2) + delta.
  const Eigen::Matrix3d ry45 = Eigen::AngleAxisd(std::numbers::pi / 4, Vector3d::UnitY()).toRotationMatrix();
  const double reach = 2 * std::sqrt(2.0);
  EXPECT_FALSE(overlaps(unitBox({0, 0, 0}, r45), unitBox({reach + 0.05, 0, 0}, ry45), 0.0));
  EXPECT_TRUE(overlaps(unitBox({0, 0, 0}, r45), unitBox({reach - 0.05, 0, 0}, ry45), 0.0));
  EXPECT_TRUE(overlaps(unitBox({reach - 0.05, 0, 0}, ry45), unitBox({0, 0, 0}, r45), 0.0));
}

// Second method: sample points of B; any point strictly inside A proves an overlap, and SAT must agree.
// Conversely SAT "separated" must mean no sampled point of B lies inside A.
bool pointInside(const OrientedBox& b, const Vector3d& p, double shrink) {
  const Vector3d local = b.axes.transpose() * (p - b.center);
  return (local.cwiseAbs().array() < (b.halfExtents.array() - shrink)).all();
}

TEST(Geometry, SatAgreesWithPointSampling) {
  Rng rng(42);
  int overlapsSeen = 0, separatedSeen = 0;
  for (int trial = 0; trial < 400; ++trial) {
    auto randomRot = [&] {
      return (Eigen::AngleAxisd(rng.uniform(0, 6.3), Vector3d::UnitZ()) *
              Eigen::AngleAxisd(rng.uniform(0, 6.3), Vector3d::UnitY()) *
              Eigen::AngleAxisd(rng.uniform(0, 6.3), Vector3d::UnitX()))
          .toRotationMatrix();
    };
    OrientedBox a{Vector3d::Zero(), randomRot(),
                  Vector3d(rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(0.2, 1))};
    OrientedBox b{Vector3d(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)), randomRot(),
                  Vector3d(rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(0.2, 1))};
    const bool sat = overlaps(a, b, 0.0);
    bool sampled = false;
    constexpr int kN = 9;
    for (int i = 0; i < kN && !sampled; ++i)
      for (int j = 0; j < kN && !sampled; ++j)
        for (int k = 0; k < kN && !sampled; ++k) {
          const Vector3d s{2.0 * i / (kN - 1) - 1, 2.0 * j / (kN - 1) - 1, 2.0 * k / (kN - 1) - 1};
          sampled = pointInside(a, b.center + b.axes * s.cwiseProduct(b.halfExtents), 1e-9);
        }
    if (sampled) {
      EXPECT_TRUE(sat) << "trial " << trial;
    }
    if (!sat) {
      EXPECT_FALSE(sampled) << "trial " << trial;
    }
    (sat ? overlapsSeen : separatedSeen)++;
  }
  // The random cases exercise both outcomes.
  EXPECT_GT(overlapsSeen, 50);
  EXPECT_GT(separatedSeen, 50);
}

TEST(Geometry, SensorsLookOutward) {
  Body b = withChildren({node("L", PartType::LightSensor, 3), node("I", PartType::IrSensor, 0, {}, 2)});
  Assembly a = assemble(b);
  const PlacedPart& light = a.parts[2];  // slot order: I (slot 0), then L (slot 3)
  EXPECT_EQ(light.node->id, "L");
  const Eigen::Isometry3d sf = light.pose * light.geometry.sensorFrame;
  expectNear(sf.linear() * Vector3d::UnitX(), -Vector3d::UnitY());
  // The core's slot point 19 mm out, the sensor reads 0.75 + 6 mm beyond it.
  expectNear(sf.translation(), {0, -(0.019 + 0.00075 + 0.006), 0});
  EXPECT_FALSE(findOverlap(a).has_value());
}

}  // namespace
}  // namespace recolab::body
