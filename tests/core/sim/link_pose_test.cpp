// SPDX-License-Identifier: GPL-3.0-or-later
// Pose interpolation for smooth replay between recorded control steps, checked against hand-computed poses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "recolab/sim/simulation.hpp"
#include "support/fixtures.hpp"

namespace recolab::sim {
namespace {

// A pose at (x, y, z) turned by `yaw` about +z.
LinkPose yawPose(float x, float y, float z, double yaw) {
  return {x, y, z, static_cast<float>(std::cos(yaw / 2)), 0.0f, 0.0f, static_cast<float>(std::sin(yaw / 2))};
}

double yawOf(const LinkPose& p) {
  return 2.0 * std::atan2(p.qz, p.qw);
}

TEST(LinkPose, InterpolationEndsAtBothPoses) {
  const LinkPose a = yawPose(0.1f, -0.2f, 0.03f, 0.3), b = yawPose(0.5f, 0.4f, 0.05f, 1.2);
  const LinkPose at0 = interpolate(a, b, 0.0), at1 = interpolate(a, b, 1.0);
  EXPECT_FLOAT_EQ(at0.px, a.px);
  EXPECT_FLOAT_EQ(at0.py, a.py);
  EXPECT_NEAR(yawOf(at0), 0.3, test::kFloatRounding);
  EXPECT_FLOAT_EQ(at1.px, b.px);
  EXPECT_FLOAT_EQ(at1.pz, b.pz);
  EXPECT_NEAR(yawOf(at1), 1.2, test::kFloatRounding);
}

TEST(LinkPose, HalfwayIsTheMidpointAndHalfTheTurn) {
  // From yaw 0 to yaw 90°: halfway the link is turned 45° (a linear blend of the quaternions, unnormalised,
  // would also give 45° here, but not a unit quaternion; slerp gives both).
  const LinkPose mid = interpolate(yawPose(0, 0, 0, 0.0), yawPose(1, 2, 0.5f, std::numbers::pi / 2), 0.5);
  EXPECT_FLOAT_EQ(mid.px, 0.5f);
  EXPECT_FLOAT_EQ(mid.py, 1.0f);
  EXPECT_FLOAT_EQ(mid.pz, 0.25f);
  EXPECT_NEAR(yawOf(mid), std::numbers::pi / 4, test::kFloatRounding);
  EXPECT_NEAR(mid.qw * mid.qw + mid.qx * mid.qx + mid.qy * mid.qy + mid.qz * mid.qz, 1.0,
              test::kFloatRounding);
  // A quarter of the way: 22.5°, i.e. uniform angular speed.
  EXPECT_NEAR(yawOf(interpolate(yawPose(0, 0, 0, 0.0), yawPose(0, 0, 0, std::numbers::pi / 2), 0.25)),
              std::numbers::pi / 8, test::kFloatRounding);
}

TEST(LinkPose, TakesTheShorterArcWhenTheQuaternionSignFlips) {
  // yaw 170° and yaw −170° are 20° apart; the recorder may store either sign of a quaternion.
  const double deg = std::numbers::pi / 180;
  LinkPose b = yawPose(0, 0, 0, -170 * deg);
  b.qw = -b.qw;
  b.qz = -b.qz;  // the same rotation, other sign
  const LinkPose mid = interpolate(yawPose(0, 0, 0, 170 * deg), b, 0.5);
  // Halfway along the short arc is 180°, not 0°.
  EXPECT_NEAR(std::abs(std::remainder(yawOf(mid), 2 * std::numbers::pi)), std::numbers::pi, 1e-5);
}

TEST(LinkPose, AlphaOutsideTheUnitIntervalIsClamped) {
  const LinkPose a = yawPose(0, 0, 0, 0.0), b = yawPose(1, 0, 0, 0.5);
  EXPECT_FLOAT_EQ(interpolate(a, b, -0.5).px, 0.0f);
  EXPECT_FLOAT_EQ(interpolate(a, b, 2.0).px, 1.0f);
}

}  // namespace
}  // namespace recolab::sim
