// SPDX-License-Identifier: GPL-3.0-or-later
// ReCoLab's rigid-body engine (RobotEngine) against hand-computed contact geometry and resting heights, and
// against the Bullet reference engine: the same robots must move alike in both.

#include "sim/robot_engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/scenes.hpp"

namespace recolab::sim::detail {
namespace {

constexpr double kPi = std::numbers::pi;

// A body of one box (half extents h, 1 kg) with its centre of mass at the box centre.
ModelBody boxBody(const Eigen::Vector3d& h, const Eigen::Vector3d& at) {
  ModelBody b;
  b.label = "box";
  ModelBox box;
  box.halfExtents = h;
  b.boxes.push_back(box);
  b.mass = 1.0;
  const Eigen::Vector3d e = 2 * h;
  b.inertia = Eigen::Vector3d(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                              e.x() * e.x() + e.y() * e.y()) /
              12.0;
  b.pose.translation() = at;
  return b;
}

btTransform pose(const Eigen::Vector3d& at, const Eigen::AngleAxisd& rotation) {
  const Eigen::Quaterniond q(rotation);
  return btTransform(
      btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()),
                   static_cast<btScalar>(q.w())),
      btVector3(static_cast<btScalar>(at.x()), static_cast<btScalar>(at.y()), static_cast<btScalar>(at.z())));
}

const Eigen::Vector3d kHalf(0.03, 0.02, 0.01);  // m

// One box placed with its lowest point 1 mm below the floor: how many corners touch after one step.
int contactsAfterOneStep(const Eigen::AngleAxisd& rotation, double lowest) {
  RobotModel model;
  model.bodies.push_back(boxBody(kHalf, Eigen::Vector3d::Zero()));
  // Height of the centre above the lowest corner, for this orientation.
  const Eigen::Matrix3d r = rotation.toRotationMatrix();
  const double reach =
      std::abs(r(2, 0)) * kHalf.x() + std::abs(r(2, 1)) * kHalf.y() + std::abs(r(2, 2)) * kHalf.z();
  RobotEngine engine(model, {}, pose(Eigen::Vector3d(0, 0, reach + lowest), rotation), EngineParams{});
  engine.step();
  return engine.contactCount();
}

TEST(RobotEngine, FloorContactsAreTheCornersBelowTheFloor) {
  const Eigen::AngleAxisd flat(0, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd onEdge(kPi / 4, Eigen::Vector3d::UnitX());  // the two corners of one x edge lowest
  const Eigen::AngleAxisd onCorner(Eigen::AngleAxisd(kPi / 5, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(kPi / 7, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(contactsAfterOneStep(flat, -0.001), 4);
  EXPECT_EQ(contactsAfterOneStep(onEdge, -0.001), 2);
  EXPECT_EQ(contactsAfterOneStep(onCorner, -0.001), 1);
  EXPECT_EQ(contactsAfterOneStep(flat, 0.005), 0);  // 5 mm above: nothing yet
}

// Resting heights: on the floor, on an arena box, and on another robot body (not hinged to it).
TEST(RobotEngine, BoxesComeToRestOnTheFloorOnArenaBoxesAndOnEachOther) {
  const EngineParams params;
  const int steps = static_cast<int>(1.0 / params.timeStep);
  {
    RobotModel model;
    model.bodies.push_back(boxBody(kHalf, Eigen::Vector3d::Zero()));
    const Eigen::AngleAxisd flat(0, Eigen::Vector3d::UnitX());
    RobotEngine engine(model, {}, pose(Eigen::Vector3d(0, 0, kHalf.z() + 0.02), flat),
                       params);  // dropped 2 cm
    for (int i = 0; i < steps; ++i) engine.step();
    EXPECT_NEAR(engine.pose(0).getOrigin().z(), kHalf.z(), 5e-4);
    EXPECT_NEAR(engine.linearVelocity(0).length(), 0.0, 1e-3);
  }
  {
    // A 5 cm tall platform under the box.
    RayBox platform;
    platform.center = Eigen::Vector3d(0, 0, 0.025);
    platform.halfExtents = Eigen::Vector3d(0.1, 0.1, 0.025);
    RobotModel model;
    model.bodies.push_back(boxBody(kHalf, Eigen::Vector3d::Zero()));
    const Eigen::AngleAxisd flat(0, Eigen::Vector3d::UnitX());
    RobotEngine engine(model, {platform}, pose(Eigen::Vector3d(0, 0, 0.05 + kHalf.z() + 0.01), flat), params);
    for (int i = 0; i < steps; ++i) engine.step();
    EXPECT_NEAR(engine.pose(0).getOrigin().z(), 0.05 + kHalf.z(), 1e-3);
  }
  {
    // Two unjoined bodies stacked: the upper one rests on the lower one.
    RobotModel model;
    model.bodies.push_back(boxBody(kHalf, Eigen::Vector3d::Zero()));
    model.bodies.push_back(boxBody(kHalf, Eigen::Vector3d(0, 0, 2 * kHalf.z() + 0.005)));
    const Eigen::AngleAxisd flat(0, Eigen::Vector3d::UnitX());
    RobotEngine engine(model, {}, pose(Eigen::Vector3d(0, 0, kHalf.z()), flat), params);
    for (int i = 0; i < steps; ++i) engine.step();
    EXPECT_NEAR(engine.pose(0).getOrigin().z(), kHalf.z(), 1e-3);
    EXPECT_NEAR(engine.pose(1).getOrigin().z(), 3 * kHalf.z(), 2e-3);
  }
}

// A hinge between two boxes holds its pivot and its axis while the motor turns it.
TEST(RobotEngine, PoweredHingeKeepsItsPivotAndTurnsAtTheMotorVelocity) {
  RobotModel model;
  const Eigen::Vector3d h(0.02, 0.02, 0.02);
  model.bodies.push_back(boxBody(h, Eigen::Vector3d::Zero()));
  model.bodies.push_back(boxBody(h, Eigen::Vector3d(0.045, 0, 0)));
  ModelJoint j;
  j.bodyA = 0;
  j.bodyB = 1;
  // The hinge between them, axis along world y (the joint frames' z), at x = 0.0225.
  const Eigen::Isometry3d axis(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()));
  j.frameA = Eigen::Translation3d(0.0225, 0, 0) * axis;
  j.frameB = Eigen::Translation3d(-0.0225, 0, 0) * axis;
  j.active = true;
  model.joints.push_back(j);
  EngineParams params;
  params.gravity = 0;  // in free space: only the joint acts
  const Eigen::AngleAxisd flat(0, Eigen::Vector3d::UnitX());
  RobotEngine engine(model, {}, pose(Eigen::Vector3d(0, 0, 1), flat), params);
  const float velocity = 1.0f;  // rad/s, well within what the impulse allows
  engine.setMotor(0, true, velocity, 1.0f);
  const int steps = 100;
  for (int i = 0; i < steps; ++i) engine.step();
  btVector3 a, b;
  engine.hingePivots(0, a, b);
  EXPECT_LT((a - b).length(), 1e-4);
  // The relative rotation about the hinge axis: velocity × time (sign: B turns relative to A).
  EXPECT_NEAR(std::abs(engine.hingeAngle(0)), velocity * steps * params.timeStep, 0.01);
  // No body moves off the plane normal to the hinge axis (y): momentum along y stays zero.
  EXPECT_NEAR(engine.linearVelocity(0).y() + engine.linearVelocity(1).y(), 0.0, 1e-5);
}

}  // namespace
}  // namespace recolab::sim::detail

namespace recolab::sim {
namespace {

// The two engines simulate the same model: over many random robots the distances they travel agree closely.
// Gaits are chaotic, so a single robot may travel twice as far in one engine as in the other (as it may after
// any change of rounding in either); forty robots make the population's statistics stable. With Bullet's own
// contacts on the bullet engine (physics revision 6) the correlation is 0.94 and the recolab engine's total
// distance 0.96 of the bullet engine's; with RoboGen's contacts on both (revision 7) 0.93 and 1.13. Both
// engines then share the contact model, but the bullet engine sweeps the hinges and contacts by Gauss-Seidel
// instead of solving them on the articulated robot, and its robots travel a little less far: over RoboGen's
// 32 moving robots the recolab engine's total distance is 1.10 of the bullet engine's, RoboGen's 1.16
// (docs/fidelity.md). The bounds below hold either way. From revision 8 the recolab engine bounds friction as
// ODE does for RoboGen (SimConfig::frictionBounds "ode") and the bullet engine still as revision 7 did, so
// the two share one model with the recolab engine's "coupled" bounds, which this test compares (with "ode"
// the recolab engine's random robots travel 1.23 times as far as the bullet engine's, correlation 0.92). From
// revision 9 both engines place the parts where RoboGen's float build puts them (sim.partPlacement
// "robogen"); these forty robots then travel 1.46 times as far on the recolab engine (correlation 0.95), the
// sum carried by one robot (seed 39: 0.30 m against 0.16 m; the others move 6 cm or less), and the test kept
// revision 8's exact placement with its coupled bounds. From revision 10 the bullet engine solves every step
// exactly with ODE's friction bounds (SimConfig::bulletSolver "dantzig"), so both engines at their defaults
// share one model again: correlation 0.9995, the recolab engine's total distance 1.10 of the bullet engine's
// (with the exact layout 0.999 and 0.86).
TEST(Engines, RandomRobotsTravelAlikeInBothEngines) {
  arena::Arena arena;
  arena.wallHeight = 0;
  std::vector<double> robot, bullet;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const robot::Robot r = test::randomRobot(seed, 4, 14);
    for (const Engine engine : {Engine::Recolab, Engine::Bullet}) {
      SimConfig config;
      config.engine = engine;
      Simulation sim(r, arena, config);
      EvaluateOptions options;
      options.seconds = 10;
      const EvaluationOutcome o = runEpisode(sim, r.brain, options);
      ASSERT_TRUE(o.valid) << "seed " << seed << ": " << o.invalidReason;
      (engine == Engine::Recolab ? robot : bullet)
          .push_back(std::hypot(o.end.x - o.start.x, o.end.y - o.start.y));
    }
  }
  double sr = 0, sb = 0, srr = 0, sbb = 0, srb = 0;
  const auto n = static_cast<double>(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    sr += robot[i];
    sb += bullet[i];
    srr += robot[i] * robot[i];
    sbb += bullet[i] * bullet[i];
    srb += robot[i] * bullet[i];
  }
  const double correlation = (srb - sr * sb / n) / std::sqrt((srr - sr * sr / n) * (sbb - sb * sb / n));
  std::cout << "correlation " << correlation << ", distance ratio " << sr / sb << "\n";
  EXPECT_GT(correlation, 0.95);
  EXPECT_NEAR(sr / sb, 1.0, 0.2);
  EXPECT_GT(sb, 0.1);  // the robots do move (a test of nothing moving would agree trivially)
}

}  // namespace
}  // namespace recolab::sim
