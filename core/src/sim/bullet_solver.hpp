// SPDX-License-Identifier: GPL-3.0-or-later
// The constraint solver of the Bullet engine's world (bullet_engine.cpp): Bullet's sequential-impulse solver
// with its three per-row functions (one projected Gauss-Seidel update of one constraint row) replaced by SSE
// versions, called inline from its own copy of the iteration loop.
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

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>

namespace recolab::sim::detail {

/// What both solvers of the Bullet world share, on top of Bullet's solver `Base`
/// (btSequentialImpulseConstraintSolver or btMLCPSolver): the SSE row functions, the iteration loop with
/// its joint sweeps (for the MLCP solver: the steps that fall back to sequential impulses), and the slip on
/// the friction rows. Instantiated for those two bases only (bullet_solver.cpp).
template <class Base>
class SweepingSolver : public Base {
 public:
  using Base::Base;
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
  /// Puts the slip on this step's friction rows, once per step (the MLCP solver needs it before it builds
  /// its matrix, inside Bullet's setup).
  void softenFrictionRows(btScalar timeStep);

 private:
  int jointSweeps_ = 1;
  btScalar frictionSlip_ = 0;
  bool softened_ = false;
};

/// Bullet's sequential-impulse solver: `iterations` projected Gauss-Seidel passes over every row of a step
/// (physics revision 9 and earlier, SimConfig::bulletSolver "sequential").
class BulletSequentialSolver final : public SweepingSolver<btSequentialImpulseConstraintSolver> {};

/// ODE's step, through Bullet's own MLCP solver (SimConfig::bulletSolver "dantzig", from physics revision
/// 10): every joint, contact and friction row of a step in one mixed LCP, A = J M⁻¹ Jᵀ + CFM, solved exactly
/// by Dantzig's pivoting (btDantzigLCP, Bullet's copy of ODE's dLCP), each friction row bounded by its
/// contact's normal impulse times the friction coefficient as ODE's findex does. Bullet's MLCP solver builds
/// A from the rows' Jacobians and leaves out their own CFM; this one adds it back (a soft contact's CFM, the
/// friction rows' slip), so each row means what it means to the sequential-impulse solver. Bullet is built
/// in single precision, where the diagonal of A spans five orders of magnitude (a light part's angular
/// rows against a soft contact) and the pivoting fails on rounding in about a quarter of a walking
/// robot's steps; the LCP is solved Jacobi-scaled instead (D A D, D = diag(A)^-1/2), which leaves a few
/// steps in ten thousand. Those (an impulse non-finite or over 1000 N·s, or a pivot that cannot advance)
/// fall back to the sequential impulses above, with `iterations` iterations.
class BulletDantzigSolver final : public SweepingSolver<btMLCPSolver> {
 public:
  BulletDantzigSolver() : SweepingSolver<btMLCPSolver>(&dantzig_) {}
  /// Steps that fell back to sequential impulses since construction.
  int fallbacks() const { return m_fallback; }

 protected:
  void createMLCPFast(const btContactSolverInfo& info) override;
  bool solveMLCP(const btContactSolverInfo& info) override;

 private:
  btDantzigSolver dantzig_;
  btVectorXu scale_;  // D, kept between steps with its capacity
};

// The row functions themselves, exposed for tests: each returns the row's impulse change divided by its
// effective-mass factor (Bullet's residual convention) and updates the two bodies' velocity changes.
btScalar solveRowGeneric(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);
btScalar solveRowLowerLimit(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);
btScalar solveRowPenetration(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c);

}  // namespace recolab::sim::detail
