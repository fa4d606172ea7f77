// SPDX-License-Identifier: GPL-3.0-or-later
#include "bullet_solver.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace recolab::sim::detail {

namespace {

#if defined(__SSE2__)

// btVector3 is four floats (x, y, z and an unused w that may hold anything; Debian's non-SSE build does not
// align them to 16 bytes, so loads are unaligned); w is masked out of
// every sum and never read back by Bullet.
inline __m128 load(const btVector3& v) {
  return _mm_loadu_ps(v.m_floats);
}
inline void store(btVector3& v, __m128 x) {
  _mm_storeu_ps(v.m_floats, x);
}

inline float sumXyz(__m128 v) {
  v = _mm_and_ps(v, _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)));
  const __m128 high = _mm_movehl_ps(v, v);                 // z, w=0
  const __m128 pair = _mm_add_ps(v, high);                 // x+z, y
  const __m128 second = _mm_shuffle_ps(pair, pair, 0x55);  // y
  return _mm_cvtss_f32(_mm_add_ss(pair, second));          // x+z+y
}

// Relative velocity change along the row: J·Δv over both bodies (a fixed body's Δv stays zero).
inline float rowVelocity(const btVector3& linA, const btVector3& angA, const btVector3& linB,
                         const btVector3& angB, const btSolverConstraint& c) {
  __m128 d = _mm_mul_ps(load(c.m_contactNormal1), load(linA));
  d = _mm_add_ps(d, _mm_mul_ps(load(c.m_relpos1CrossNormal), load(angA)));
  d = _mm_add_ps(d, _mm_mul_ps(load(c.m_contactNormal2), load(linB)));
  d = _mm_add_ps(d, _mm_mul_ps(load(c.m_relpos2CrossNormal), load(angB)));
  return sumXyz(d);
}

// Adds the row's impulse to a body's velocity changes: Δv += n·m⁻¹·λ, Δω += (I⁻¹ r×n)·λ, each scaled by the
// body's linear and angular factors. A fixed body (no original body) is left untouched.
inline void apply(btSolverBody& body, btVector3& lin, btVector3& ang, const btVector3& normal,
                  const btVector3& angular, float impulse) {
  if (!body.m_originalBody) return;
  const __m128 l = _mm_set1_ps(impulse);
  const __m128 linear = _mm_mul_ps(_mm_mul_ps(load(normal), load(body.m_invMass)), load(body.m_linearFactor));
  store(lin, _mm_add_ps(load(lin), _mm_mul_ps(linear, l)));
  store(ang, _mm_add_ps(load(ang), _mm_mul_ps(load(angular), _mm_mul_ps(l, load(body.m_angularFactor)))));
}

#else

inline float rowVelocity(const btVector3& linA, const btVector3& angA, const btVector3& linB,
                         const btVector3& angB, const btSolverConstraint& c) {
  return c.m_contactNormal1.dot(linA) + c.m_relpos1CrossNormal.dot(angA) + c.m_contactNormal2.dot(linB) +
         c.m_relpos2CrossNormal.dot(angB);
}

inline void apply(btSolverBody& body, btVector3& lin, btVector3& ang, const btVector3& normal,
                  const btVector3& angular, float impulse) {
  if (!body.m_originalBody) return;
  lin += normal * body.m_invMass * impulse * body.m_linearFactor;
  ang += angular * (impulse * body.m_angularFactor);
}

#endif

// One projected Gauss-Seidel update of a row on one pair of velocity channels (the velocity changes, or the
// split-impulse push velocities): λ += (rhs − cfm·λ − J·Δv)/(J M⁻¹ Jᵀ), clamped to [lower, upper] (upper
// ignored when `kBounded` is false: contact normals only push). `applied` is the row's λ for that channel.
// Returns Bullet's residual, the impulse change divided by the row's effective-mass factor.
template <bool kBounded>
inline btScalar solveRow(btSolverBody& a, btVector3 btSolverBody::*lin, btVector3 btSolverBody::*ang,
                         btSolverBody& b, const btSolverConstraint& c, btScalar rhs, btScalar& applied) {
  const btScalar dv = rowVelocity(a.*lin, a.*ang, b.*lin, b.*ang, c);
  const btScalar before = applied;
  btScalar delta = rhs - before * c.m_cfm - dv * c.m_jacDiagABInv;
  const btScalar sum = before + delta;
  if (sum < c.m_lowerLimit) {
    delta = c.m_lowerLimit - before;
    applied = c.m_lowerLimit;
  } else if (kBounded && sum > c.m_upperLimit) {
    delta = c.m_upperLimit - before;
    applied = c.m_upperLimit;
  } else {
    applied = sum;
  }
  apply(a, a.*lin, a.*ang, c.m_contactNormal1, c.m_angularComponentA, delta);
  apply(b, b.*lin, b.*ang, c.m_contactNormal2, c.m_angularComponentB, delta);
  return delta / c.m_jacDiagABInv;
}

template <bool kBounded>
inline btScalar solveVelocityRow(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  return solveRow<kBounded>(a, &btSolverBody::m_deltaLinearVelocity, &btSolverBody::m_deltaAngularVelocity, b,
                            c, c.m_rhs, c.m_appliedImpulse);
}

}  // namespace

btScalar solveRowGeneric(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  return solveVelocityRow<true>(a, b, c);
}

btScalar solveRowLowerLimit(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  return solveVelocityRow<false>(a, b, c);
}

// Split impulse: the same update on the separate position-correction ("push") velocities, for contacts
// deeper than the split-impulse threshold; a row without penetration to correct does nothing.
btScalar solveRowPenetration(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  if (!c.m_rhsPenetration) return 0;
  return solveRow<false>(a, &btSolverBody::m_pushVelocity, &btSolverBody::m_turnVelocity, b, c,
                         c.m_rhsPenetration, c.m_appliedPushImpulse);
}

btScalar BulletSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies,
                                                    btPersistentManifold** manifolds, int numManifolds,
                                                    btTypedConstraint** constraints, int numConstraints,
                                                    const btContactSolverInfo& info,
                                                    btIDebugDraw* debugDrawer) {
  const btScalar r = btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
  m_resolveSingleConstraintRowGeneric = &solveRowGeneric;
  m_resolveSingleConstraintRowLowerLimit = &solveRowLowerLimit;
  m_resolveSplitPenetrationImpulse = &solveRowPenetration;
  if (frictionSlip_ > 0) {
    // ODE's CFM on a friction row: (J M⁻¹ Jᵀ + slip/h) λ = the row's velocity error, solved in Gauss-Seidel
    // form as λ += (rhs − J·Δv − γλ)/(J M⁻¹ Jᵀ + γ), γ = slip/h. Bullet set the row up with γ = 0.
    const btScalar gamma = frictionSlip_ / info.m_timeStep;
    for (int j = 0; j < m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
      btSolverConstraint& row = m_tmpSolverContactFrictionConstraintPool[j];
      if (!(row.m_jacDiagABInv > 0)) continue;
      const btScalar soft = btScalar(1) / (btScalar(1) / row.m_jacDiagABInv + gamma);
      row.m_rhs *= soft / row.m_jacDiagABInv;
      row.m_jacDiagABInv = soft;
      row.m_cfm = gamma * soft;
    }
  }
  return r;
}

btScalar BulletSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                            btPersistentManifold** manifolds, int numManifolds,
                                            btTypedConstraint** constraints, int numConstraints,
                                            const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
  if ((info.m_solverMode & (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS)) !=
          0 ||
      m_tmpSolverContactRollingFrictionConstraintPool.size() > 0) {
    return btSequentialImpulseConstraintSolver::solveSingleIteration(iteration, bodies, numBodies, manifolds,
                                                                     numManifolds, constraints,
                                                                     numConstraints, info, debugDrawer);
  }
  btScalar residual2 = 0;
  auto track = [&residual2](btScalar r) { residual2 = btMax(residual2, r * r); };

  // The joint rows, jointSweeps_ times: a robot's hinges carry its weight and its servos' torques through a
  // chain of bodies, which one Gauss-Seidel pass per iteration leaves far from converged.
  for (int sweep = 0; sweep < jointSweeps_; ++sweep) {
    for (int j = 0; j < m_tmpSolverNonContactConstraintPool.size(); ++j) {
      const btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[m_orderNonContactConstraintPool[j]];
      if (iteration < row.m_overrideNumSolverIterations)
        track(solveVelocityRow<true>(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                     m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
    }
  }
  if (iteration >= info.m_numIterations) return residual2;

  for (int j = 0; j < numConstraints; ++j) {
    btTypedConstraint* c = constraints[j];
    // Hinges keep btTypedConstraint's empty solveConstraintObsolete(); anything else gets its call.
    if (!c->isEnabled() || c->getConstraintType() == HINGE_CONSTRAINT_TYPE) continue;
    btSolverBody& a = m_tmpSolverBodyPool[getOrInitSolverBody(c->getRigidBodyA(), info.m_timeStep)];
    btSolverBody& b = m_tmpSolverBodyPool[getOrInitSolverBody(c->getRigidBodyB(), info.m_timeStep)];
    c->solveConstraintObsolete(a, b, info.m_timeStep);
  }
  for (int j = 0; j < m_tmpSolverContactConstraintPool.size(); ++j) {
    const btSolverConstraint& row = m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]];
    track(solveVelocityRow<false>(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                  m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
  }
  for (int j = 0; j < m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
    btSolverConstraint& row = m_tmpSolverContactFrictionConstraintPool[m_orderFrictionConstraintPool[j]];
    const btScalar normal = m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (!(normal > 0)) continue;
    // Coulomb: the friction impulse is bounded by μ times the contact's current normal impulse.
    row.m_lowerLimit = -(row.m_friction * normal);
    row.m_upperLimit = row.m_friction * normal;
    track(solveVelocityRow<true>(m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                 m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
  }
  return residual2;
}

void BulletSolver::solveGroupCacheFriendlySplitImpulseIterations(
    btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds, int numManifolds,
    btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info,
    btIDebugDraw* debugDrawer) {
  for (int j = 0; j < m_tmpSolverContactConstraintPool.size(); ++j) {
    if (m_tmpSolverContactConstraintPool[j].m_rhsPenetration != 0) {
      btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySplitImpulseIterations(
          bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
      return;
    }
  }
}

}  // namespace recolab::sim::detail
