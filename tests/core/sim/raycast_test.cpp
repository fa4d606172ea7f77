// SPDX-License-Identifier: GPL-3.0-or-later
// The sensors' ray casts (raycast.hpp) against hand-computed distances: a box entered from outside, a ray
// that starts inside a box (0 for ReCoLab's nearest-hit test, where it leaves for ODE's, as RoboGen's IR
// sensor sees it), boxes behind, beside and beyond the range, and the floor.

#include "sim/raycast.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "support/fixtures.hpp"

namespace recolab::sim::detail {
namespace {

RayBox box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yawRad = 0.0) {
  RayBox b;
  b.center = centre;
  b.axes = Eigen::AngleAxisd(yawRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.halfExtents = half;
  return b;
}

const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();
const Eigen::Vector3d kAlongX = Eigen::Vector3d::UnitX();

TEST(RayCast, BothBoxTestsMeetABoxAheadWhereTheRayEntersIt) {
  const RayBox b = box({1.0, 0.0, 0.0}, {0.1, 0.2, 0.3});
  EXPECT_DOUBLE_EQ(rayBox(kOrigin, kAlongX, 2.0, b), 0.9);
  EXPECT_DOUBLE_EQ(rayBoxOde(kOrigin, kAlongX, 2.0, b), 0.9);
  // Turned by 45 degrees about z: the near edge is sqrt(2) * 0.1 before the centre.
  const RayBox turned = box({1.0, 0.0, 0.0}, {0.1, 0.1, 0.1}, std::numbers::pi / 4);
  EXPECT_NEAR(rayBox(kOrigin, kAlongX, 2.0, turned), 1.0 - std::sqrt(2.0) * 0.1, test::kExact);
  EXPECT_NEAR(rayBoxOde(kOrigin, kAlongX, 2.0, turned), 1.0 - std::sqrt(2.0) * 0.1, test::kExact);
}

TEST(RayCast, ARayStartingInsideABoxMeetsItAtOnceOrWhereItLeavesAsOdeDoes) {
  const RayBox around = box({0.02, 0.0, 0.0}, {0.05, 0.05, 0.05});
  EXPECT_EQ(rayBox(kOrigin, kAlongX, 1.0, around), 0.0);
  EXPECT_DOUBLE_EQ(rayBoxOde(kOrigin, kAlongX, 1.0, around), 0.07);  // the face at x = 0.02 + 0.05
  // Leaving beyond the range is no hit for ODE.
  EXPECT_EQ(rayBoxOde(kOrigin, kAlongX, 0.05, around), kNoHit);
}

TEST(RayCast, BoxesBehindBesideOrBeyondTheRangeAreNotMet) {
  const Eigen::Vector3d half{0.1, 0.1, 0.1};
  for (const RayBox& b :
       {box({-1.0, 0.0, 0.0}, half), box({1.0, 0.5, 0.0}, half), box({1.0, 0.0, 0.0}, half)}) {
    const double range = b.center.y() == 0.0 && b.center.x() > 0 ? 0.85 : 5.0;
    EXPECT_EQ(rayBox(kOrigin, kAlongX, range, b), kNoHit);
    EXPECT_EQ(rayBoxOde(kOrigin, kAlongX, range, b), kNoHit);
  }
}

TEST(RayCast, TheFloorIsMetFromAboveOnly) {
  const Eigen::Vector3d down = Eigen::Vector3d(0.6, 0.0, -0.8);
  EXPECT_DOUBLE_EQ(rayFloor({0.0, 0.0, 0.1}, down, 1.0), 0.125);
  EXPECT_EQ(rayFloor({0.0, 0.0, 0.1}, down, 0.1), kNoHit);
  EXPECT_EQ(rayFloor({0.0, 0.0, 0.1}, Eigen::Vector3d(0.6, 0.0, 0.8), 1.0), kNoHit);
}

}  // namespace
}  // namespace recolab::sim::detail
