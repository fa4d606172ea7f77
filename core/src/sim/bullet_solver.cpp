// SPDX-License-Identifier: GPL-3.0-or-later
#include "bullet_solver.hpp"

#include <cstddef>
#include <mutex>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace recolab::sim::detail {

namespace {

// ODE's CFM on a friction row (RoboGen's force-dependent slip): (J M⁻¹ Jᵀ + slip/h) λ = the row's velocity
// error, solved in Gauss-Seidel form as λ += (rhs − J·Δv − γλ)/(J M⁻¹ Jᵀ + γ), γ = slip/h. Bullet set the
// row up with γ = 0. slip 0 leaves the rows as they are.
void softenFriction(btAlignedObjectArray<btSolverConstraint>& rows, btScalar slip, btScalar timeStep) {
  if (!(slip > 0)) return;
  const btScalar gamma = slip / timeStep;
  for (int j = 0; j < rows.size(); ++j) {
    btSolverConstraint& row = rows[j];
    if (!(row.m_jacDiagABInv > 0)) continue;
    const btScalar soft = btScalar(1) / (btScalar(1) / row.m_jacDiagABInv + gamma);
    row.m_rhs *= soft / row.m_jacDiagABInv;
    row.m_jacDiagABInv = soft;
    row.m_cfm = gamma * soft;
  }
}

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

template <class Base>
btScalar SweepingSolver<Base>::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies,
                                                            btPersistentManifold** manifolds,
                                                            int numManifolds, btTypedConstraint** constraints,
                                                            int numConstraints,
                                                            const btContactSolverInfo& info,
                                                            btIDebugDraw* debugDrawer) {
  softened_ = false;
  const btScalar r = Base::solveGroupCacheFriendlySetup(bodies, numBodies, manifolds, numManifolds,
                                                        constraints, numConstraints, info, debugDrawer);
  this->m_resolveSingleConstraintRowGeneric = &solveRowGeneric;
  this->m_resolveSingleConstraintRowLowerLimit = &solveRowLowerLimit;
  this->m_resolveSplitPenetrationImpulse = &solveRowPenetration;
  softenFrictionRows(info.m_timeStep);
  return r;
}

template <class Base>
void SweepingSolver<Base>::softenFrictionRows(btScalar timeStep) {
  if (softened_) return;
  softened_ = true;
  softenFriction(this->m_tmpSolverContactFrictionConstraintPool, frictionSlip_, timeStep);
}

void BulletDantzigSolver::createMLCPFast(const btContactSolverInfo& info) {
  softenFrictionRows(info.m_timeStep);
  btMLCPSolver::createMLCPFast(info);
  // A row's CFM in the sequential-impulse form, λ += (rhs − m_cfm λ)·… − J·Δv·m_jacDiagABInv, is
  // m_cfm / m_jacDiagABInv on the diagonal of A (b is already rhs / m_jacDiagABInv).
  for (int i = 0; i < m_allConstraintPtrArray.size(); ++i) {
    const btSolverConstraint& row = *m_allConstraintPtrArray[i];
    if (row.m_cfm != 0 && row.m_jacDiagABInv > 0)
      m_A.setElem(i, i, m_A(i, i) + row.m_cfm / row.m_jacDiagABInv);
  }
}

// Bullet's Dantzig LCP (btDantzigLCP.cpp, 3.24) keeps its failure flag in a global (s_error) that it
// clears and reads while it pivots, so two worlds solving at once on two threads would see each other's
// failures and break off each other's solves: its solves are taken one at a time, which keeps every
// trajectory the same on any number of threads.
namespace {
std::mutex& dantzigLock() {
  static std::mutex lock;
  return lock;
}
}  // namespace

bool BulletDantzigSolver::solveMLCP(const btContactSolverInfo& info) {
  const int n = m_A.rows();
  if (n == 0) return true;
  // The engine uses this solver with RoboGen's contacts only, which have no split impulse.
  if (info.m_splitImpulse) return btMLCPSolver::solveMLCP(info);
  // D A D y = D b, x = D y; a friction row's bound μ·x_n becomes (μ D_n / D_f)·y_n.
  scale_.resize(n);
  for (int i = 0; i < n; ++i) {
    const btScalar d = m_A(i, i);
    scale_[i] = d > 0 ? btScalar(1) / btSqrt(d) : btScalar(1);
  }
  btScalar* a = m_A.getBufferPointerWritable();
  for (int i = 0; i < n; ++i) {
    btScalar* row = a + static_cast<std::ptrdiff_t>(i) * n;
    for (int j = 0; j < n; ++j) row[j] *= scale_[i] * scale_[j];
    m_b[i] *= scale_[i];
    const int f = m_limitDependencies[i];
    const btScalar bound = f >= 0 ? scale_[f] / scale_[i] : btScalar(1) / scale_[i];
    m_lo[i] *= bound;
    m_hi[i] *= bound;
    m_x[i] /= scale_[i];
  }
  bool ok;
  {
    std::lock_guard<std::mutex> lock(dantzigLock());
    ok = m_solver->solveMLCP(m_A, m_b, m_x, m_lo, m_hi, m_limitDependencies, info.m_numIterations);
  }
  for (int i = 0; i < n; ++i) m_x[i] *= scale_[i];
  return ok;
}

template <class Base>
btScalar SweepingSolver<Base>::solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                                    btPersistentManifold** manifolds, int numManifolds,
                                                    btTypedConstraint** constraints, int numConstraints,
                                                    const btContactSolverInfo& info,
                                                    btIDebugDraw* debugDrawer) {
  if ((info.m_solverMode & (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS)) !=
          0 ||
      this->m_tmpSolverContactRollingFrictionConstraintPool.size() > 0) {
    return Base::solveSingleIteration(iteration, bodies, numBodies, manifolds, numManifolds, constraints,
                                      numConstraints, info, debugDrawer);
  }
  btScalar residual2 = 0;
  auto track = [&residual2](btScalar r) { residual2 = btMax(residual2, r * r); };

  // The joint rows, jointSweeps_ times: a robot's hinges carry its weight and its servos' torques through a
  // chain of bodies, which one Gauss-Seidel pass per iteration leaves far from converged.
  for (int sweep = 0; sweep < jointSweeps_; ++sweep) {
    for (int j = 0; j < this->m_tmpSolverNonContactConstraintPool.size(); ++j) {
      const btSolverConstraint& row =
          this->m_tmpSolverNonContactConstraintPool[this->m_orderNonContactConstraintPool[j]];
      if (iteration < row.m_overrideNumSolverIterations)
        track(solveVelocityRow<true>(this->m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                     this->m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
    }
  }
  if (iteration >= info.m_numIterations) return residual2;

  for (int j = 0; j < numConstraints; ++j) {
    btTypedConstraint* c = constraints[j];
    // Hinges keep btTypedConstraint's empty solveConstraintObsolete(); anything else gets its call.
    if (!c->isEnabled() || c->getConstraintType() == HINGE_CONSTRAINT_TYPE) continue;
    btSolverBody& a =
        this->m_tmpSolverBodyPool[this->getOrInitSolverBody(c->getRigidBodyA(), info.m_timeStep)];
    btSolverBody& b =
        this->m_tmpSolverBodyPool[this->getOrInitSolverBody(c->getRigidBodyB(), info.m_timeStep)];
    c->solveConstraintObsolete(a, b, info.m_timeStep);
  }
  for (int j = 0; j < this->m_tmpSolverContactConstraintPool.size(); ++j) {
    const btSolverConstraint& row = this->m_tmpSolverContactConstraintPool[this->m_orderTmpConstraintPool[j]];
    track(solveVelocityRow<false>(this->m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                  this->m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
  }
  for (int j = 0; j < this->m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
    btSolverConstraint& row =
        this->m_tmpSolverContactFrictionConstraintPool[this->m_orderFrictionConstraintPool[j]];
    const btScalar normal = this->m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (!(normal > 0)) continue;
    // Coulomb: the friction impulse is bounded by μ times the contact's current normal impulse.
    row.m_lowerLimit = -(row.m_friction * normal);
    row.m_upperLimit = row.m_friction * normal;
    track(solveVelocityRow<true>(this->m_tmpSolverBodyPool[row.m_solverBodyIdA],
                                 this->m_tmpSolverBodyPool[row.m_solverBodyIdB], row));
  }
  return residual2;
}

template <class Base>
void SweepingSolver<Base>::solveGroupCacheFriendlySplitImpulseIterations(
    btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds, int numManifolds,
    btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info,
    btIDebugDraw* debugDrawer) {
  for (int j = 0; j < this->m_tmpSolverContactConstraintPool.size(); ++j) {
    if (this->m_tmpSolverContactConstraintPool[j].m_rhsPenetration != 0) {
      Base::solveGroupCacheFriendlySplitImpulseIterations(bodies, numBodies, manifolds, numManifolds,
                                                          constraints, numConstraints, info, debugDrawer);
      return;
    }
  }
}

template class SweepingSolver<btSequentialImpulseConstraintSolver>;
template class SweepingSolver<btMLCPSolver>;

}  // namespace recolab::sim::detail
