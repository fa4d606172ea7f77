// SPDX-License-Identifier: GPL-3.0-or-later
// The SSE row updates of the Bullet engine's solvers against Bullet's own scalar row functions (a second
// implementation of the same projected Gauss-Seidel step) on random rows, and against one update computed by
// hand; and BulletDantzigSolver's exact solve of a robot's steps against the sequential impulses run to
// convergence (a second method for the same LCP).

#include "sim/bullet_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::sim::detail {
namespace {

btVector3 randomVector(std::mt19937& rng, float scale) {
  std::uniform_real_distribution<float> u(-scale, scale);
  btVector3 v(u(rng), u(rng), u(rng));
  v.m_floats[3] = u(rng) * 1e6f;  // w is not part of any product: garbage there must not leak in
  return v;
}

btSolverBody randomBody(std::mt19937& rng, btRigidBody* original) {
  btSolverBody b;
  b.m_worldTransform.setIdentity();
  b.m_deltaLinearVelocity = randomVector(rng, 1);
  b.m_deltaAngularVelocity = randomVector(rng, 3);
  b.m_pushVelocity = randomVector(rng, 0.1f);
  b.m_turnVelocity = randomVector(rng, 0.3f);
  b.m_angularFactor = btVector3(1, 1, 1);
  b.m_linearFactor = btVector3(1, 1, 1);
  const float invMass = std::uniform_real_distribution<float>(1, 50)(rng);
  b.m_invMass = btVector3(invMass, invMass, invMass);
  b.m_originalBody = original;
  return b;
}

btSolverConstraint randomRow(std::mt19937& rng) {
  btSolverConstraint c;
  c.m_contactNormal1 = randomVector(rng, 1);
  c.m_contactNormal2 = -c.m_contactNormal1;
  c.m_relpos1CrossNormal = randomVector(rng, 0.05f);
  c.m_relpos2CrossNormal = randomVector(rng, 0.05f);
  c.m_angularComponentA = randomVector(rng, 20);
  c.m_angularComponentB = randomVector(rng, 20);
  std::uniform_real_distribution<float> u(-1, 1);
  c.m_appliedImpulse = u(rng) * 0.01f;
  c.m_appliedPushImpulse = u(rng) * 0.01f;
  c.m_jacDiagABInv = std::uniform_real_distribution<float>(0.001f, 0.05f)(rng);
  c.m_rhs = u(rng) * 0.01f;
  c.m_rhsPenetration = u(rng) * 0.01f;
  c.m_cfm = std::uniform_real_distribution<float>(0, 0.1f)(rng);
  c.m_lowerLimit = -std::uniform_real_distribution<float>(0, 0.01f)(rng);
  c.m_upperLimit = std::uniform_real_distribution<float>(0, 0.01f)(rng);
  return c;
}

void expectNear(const btVector3& a, const btVector3& b, float scale) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-5f * scale) << "component " << i;
}

using RowFn = btScalar (*)(btSolverBody&, btSolverBody&, const btSolverConstraint&);

// Runs `ours` and `bullets` on copies of the same random rows and bodies; everything they write must agree.
void compareWithBullet(RowFn ours, RowFn bullets) {
  std::mt19937 rng(7);
  btRigidBody::btRigidBodyConstructionInfo info(1, nullptr, nullptr);
  btRigidBody dynamic(info);
  for (int trial = 0; trial < 2000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    // Every fourth row has a fixed body on one side, as contacts with the floor do.
    btSolverBody a = randomBody(rng, &dynamic), b = randomBody(rng, trial % 4 == 0 ? nullptr : &dynamic);
    const btSolverConstraint row = randomRow(rng);
    btSolverBody a2 = a, b2 = b;
    btSolverConstraint row2 = row;
    const btScalar r = ours(a, b, row), r2 = bullets(a2, b2, row2);
    EXPECT_NEAR(r, r2, 1e-5f * (1 + std::fabs(r2)));
    EXPECT_NEAR(row.m_appliedImpulse, row2.m_appliedImpulse, 1e-6f);
    EXPECT_NEAR(row.m_appliedPushImpulse, row2.m_appliedPushImpulse, 1e-6f);
    expectNear(a.m_deltaLinearVelocity, a2.m_deltaLinearVelocity, 1);
    expectNear(a.m_deltaAngularVelocity, a2.m_deltaAngularVelocity, 3);
    expectNear(b.m_deltaLinearVelocity, b2.m_deltaLinearVelocity, 1);
    expectNear(b.m_deltaAngularVelocity, b2.m_deltaAngularVelocity, 3);
    expectNear(a.m_pushVelocity, a2.m_pushVelocity, 1);
    expectNear(a.m_turnVelocity, a2.m_turnVelocity, 1);
    expectNear(b.m_pushVelocity, b2.m_pushVelocity, 1);
    expectNear(b.m_turnVelocity, b2.m_turnVelocity, 1);
  }
}

// Bullet keeps its split-impulse row function protected; a subclass may read it.
struct BulletRows : btSequentialImpulseConstraintSolver {
  RowFn penetration() const { return m_resolveSplitPenetrationImpulse; }
};

TEST(BulletSolver, RowUpdatesAgreeWithBulletsScalarRowsOnRandomRows) {
  BulletRows bullet;
  {
    SCOPED_TRACE("bounded rows (joints, friction)");
    compareWithBullet(&solveRowGeneric, bullet.getScalarConstraintRowSolverGeneric());
  }
  {
    SCOPED_TRACE("lower-limit rows (contact normals)");
    compareWithBullet(&solveRowLowerLimit, bullet.getScalarConstraintRowSolverLowerLimit());
  }
  {
    SCOPED_TRACE("split-impulse rows (penetration recovery)");
    compareWithBullet(&solveRowPenetration, bullet.penetration());
  }
}

TEST(BulletSolver, OneContactRowByHand) {
  // A unit-mass body falling at 1 m/s onto a fixed floor, normal +z through its centre (no angular part):
  // J·Δv = −1, effective mass 1/(J M⁻¹ Jᵀ) = 1, rhs 0, no cfm → impulse 1, and the fall stops.
  btRigidBody::btRigidBodyConstructionInfo info(1, nullptr, nullptr);
  btRigidBody original(info);
  btSolverBody a{}, floor{};
  a.m_deltaLinearVelocity = btVector3(0, 0, -1);
  a.m_deltaAngularVelocity = btVector3(0, 0, 0);
  a.m_invMass = btVector3(1, 1, 1);
  a.m_linearFactor = a.m_angularFactor = btVector3(1, 1, 1);
  a.m_originalBody = &original;
  floor.m_deltaLinearVelocity = floor.m_deltaAngularVelocity = btVector3(0, 0, 0);
  floor.m_originalBody = nullptr;
  btSolverConstraint c{};
  c.m_contactNormal1 = btVector3(0, 0, 1);
  c.m_contactNormal2 = btVector3(0, 0, -1);
  c.m_relpos1CrossNormal = c.m_relpos2CrossNormal = btVector3(0, 0, 0);
  c.m_angularComponentA = c.m_angularComponentB = btVector3(0, 0, 0);
  c.m_jacDiagABInv = 1;
  c.m_appliedImpulse = 0;
  c.m_lowerLimit = 0;
  c.m_upperLimit = 1e30f;
  EXPECT_FLOAT_EQ(solveRowLowerLimit(a, floor, c), 1.0f);
  EXPECT_FLOAT_EQ(c.m_appliedImpulse, 1.0f);
  EXPECT_FLOAT_EQ(a.m_deltaLinearVelocity.z(), 0.0f);
  EXPECT_FLOAT_EQ(floor.m_deltaLinearVelocity.z(), 0.0f);
  // Moving away instead: the contact may not pull, the impulse stays at its lower limit.
  a.m_deltaLinearVelocity = btVector3(0, 0, 2);
  c.m_appliedImpulse = 0;
  EXPECT_FLOAT_EQ(solveRowLowerLimit(a, floor, c), 0.0f);
  EXPECT_FLOAT_EQ(c.m_appliedImpulse, 0.0f);
  EXPECT_FLOAT_EQ(a.m_deltaLinearVelocity.z(), 2.0f);
}

// RoboGen's walking starfish standing on a frictionless floor (no drop), its eight servos driven to one side
// for 0.1 s: every step's joint, servo and soft contact rows solved exactly by Dantzig's pivoting, and by
// sequential impulses with 1000 iterations of 100 hinge passes each. Without friction both solve the same
// LCP (with friction they bound it differently: ODE's rule, which the Dantzig solver follows, fixes each
// friction bound from the normal impulses solved without friction), and Gauss-Seidel converges to its
// unique solution: 20, 100, 300 and 1000 iterations end 108, 32, 3 and 0.3 um from Dantzig's.
std::vector<sim::LinkPose> starfishAfterServoPush(sim::BulletSolver solver, int iterations, int hingePasses,
                                                  int steps = 20) {
  const std::filesystem::path data = std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen";
  const robot::Robot robot = robot::loadRobot(data / "walkingStarfish" / "robot.json");
  arena::Arena arena = arena::loadArena(data / "flat-arena.json");
  arena.friction = 0;
  sim::SimConfig config;
  config.engine = sim::Engine::Bullet;
  config.bulletSolver = solver;
  config.solverIterations = iterations;
  config.jointIterations = hingePasses;
  config.startHeight = 0;
  config.holdSteps = 0;
  sim::Simulation simulation(robot, arena, config);
  const std::vector<double> outputs(static_cast<std::size_t>(simulation.motorCount()), 0.8);
  simulation.setMotorTargets(outputs);
  for (int i = 0; i < steps; ++i) EXPECT_TRUE(simulation.stepPhysics());
  std::vector<sim::LinkPose> poses;
  simulation.linkPoses(poses);
  return poses;
}

double largestDistance(const std::vector<sim::LinkPose>& a, const std::vector<sim::LinkPose>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d,
                 std::hypot(double(a[i].px) - b[i].px, double(a[i].py) - b[i].py, double(a[i].pz) - b[i].pz));
  return d;
}

TEST(BulletDantzigSolver, SolvesAFrictionlessStandingRobotsStepsAsConvergedSequentialImpulses) {
  const auto start = starfishAfterServoPush(sim::BulletSolver::Dantzig, 20, 5, 0);
  const auto dantzig = starfishAfterServoPush(sim::BulletSolver::Dantzig, 20, 5);
  const auto converged = starfishAfterServoPush(sim::BulletSolver::Sequential, 1000, 100);
  const auto sequential = starfishAfterServoPush(sim::BulletSolver::Sequential, 20, 5);
  ASSERT_EQ(dantzig.size(), converged.size());
  ASSERT_GT(dantzig.size(), 8u);
  const double dantzigOff = largestDistance(dantzig, converged);
  const double sequentialOff = largestDistance(sequential, converged);
  std::cout << "largest part distance from converged sequential impulses: Dantzig " << dantzigOff * 1e6
            << " um, 20 iterations " << sequentialOff * 1e6 << " um\n";
  EXPECT_LT(dantzigOff, 2e-6);
  EXPECT_GT(sequentialOff, 50e-6);                   // 20 iterations of 5 hinge passes are not converged
  EXPECT_GT(largestDistance(dantzig, start), 1e-3);  // the servos moved the legs
}

}  // namespace
}  // namespace recolab::sim::detail
