// SPDX-License-Identifier: GPL-3.0-or-later
// BulletEngine: one robot in its arena as a Bullet world (SimConfig::engine "bullet", the reference engine).
//
// Design choices (measured, see docs/performance-sim.md):
// - one btRigidBody per group of rigidly connected links (btCompoundShape of boxes, no dynamic AABB tree:
//   the tree's traversal allocates a stack on every query and our compounds have few children);
// - hinges are btHingeConstraints, servos their angular motors;
// - btSimpleBroadphase: with a handful of objects its O(n²) pair scan beats a tree, and its state is just
//   the pair cache, which reset() empties, so an episode after reset is bit-identical to a fresh one;
// - the floor is a plane met by our own box-corner contacts (floor_contact.hpp), walls and obstacles are
//   static boxes;
// - the world and its solver are Bullet's with the parts one robot does not use taken out, and SSE row
//   updates (bullet_solver.hpp);
// - for Robogen bodies, RoboGen's contact model (BulletParams::robogenContacts, from physics revision 7):
//   per-point soft ERP/CFM, points found anew each step, slip as CFM on the friction rows, hinged bodies
//   colliding unless their boxes belong to one part.
//
// Its interface is RobotEngine's (engine.hpp puts the two behind one): Simulation drives either without
// knowing which. Internal to the simulator: no Bullet type but LinearMath's leaves core/src/sim.

#pragma once

#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "raycast.hpp"
#include "robogen_surface.hpp"
#include "robot_model.hpp"

namespace recolab::sim::detail {

/// The Bullet world's settings. Simulation sets the first six from SimConfig and the arena, their one home.
struct BulletParams {
  float timeStep = 0;       ///< s
  float gravity = 0;        ///< m/s², along −z
  int iterations = 0;       ///< solver iterations per step
  int jointSweeps = 0;      ///< passes over the hinge rows in each iteration
  float arenaFriction = 0;  ///< Coulomb coefficient of the floor, walls and obstacles
  float robotFriction = 0;  ///< of the robot's boxes (Bullet multiplies the two of a contact)
  /// RoboGen's contact model (Robogen bodies with SimConfig::bulletContacts "robogen"): soft contacts with
  /// ODE's soft ERP and CFM found anew every step, slip on the friction rows, no split impulse, a fixed
  /// friction basis, joint error reduction `jointErp`, and hinged bodies colliding (with selfCollision).
  bool robogenContacts = false;
  float softErp = robogen::kSoftErp;
  float softCfm = robogen::kSoftCfm;  ///< ODE units
  float slip = robogen::kSlip;
  float jointErp = robogen::kJointErp;
  /// Dantzig's exact LCP solve of every step (BulletDantzigSolver, SimConfig::bulletSolver "dantzig") instead
  /// of `iterations` sequential-impulse iterations (which remain the fallback); with RoboGen's contacts.
  bool dantzig = false;
  /// Robot bodies collide with each other (off: only with the floor and the arena's boxes).
  bool selfCollision = true;
};

class BulletEngine {
 public:
  /// `startFrame` places the robot frame in the world; `statics` are the arena's wall and obstacle boxes
  /// (the floor is the plane z = 0).
  BulletEngine(const RobotModel& model, const std::vector<RayBox>& statics,
               const Eigen::Isometry3d& startFrame, const BulletParams& params);
  ~BulletEngine();
  BulletEngine(const BulletEngine&) = delete;
  BulletEngine& operator=(const BulletEngine&) = delete;

  // The PhysicsEngine members, documented in engine.hpp.
  void reset();
  void step();
  void setMotor(int j, bool on, float velocity, float maxImpulse);
  int bodyCount() const;
  const btTransform& pose(int body) const;
  const btVector3& linearVelocity(int body) const;
  const btVector3& angularVelocity(int body) const;
  float hingeAngle(int j) const;
  void hingePivots(int j, btVector3& onA, btVector3& onB) const;
  int contactCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace recolab::sim::detail
