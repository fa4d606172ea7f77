// SPDX-License-Identifier: GPL-3.0-or-later
// The constraint solver of the robot world: Bullet's sequential-impulse solver with its three per-row
// functions (one projected Gauss-Seidel update of one constraint row) replaced by SSE versions, called
// inline from its own copy of the iteration loop.
//
// Debian builds Bullet without SSE on Linux (its btScalar.h enables SSE only for Apple and MSVC), so every
// row update there is scalar code. A row update is the inner loop of the solver: (bodies × rows ×
// iterations) of them per step. The replacements do the same arithmetic: the row's velocity error from the
// two bodies' velocity changes, the impulse clamped to the row's limits, the impulse applied back to both
// bodies. They group the four dot products into one 4-wide sum, so results agree with Bullet's scalar code
// to rounding (not bit for bit), and they are the same on every machine and thread count.
//
// The iteration (solveSingleIteration) visits the rows exactly as Bullet's does for our solver mode: every
// joint row, then every contact normal, then every friction row bounded by its contact's normal impulse
// times the friction coefficient; it calls the row update inline instead of through a function pointer,
// and does not call the empty solveConstraintObsolete() of hinges. Modes it does not reproduce (randomised
// order, interleaved contact and friction rows, rolling friction) go to Bullet's loop. The split-impulse
// pass is skipped when no contact has penetration to correct, where every one of its row updates would
// return without effect.
//
// Internal to the simulator: Bullet types never leave core/src/sim.

#pragma once

#include <btBulletDynamicsCommon.h>

namespace recolab::sim::detail {

class RobotSolver final : public btSequentialImpulseConstraintSolver {
 public:
  /// Passes over the joint rows in each iteration (SimConfig::jointIterations; 1 is Bullet's own order).
  void setJointSweeps(int sweeps) { jointSweeps_ = sweeps; }
  /// Constraint-force mixing on every friction row, in ODE's units (RoboGen's force-dependent slip): the
  /// row's effective mass is softened by slip / timeStep in impulse space, as ODE's CFM softens a row. 0
  /// (Bullet's own friction rows) leaves them as Bullet sets them up.
  void setFrictionSlip(btScalar slip) { frictionSlip_ = slip; }

 protected:
  // Bullet re-selects its row functions here whenever the solver mode changes; ours are put back after.
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies,
                                        btPersistentManifold** manifolds, int numManifolds,
                                        btTypedConstraint** constraints, int numConstraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                btPersistentManifold** manifolds, int numManifolds,
                                btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;
  void solveGroupCacheFriendlySplitImpulseIterations(btCollisionObject** bodies, int numBodies,
                                                     btPersistentManifold** manifolds, int numManifolds,
                                                     btTypedConstraint** constraints, int numConstraints,
                                                     const btContactSolverInfo& info,
                                                     btIDebugDraw* debugDrawer) override;

 private:
  int jointSweeps_ = 1;
  btScalar frictionSlip_ = 0;
};

// The robot world: Bullet's discrete dynamics world without the parts a single robot with discrete
// collision detection does not use. All bodies, contacts and hinges form one group for the solver (a robot
// is one island; the island manager's union-find and sorting are skipped), AABBs cover the current pose
// only (no continuous-collision swept AABB), and the integrated pose is predicted once per step instead of
// also for the unused interpolation transform and for continuous-collision contacts (no body uses CCD).
class RobotWorld final : public btDiscreteDynamicsWorld {
 public:
  RobotWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
             btCollisionConfiguration* config);

 protected:
  void predictUnconstraintMotion(btScalar timeStep) override;
  void calculateSimulationIslands() override {}
  void createPredictiveContacts(btScalar) override {}
  void solveConstraints(btContactSolverInfo& info) override;

 public:
  /// RoboGen's contacts (ODE's soft ERP and CFM on its contact surface, and ODE's collision tests): before
  /// each solve every contact point gets this error reduction and constraint-force mixing (Bullet's
  /// per-point contact ERP and CFM, in ODE's units) and points that do not penetrate are dropped; after it
  /// every manifold is emptied, so the next step's contacts are found anew, as ODE's are for RoboGen, and
  /// start from zero impulse. Off by default (Bullet's persistent, warm-started manifolds).
  void setRobogenContacts(btScalar erp, btScalar cfm) {
    robogenContacts_ = true;
    contactErp_ = erp;
    contactCfm_ = cfm;
  }

 private:
  bool robogenContacts_ = false;
  btScalar contactErp_ = 0, contactCfm_ = 0;
  btAlignedObjectArray<btCollisionObject*> bodies_;  // scratch, keeps its capacity
};

// The row functions themselves, exposed for tests: each returns the row's impulse change divided by its
// effective-mass factor (Bullet's residual convention) and updates the two bodies' velocity changes.
btScalar solveRowGeneric(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);
btScalar solveRowLowerLimit(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);
btScalar solveRowPenetration(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);

}  // namespace recolab::sim::detail
