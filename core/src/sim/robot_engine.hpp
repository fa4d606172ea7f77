// SPDX-License-Identifier: GPL-3.0-or-later
// RobotEngine: the rigid-body step of one robot in its arena, written for that case alone.
//
// One rigid body per group of welded links; hinges as five constraint rows (three for the pivot, two for the
// axis) plus a velocity-motor row for a servo; contacts as a normal row and two Coulomb friction rows. With
// RoboGen's model (Robogen bodies, physics revision 6, the default) a step
// - finds the contact points anew (robot_contacts.hpp: box corners under the floor, ODE's box-box test
//   between boxes), with ODE's soft contacts and slip (EngineParams::robogenContacts, freshContacts);
// - factorises the hinges' coupled rows once (hinge_system.hpp: a sparse block Cholesky over the body tree,
//   without fill-in);
// - works out every servo, contact and friction row's response on the articulated robot, all at once
//   through that factor (dense_kernels.hpp, four right-hand sides per instruction), and their couplings,
//   the Schur complement of the hinge system;
// - solves the rows' LCP on it (row_lcp.hpp: Gauss-Seidel sweeps, then block principal pivoting, Gauss-Seidel
//   again where pivoting does not settle), as ODE's exact step does for RoboGen, with ODE's friction bounds
//   (physics revision 8: the normals first with no friction, then every row with the friction rows' bounds
//   fixed from those normals, EngineParams::odeFriction);
// - applies the impulses, solves the hinges once more and integrates (exponential map).
// The earlier physics revisions' machinery stays for the runs stored with them: Bullet's formulation with
// persistent manifolds, split impulse, warm starting and sequential-impulse sweeps over the hinge rows
// (revisions 1-4), the hinges solved directly in every iteration (revision 5). The SIMD lanes and the rows'
// packed form are in engine_lanes.hpp. Every candidate contact pair is known when the robot is built; there
// is no broadphase, dispatcher or island.
//
// Internal to the simulator: Bullet's LinearMath types are used for the geometry; none leaves core/src/sim.

#pragma once

#include <LinearMath/btTransform.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "raycast.hpp"
#include "robogen_surface.hpp"
#include "robot_model.hpp"

namespace recolab::sim::detail {

/// Physical constants of the engine; the defaults are Bullet's (btContactSolverInfo, btRigidBody,
/// btPersistentManifold), so both engines simulate the same model.
struct EngineParams {
  float timeStep = 0.005f;  ///< s
  float gravity = 9.81f;    ///< m/s², along −z
  int iterations = 10;      ///< velocity iterations per step
  int jointSweeps = 1;      ///< passes over the hinge rows in each iteration
  /// Solve the hinges' pivot and axis rows exactly in each iteration (a sparse Cholesky factorisation of
  /// their coupled system, once per step) instead of `jointSweeps` Gauss-Seidel passes; motors, contacts and
  /// friction stay Gauss-Seidel rows.
  bool directJoints = false;
  /// With directJoints and robogenContacts: the motor, contact and friction rows are solved on the
  /// articulated robot. Each row's response (every body's velocity change per unit impulse, the hinges'
  /// reactions included) is worked out once per step; their couplings form one dense matrix, the Schur
  /// complement of the hinge system, and the iterations are Gauss-Seidel on that matrix, so every update is
  /// exact for the hinges and costs one matrix column. Off: contacts and friction are Gauss-Seidel rows on
  /// the free bodies, with a direct hinge solve in every iteration.
  bool articulatedRows = false;
  float floorFriction = 1.0f;       ///< Coulomb coefficient of robot–arena contacts
  float robotFriction = 1.0f;       ///< Coulomb coefficient of robot–robot contacts
  float erp = 0.2f;                 ///< joint error reduction per step
  float contactErp = 0.2f;          ///< contact error reduction per step
  float warmStart = 0.85f;          ///< fraction of last step's contact impulse applied first
  float splitPenetration = -0.04f;  ///< m; deeper contacts are corrected by split impulse
  float splitTurnErp = 0.1f;        ///< angular share of the split-impulse correction
  /// A contact point is dropped once it is further off (along or across the normal) than this fraction of
  /// its robot body's size (Bullet's relative contact breaking threshold: 0.02 × the radius of the body's
  /// bounding sphere about its centre of mass).
  float breakingFactor = 0.02f;
  /// RoboGen's contact model (Robogen bodies; utils/RobogenCollision.cpp on ODE): soft contacts with this
  /// error reduction and constraint-force mixing on the normal (ODE's soft_erp, soft_cfm), force-dependent
  /// slip on the friction rows (ODE's slip, applied as CFM), no split impulse; and RoboGen's self-collision
  /// rule: boxes of two different parts collide unless they are on one rigid body, hinged bodies included.
  /// Off: Bullet's model (rigid contacts, split impulse, hinged bodies never collide).
  bool robogenContacts = false;
  float softErp = robogen::kSoftErp;
  float softCfm = robogen::kSoftCfm;  ///< ODE units: m/(N·s) per step, i.e. cfm / timeStep in impulse space
  float slip = robogen::kSlip;
  /// With robogenContacts: contact points found anew every step, penetrating ones only, as ODE's collision
  /// tests give them (off: kept in persistent manifolds within the breaking threshold).
  bool freshContacts = false;
  /// Robot boxes collide with each other (off: only with the floor and the arena's boxes).
  bool selfCollision = true;
  /// With articulatedRows: ODE's friction bounds. Every friction row is bounded by μ times its contact's
  /// normal impulse as solved with no friction (the motors and normals first, then every row with those
  /// bounds fixed), as ODE's Dantzig solver bounds them for RoboGen. Off: the bounds follow the contact's
  /// current normal impulse (physics revisions 6 and 7).
  bool odeFriction = false;
  /// With articulatedRows: the rows' couplings as the Schur complement S = D − YᵀY, Y = L⁻¹B the forward
  /// solve of their couplings B to the hinges through the hinge factor L (D: their couplings on the free
  /// bodies), and the pivoting's free-row systems solved as symmetric ones where they are (physics
  /// revision 11, SimConfig::rowCouplings "schur"). Off: every row's response on every body, S from those,
  /// and Gaussian elimination with partial pivoting (revisions 6-10).
  bool schurRows = false;
};

class RobotEngine {
 public:
  /// `start` places the robot frame in the world; `statics` are the arena's wall and obstacle boxes (the
  /// floor is the plane z = 0).
  RobotEngine(const RobotModel& model, const std::vector<RayBox>& statics, const btTransform& start,
              const EngineParams& params);
  ~RobotEngine();
  RobotEngine(const RobotEngine&) = delete;
  RobotEngine& operator=(const RobotEngine&) = delete;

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
