// SPDX-License-Identifier: GPL-3.0-or-later
// The welded-body model: bodies per hinge, masses from the parts table, inertia as a second method checks.

#include "sim/robot_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "recolab/body/geometry.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/body/robogen_build.hpp"
#include "recolab/common/error.hpp"
#include "recolab/robot/robot.hpp"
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
  const RobotModel m = buildRobotModel(b, PoseSource::Assembly);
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
  EXPECT_NEAR(buildRobotModel(body::Body{}, PoseSource::Assembly).minZ, -body::dims::kBrickHeight / 2,
              test::kExact);
}

TEST(RobotModel, LoneCoreHasTheInertiaOfABox) {
  const RobotModel m = buildRobotModel(body::Body{}, PoseSource::Assembly);
  ASSERT_EQ(m.bodies.size(), 1u);
  const double a = body::dims::kBrickSize, h = body::dims::kBrickHeight, mass = body::dims::kCoreMass;
  // Principal moments of a solid box (any order): m/12 (a² + h²) twice, m/12 · 2a² once.
  Eigen::Vector3d got = m.bodies[0].inertia;
  std::sort(got.data(), got.data() + 3);
  EXPECT_NEAR(got[0], mass / 12 * (a * a + h * h), test::kExact);
  EXPECT_NEAR(got[1], mass / 12 * (a * a + h * h), test::kExact);
  EXPECT_NEAR(got[2], mass / 12 * (2 * a * a), test::kExact);
  EXPECT_TRUE(m.bodies[0].pose.translation().isZero(1e-12));
}

TEST(RobotModel, HingeFramesCoincideAtAssembly) {
  const body::Body b =
      bodyWith({part("H", PartType::ActiveHinge, 0, 2, {part("F", PartType::FixedBrick, 0)})});
  const RobotModel m = buildRobotModel(b, PoseSource::Assembly);
  ASSERT_EQ(m.joints.size(), 1u);
  const ModelJoint& j = m.joints[0];
  const Eigen::Isometry3d a = m.bodies[static_cast<std::size_t>(j.bodyA)].pose * j.frameA;
  const Eigen::Isometry3d c = m.bodies[static_cast<std::size_t>(j.bodyB)].pose * j.frameB;
  EXPECT_TRUE(a.isApprox(c, 1e-12));
  // RoboGen's layout: the hinge hangs from the core's slot point (1.5 mm inside the +x face); the pivot is
  // the slot plate plus 14 mm into the frame. Orientation 2 keeps the axis horizontal (±y).
  const double pivotX =
      body::dims::kBrickSlotDepth + body::dims::kSlotThickness + body::dims::kFrameRotationOffset;
  EXPECT_NEAR(a.translation().x(), pivotX, test::kExact);
  EXPECT_NEAR(std::abs(a.linear().col(2).y()), 1.0, test::kExact);
}

TEST(RobotModel, UnbuildableBodiesThrow) {
  body::Body bad = bodyWith({part("X", PartType::FixedBrick, 7)});
  EXPECT_THROW(buildRobotModel(bad, PoseSource::Assembly), Error);
}

// PoseSource::RobogenFloat: every box where RoboGen's float build has its geom (robot_model.cpp's mapping),
// every hinge on RoboGen's anchor and axis, in a frame translated so that the core is at the origin.
TEST(RobotModel, RobogenFloatBuildPutsEveryBoxAndHingeWhereRobogensBuildHasThem) {
  const auto file =
      std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen" / "gait-quad-hip0" / "robot.json";
  const robot::Robot robot = robot::loadRobot(file);
  ASSERT_FALSE(robot.body.robogenPartOrder.empty());
  const RobotModel dbl = buildRobotModel(robot.body, PoseSource::Assembly);
  const RobotModel flt = buildRobotModel(robot.body, PoseSource::RobogenFloat);
  EXPECT_FALSE(dbl.robogenFloat);
  ASSERT_TRUE(flt.robogenFloat);
  ASSERT_EQ(flt.bodies.size(), dbl.bodies.size());
  ASSERT_EQ(flt.joints.size(), dbl.joints.size());
  EXPECT_EQ(flt.mass, dbl.mass);

  const body::RobogenBuild build = body::robogenBuildPoses(robot.body, robot.body.robogenPartOrder);
  const auto& core = build.geoms.front();  // the core part comes first in this file
  ASSERT_EQ(core.partId, robot.body.root.id);
  const Eigen::Vector3d origin(core.pose.position[0], core.pose.position[1], core.pose.position[2]);
  // the robot frame: every box centre is some geom centre of the same part
  const auto assembly = body::assemble(robot.body);
  double worstToGeom = 0.0, worstToDouble = 0.0;
  std::size_t boxes = 0;
  for (std::size_t b = 0; b < flt.bodies.size(); ++b) {
    ASSERT_EQ(flt.bodies[b].boxes.size(), dbl.bodies[b].boxes.size());
    for (std::size_t k = 0; k < flt.bodies[b].boxes.size(); ++k, ++boxes) {
      const ModelBox& fb = flt.bodies[b].boxes[k];
      const Eigen::Vector3d c = flt.bodies[b].pose * fb.pose.translation();
      const Eigen::Vector3d d = dbl.bodies[b].pose * dbl.bodies[b].boxes[k].pose.translation();
      worstToDouble = std::max(worstToDouble, (c - d).norm());
      const std::string& id = assembly.parts[static_cast<std::size_t>(fb.part)].node->id;
      double best = 1.0;
      for (const auto& g : build.geoms) {
        if (g.partId != id) continue;
        const Eigen::Vector3d gc(g.pose.position[0], g.pose.position[1], g.pose.position[2]);
        best = std::min(best, (gc - origin - c).norm());
      }
      worstToGeom = std::max(worstToGeom, best);
    }
  }
  EXPECT_EQ(boxes, build.geoms.size());
  EXPECT_LT(worstToGeom, 1e-15);   // RoboGen's centres, up to the double shift and the body-frame round trip
  EXPECT_GT(worstToDouble, 1e-6);  // ... which are not the double build's (the hip hinges' servo sides)
  EXPECT_LT(worstToDouble, 3e-4);  // but within RoboGen's distortion (docs/fidelity.md)
  // hinges: the frames still coincide at t = 0, on RoboGen's anchor
  for (const ModelJoint& j : flt.joints) {
    const Eigen::Isometry3d a = flt.bodies[static_cast<std::size_t>(j.bodyA)].pose * j.frameA;
    const Eigen::Isometry3d c = flt.bodies[static_cast<std::size_t>(j.bodyB)].pose * j.frameB;
    EXPECT_TRUE(a.isApprox(c, 1e-12)) << j.partId;
    const auto h = std::find_if(build.hinges.begin(), build.hinges.end(),
                                [&](const body::RobogenHinge& x) { return x.partId == j.partId; });
    ASSERT_NE(h, build.hinges.end());
    const Eigen::Vector3d anchor = Eigen::Vector3d(h->anchor1[0], h->anchor1[1], h->anchor1[2]) - origin;
    EXPECT_LT((a.translation() - anchor).norm(), 1e-15) << j.partId;
    const Eigen::Vector3d axis(h->axis1[0], h->axis1[1], h->axis1[2]);
    EXPECT_LT(a.linear().col(2).cross(axis.normalized()).norm(), 1e-15) << j.partId;
  }
  // the core is the model's origin in both, and the lowest point within RoboGen's distortion
  EXPECT_TRUE((flt.bodies[0].pose * flt.core.inBody).translation().isZero(1e-15));
  EXPECT_NEAR(flt.minZ, dbl.minZ, 3e-4);

  // a part order that no longer lists the body's parts (an edited body) falls back to the pre-order
  robot::Robot edited = robot;
  edited.body.robogenPartOrder.pop_back();
  EXPECT_TRUE(buildRobotModel(edited.body, PoseSource::RobogenFloat).robogenFloat);
}

TEST(RobotModel, RobogenFloatBuildLeavesTheBodiesItDoesNotEmulateToTheDoubleBuild) {
  const body::Body wheel = bodyWith({part("W", PartType::ActiveWheel, 0, 0, {}, {0.5})});
  const RobotModel flt = buildRobotModel(wheel, PoseSource::RobogenFloat);
  const RobotModel dbl = buildRobotModel(wheel, PoseSource::Assembly);
  EXPECT_FALSE(flt.robogenFloat);
  ASSERT_EQ(flt.bodies.size(), dbl.bodies.size());
  for (std::size_t b = 0; b < flt.bodies.size(); ++b)
    EXPECT_TRUE(flt.bodies[b].pose.isApprox(dbl.bodies[b].pose, 0.0));
}

}  // namespace
}  // namespace recolab::sim::detail
