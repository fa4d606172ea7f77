// SPDX-License-Identifier: GPL-3.0-or-later
// The welded-body model: bodies per hinge, masses from the parts table, inertia as a second method checks.

#include "sim/robot_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "recolab/body/geometry.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "sim_helpers.hpp"
#include "support/fixtures.hpp"

namespace recolab::sim::detail {
namespace {

using body::PartType;
using namespace recolab::test;

TEST(RobotModel, OneBodyPerHingeSideAndMassFromThePartsTable) {
  const body::Body b = bodyWith(
      {part("H1", PartType::ActiveHinge, 0, 0, {part("F1", PartType::FixedBrick, 0)}),
       part("P", PartType::PassiveHinge, 1, 1, {part("IR", PartType::IrSensor, 0)}),
       part("Bar", PartType::ParametricJoint, 2, 0, {}, {0.3, 0.7}), part("L", PartType::LightSensor, 3)});
  const RobotModel m = buildRobotModel(b);
  EXPECT_EQ(m.bodies.size(), 3u);  // core side, H1's far side, P's far side
  EXPECT_EQ(m.joints.size(), 2u);
  ASSERT_EQ(m.motorJoints.size(), 1u);
  EXPECT_TRUE(m.joints[static_cast<std::size_t>(m.motorJoints[0])].active);
  EXPECT_EQ(m.sensors.size(), 2u);
  EXPECT_EQ(m.sensors[0].partId, "IR");  // pre-order: slot 1 before slot 3
  EXPECT_EQ(m.sensors[1].partId, "L");
  // Every part's total mass is in the table, except the parametric bar's, which depends on its length (taken
  // from its part geometry).
  const std::vector<double> barParams{0.3, 0.7};
  double expected = 0.0;
  for (const auto& link : body::partGeometry(PartType::ParametricJoint, barParams).links)
    expected += link.mass();
  for (PartType t : {PartType::Core, PartType::ActiveHinge, PartType::FixedBrick, PartType::PassiveHinge,
                     PartType::IrSensor, PartType::LightSensor})
    expected += body::partSpec(t).mass;
  EXPECT_NEAR(m.mass, expected, test::kTight);
  double sum = 0.0;
  for (const auto& mb : m.bodies) sum += mb.mass;
  EXPECT_NEAR(sum, m.mass, test::kExact);
  // A lone core is centred on the floor: its lowest point is half its height below its centre.
  EXPECT_NEAR(buildRobotModel(body::Body{}).minZ, -body::dims::kBrickHeight / 2, 1e-12);
}

TEST(RobotModel, LoneCoreHasTheInertiaOfABox) {
  const RobotModel m = buildRobotModel(body::Body{});
  ASSERT_EQ(m.bodies.size(), 1u);
  const double a = body::dims::kBrickSize, h = body::dims::kBrickHeight, mass = body::dims::kCoreMass;
  // Principal moments of a solid box (any order): m/12 (a² + h²) twice, m/12 · 2a² once.
  Eigen::Vector3d got = m.bodies[0].inertia;
  std::sort(got.data(), got.data() + 3);
  EXPECT_NEAR(got[0], mass / 12 * (a * a + h * h), 1e-12);
  EXPECT_NEAR(got[1], mass / 12 * (a * a + h * h), 1e-12);
  EXPECT_NEAR(got[2], mass / 12 * (2 * a * a), 1e-12);
  EXPECT_TRUE(m.bodies[0].pose.translation().isZero(1e-12));
}

TEST(RobotModel, HingeFramesCoincideAtAssembly) {
  const body::Body b =
      bodyWith({part("H", PartType::ActiveHinge, 0, 2, {part("F", PartType::FixedBrick, 0)})});
  const RobotModel m = buildRobotModel(b);
  ASSERT_EQ(m.joints.size(), 1u);
  const ModelJoint& j = m.joints[0];
  const Eigen::Isometry3d a = m.bodies[static_cast<std::size_t>(j.bodyA)].pose * j.frameA;
  const Eigen::Isometry3d c = m.bodies[static_cast<std::size_t>(j.bodyB)].pose * j.frameB;
  EXPECT_TRUE(a.isApprox(c, 1e-12));
  // RoboGen's layout: the hinge hangs from the core's slot point (1.5 mm inside the +x face); the pivot is
  // the slot plate plus 14 mm into the frame. Orientation 2 keeps the axis horizontal (±y).
  const double pivotX =
      body::dims::kBrickSlotDepth + body::dims::kSlotThickness + body::dims::kFrameRotationOffset;
  EXPECT_NEAR(a.translation().x(), pivotX, 1e-12);
  EXPECT_NEAR(std::abs(a.linear().col(2).y()), 1.0, 1e-12);
}

TEST(RobotModel, UnbuildableBodiesThrow) {
  body::Body bad = bodyWith({part("X", PartType::FixedBrick, 7)});
  EXPECT_THROW(buildRobotModel(bad), Error);
}

}  // namespace
}  // namespace recolab::sim::detail
