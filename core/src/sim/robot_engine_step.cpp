// SPDX-License-Identifier: GPL-3.0-or-later
// RobotEngine's step (robot_engine_impl.hpp): the external impulses (gravity, the implicit gyroscopic term),
// the contact points, every hinge, servo, contact and friction row set up from the bodies' state, then
// either the articulated solve (robot_engine_articulated.cpp, physics revision 6 on) or Bullet's
// formulation: split impulse for deep contacts and Gauss-Seidel iterations over the rows, the hinges in row
// groups or solved directly (revisions 1-5); last, the bodies integrated with the exponential map.
#include <LinearMath/btMatrix3x3.h>

#include <cmath>

#include "robot_engine_impl.hpp"

namespace recolab::sim::detail {

using namespace lanes;

namespace {

// Bullet's bound for a contact's normal impulse (its rows have no upper limit in effect).
constexpr float kContactImpulseLimit = 1e10f;
// Largest rotation per step (Bullet's ANGULAR_MOTION_THRESHOLD, a quarter turn of π/2).
constexpr float kAngularMotionThreshold = 0.25f * SIMD_PI;

// Orthonormal tangents of a unit normal (Bullet's btPlaneSpace1).
void planeSpace(const btVector3& n, btVector3& p, btVector3& q) {
  if (btFabs(n[2]) > SIMDSQRT12) {
    const btScalar a = n[1] * n[1] + n[2] * n[2];
    const btScalar k = btRecipSqrt(a);
    p.setValue(0, -n[2] * k, n[1] * k);
    q.setValue(a * k, -n[0] * p[2], n[0] * p[1]);
  } else {
    const btScalar a = n[0] * n[0] + n[1] * n[1];
    const btScalar k = btRecipSqrt(a);
    p.setValue(-n[1] * k, n[0] * k, 0);
    q.setValue(-n[2] * p[1], n[2] * p[0], a * k);
  }
}

// sin and cos of a half step's rotation angle, which the motion limit keeps within ±π/8: their Taylor
// series to x⁹ and x⁸ are exact to float precision there (remainders below 1e-8) and much cheaper than sinf
// and cosf.
inline btScalar sinHalf(btScalar x) {
  const btScalar x2 = x * x;
  return x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42 * (1 - x2 / 72))));
}
inline btScalar cosHalf(btScalar x) {
  const btScalar x2 = x * x;
  return 1 - x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30 * (1 - x2 / 56)));
}

// Moves a pose (origin `o`, orientation `q`) with velocities (v, w) for dt: the exponential map for the
// rotation, with Bullet's Taylor expansion for small angles and its limit on the rotation per step.
void integrate(btVector3& o, btQuaternion& q, const btVector3& v, const btVector3& w, btScalar dt) {
  o += v * dt;
  const btScalar angle2 = w.length2();
  btScalar angle = angle2 > SIMD_EPSILON ? btSqrt(angle2) : 0;
  if (angle * dt > kAngularMotionThreshold) angle = kAngularMotionThreshold / dt;
  const btVector3 axis =
      angle < btScalar(0.001)
          ? w * (btScalar(0.5) * dt - (dt * dt * dt) * btScalar(0.020833333333) * angle * angle)
          : w * (sinHalf(btScalar(0.5) * angle * dt) / angle);
  const btQuaternion dorn(axis.x(), axis.y(), axis.z(), cosHalf(angle * dt * btScalar(0.5)));
  q = dorn * q;
  q.safeNormalize();
}

}  // namespace

// The implicit gyroscopic impulse of a body for this step (Bullet's computeGyroscopicImpulseImplicit_Body):
// one Newton step on Euler's equation in the body frame.
btVector3 RobotEngine::Impl::gyroscopic(const Body& b, btScalar dt) const {
  const btMatrix3x3& r = b.pose.getBasis();
  const btVector3 wb = r.transpose() * b.w;
  const btMatrix3x3 ib(b.inertia.x(), 0, 0, 0, b.inertia.y(), 0, 0, 0, b.inertia.z());
  const btVector3 ibw = ib * wb;
  const btVector3 f = wb.cross(ibw) * dt;
  btMatrix3x3 skew0, skew1;
  wb.getSkewSymmetricMatrix(&skew0[0], &skew0[1], &skew0[2]);
  ibw.getSkewSymmetricMatrix(&skew1[0], &skew1[1], &skew1[2]);
  const btMatrix3x3 jac = ib + (skew0 * ib - skew1) * dt;
  const btVector3 wb2 = wb - jac.solve33(f);
  return r * wb2 - b.w;
}

void RobotEngine::Impl::prepareBodies() {
  bodyLanes.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    BodyLanes& l = bodyLanes[i];
    l.pos = lane(b.pose.getOrigin());
    l.vExt = lane(b.v + b.extLin);
    l.w = lane(b.w);
    l.wExt = lane(b.w + b.extAng);
    l.inv0 = lane(b.invInertiaWorld.getColumn(0));
    l.inv1 = lane(b.invInertiaWorld.getColumn(1));
    l.inv2 = lane(b.invInertiaWorld.getColumn(2));
    l.invMass = b.invMass;
  }
}

Lane RobotEngine::Impl::inertiaTimes(const BodyLanes& b, Lane x) {
  return add(add(mul(b.inv0, splatX(x)), mul(b.inv1, splatY(x))), mul(b.inv2, splatZ(x)));
}

// A row between bodies a and b (−1: fixed) with Jacobian (linA, angA, linB, angB): its M⁻¹Jᵀ, effective
// mass and the relative velocity J·(v + external) it starts from (`torqueExt` false: angular velocity
// without the external torque impulse, as Bullet's friction rows have it). Returns that velocity; the
// Jacobian is left undivided (normalise() divides it once rhs is set).
// `kLinear` false: the row has no linear part (linA and linB are zero), as a hinge's angular rows.
template <bool kLinear>
float RobotEngine::Impl::setRow(Row& row, int a, int b, Lane linA, Lane angA, Lane linB, Lane angB,
                                bool torqueExt) const {
  const int fixed = fixedBody();
  row.a = a >= 0 ? a : fixed;
  row.b = b >= 0 ? b : fixed;
  Lane k = zeroLane(), vel = zeroLane();
  // One side's part: its Jacobian and M⁻¹Jᵀ into the row, its share of J M⁻¹ Jᵀ and of J·v into k, vel.
  auto side = [&](int body, Lane lin, Lane ang, Lane& jLin, Lane& jAng, Lane& mLin, Lane& mAng)
      __attribute__((always_inline)) {
    if (body < 0) {
      jLin = jAng = mLin = mAng = zeroLane();
      return;
    }
    const BodyLanes& l = bodyLanes[static_cast<std::size_t>(body)];
    jLin = lin;
    jAng = ang;
    mAng = inertiaTimes(l, ang);
    k = add(k, mul(mAng, ang));
    vel = add(vel, mul(ang, torqueExt ? l.wExt : l.w));
    if (kLinear) {
      mLin = mul(lin, splat(l.invMass));
      k = add(k, mul(mLin, lin));
      vel = add(vel, mul(lin, l.vExt));
    } else {
      mLin = zeroLane();
    }
  };
  side(a, linA, angA, row.jLinA, row.jAngA, row.mLinA, row.mAngA);
  side(b, linB, angB, row.jLinB, row.jAngB, row.mLinB, row.mAngB);
  // Both horizontal sums at once: (k, vel) lane by lane.
  const __m128 lo = _mm_unpacklo_ps(k, vel), hi = _mm_unpackhi_ps(k, vel);  // k0 v0 k1 v1 | k2 v2 0 0
  const __m128 s = _mm_add_ps(lo, hi);                                      // k0+k2 v0+v2 k1 v1
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));                      // k, v
  const float diag = _mm_cvtss_f32(t);
  row.jacDiagInv = std::fabs(diag) > SIMD_EPSILON ? 1.0f / diag : 0.0f;
  return _mm_cvtss_f32(_mm_shuffle_ps(t, t, 0x55));
}

// A hinge's rows (Bullet's btHingeConstraint without limits): three keep the pivots together, two keep
// the axes aligned, and a powered hinge has a sixth, the motor, along the axis.
void RobotEngine::Impl::hingeRows(const Joint& j) {
  const Body& ba = bodies[static_cast<std::size_t>(j.a)];
  const Body& bb = bodies[static_cast<std::size_t>(j.b)];
  // The joint frames in the world: their origins and z axes (the hinge axis) are all that is needed.
  const btVector3 pivotA = ba.pose(j.frameA.getOrigin()), pivotB = bb.pose(j.frameB.getOrigin());
  const btVector3 ofs = pivotB - pivotA;
  const btScalar miA = ba.invMass, miB = bb.invMass;
  const btScalar miS = miA + miB;
  btScalar factA = miS > 0 ? miB / miS : btScalar(0.5);
  btScalar factB = btScalar(1) - factA;
  const btVector3 ax1A = ba.pose.getBasis() * j.frameA.getBasis().getColumn(2);
  const btVector3 ax1B = bb.pose.getBasis() * j.frameB.getBasis().getColumn(2);
  btVector3 ax1 = ax1A * factA + ax1B * factB;
  if (ax1.length2() < SIMD_EPSILON) {
    factA = 0;
    factB = 1;
    ax1 = ax1A * factA + ax1B * factB;
  }
  ax1.normalize();
  btVector3 relB = pivotB - bb.pose.getOrigin();
  const btVector3 projB = ax1 * relB.dot(ax1);
  const btVector3 orthoB = relB - projB;
  btVector3 relA = pivotA - ba.pose.getOrigin();
  const btVector3 projA = ax1 * relA.dot(ax1);
  const btVector3 orthoA = relA - projA;
  const btVector3 totalDist = projA - projB;
  relA = orthoA + totalDist * factA;
  relB = orthoB - totalDist * factB;
  btVector3 p = orthoB * factA + orthoA * factB;
  const btScalar len2 = p.length2();
  if (len2 > SIMD_EPSILON)
    p /= btSqrt(len2);
  else
    p = ba.pose.getBasis() * j.frameA.getBasis().getColumn(1);
  const btVector3 q = ax1.cross(p);
  const btScalar k = params.erp / params.timeStep;
  const btVector3 u = ax1A.cross(ax1B);

  // Inlined: called six times with constant arguments, the calls themselves were a tenth of a step.
  auto add = [&](bool linear, Lane linA, Lane angA, Lane linB, Lane angB, float error, float lower,
                 float upper) __attribute__((always_inline)) {
    Row& row = jointRows.emplace_back();
    const float relVel = linear ? setRow<true>(row, j.a, j.b, linA, angA, linB, angB, true)
                                : setRow<false>(row, j.a, j.b, linA, angA, linB, angB, true);
    row.rhs = (error - relVel) * row.jacDiagInv;
    row.lower = lower;
    row.upper = upper;
    row.applied = 0;
    normalise(row);
  };
  const float inf = SIMD_INFINITY;
  const Lane lp = lane(p), lq = lane(q), lax = lane(ax1), la = lane(relA), lb = lane(relB);
  const Lane zero = zeroLane();
  add(true, lp, cross(la, lp), neg(lp), neg(cross(lb, lp)), k * p.dot(ofs), -inf, inf);
  add(true, lq, cross(la, lq), neg(lq), neg(cross(lb, lq)), k * q.dot(ofs), -inf, inf);
  add(true, lax, cross(la, lax), neg(lax), neg(cross(lb, lax)), k * ax1.dot(ofs), -inf, inf);
  add(false, zero, lp, zero, neg(lp), k * u.dot(p), -inf, inf);
  add(false, zero, lq, zero, neg(lq), k * u.dot(q), -inf, inf);
  if (j.motor) add(false, zero, lax, zero, neg(lax), j.velocity, -j.maxImpulse, j.maxImpulse);
}

// A contact point's normal row and its two friction rows (Bullet's setupContactConstraint and
// setupFrictionConstraint, restitution zero).
void RobotEngine::Impl::addContactRows(const Manifold& m, Point& pt) {
  const int a = contacts.boxes[static_cast<std::size_t>(m.box)]->body;
  const int b = m.other >= 0 ? contacts.boxes[static_cast<std::size_t>(m.other)]->body : -1;
  const BodyLanes& la = bodyLanes[static_cast<std::size_t>(a)];
  const float invDt = 1.0f / params.timeStep;
  const Lane n = lane(pt.normal);
  const Lane r1 = sub(lane(pt.worldA), la.pos);
  const Lane r2 = b >= 0 ? sub(lane(pt.worldB), bodyLanes[static_cast<std::size_t>(b)].pos) : zeroLane();

  // Normal.
  const int index = static_cast<int>(contactRows.size());
  Row& row = contactRows.emplace_back();
  contactPoints.push_back(&pt);
  const Lane torqueA = cross(r1, n), torqueB = cross(r2, n);
  const float relVel = setRow(row, a, b, n, torqueA, neg(n), neg(torqueB), true);
  row.applied = pt.impulse * params.warmStart;
  const float penetration = pt.distance;
  float velocityError = -relVel, positionalError = 0;
  if (penetration > 0)
    velocityError -= penetration * invDt;
  else
    positionalError = -penetration * params.contactErp * invDt;
  if (params.robogenContacts && penetration <= 0) positionalError = -penetration * params.softErp * invDt;
  const float penetrationImpulse = positionalError * row.jacDiagInv;
  const float velocityImpulse = velocityError * row.jacDiagInv;
  if (params.robogenContacts || penetration > params.splitPenetration) {
    row.rhs = penetrationImpulse + velocityImpulse;
    row.rhsPenetration = 0;
  } else {
    row.rhs = velocityImpulse;
    row.rhsPenetration = penetrationImpulse;
  }
  row.appliedPush = 0;
  row.lower = 0;
  row.upper = kContactImpulseLimit;
  if (params.robogenContacts) soften(row, params.softCfm * invDt);
  normalise(row, b < 0);
  // Warm start: last step's impulse (scaled) is applied before the iterations.
  if (row.applied != 0) {
    DeltaV& da = dv[static_cast<std::size_t>(row.a)];
    addScaled(da.lin, row.mLinA, row.applied);
    addScaled(da.ang, row.mAngA, row.applied);
    if (b >= 0) {
      DeltaV& db = dv[static_cast<std::size_t>(row.b)];
      addScaled(db.lin, row.mLinB, row.applied);
      addScaled(db.ang, row.mAngB, row.applied);
    }
  }

  // Friction directions: along the sliding velocity if there is one, else any two tangents.
  Lane vel = add(la.vExt, cross(la.wExt, r1));
  if (b >= 0) {
    const BodyLanes& lb = bodyLanes[static_cast<std::size_t>(b)];
    vel = sub(vel, add(lb.vExt, cross(lb.wExt, r2)));
  }
  Lane dir1 = sub(vel, mul(n, splat(dot(n, vel)))), dir2;
  // RoboGen's friction pyramid (ODE's dContactApprox1 without a first friction direction) is fixed to the
  // contact's tangent basis, not turned to the sliding direction.
  const float lateral2 = params.robogenContacts ? 0.0f : dot(dir1, dir1);
  if (lateral2 > SIMD_EPSILON) {
    dir1 = mul(dir1, splat(1.0f / std::sqrt(lateral2)));
    dir2 = cross(dir1, n);
    dir2 = mul(dir2, splat(1.0f / std::sqrt(dot(dir2, dir2))));
  } else {
    btVector3 t1, t2;
    planeSpace(pt.normal, t1, t2);
    dir1 = lane(t1);
    dir2 = lane(t2);
  }
  for (const Lane d : {dir1, dir2}) {
    Row& f = frictionRows.emplace_back();
    const float v = setRow(f, a, b, d, cross(r1, d), neg(d), cross(r2, neg(d)), false);
    f.rhs = -v * f.jacDiagInv;
    f.friction = m.friction;
    f.lower = -m.friction;
    f.upper = m.friction;
    f.applied = 0;
    f.contact = index;
    if (params.robogenContacts) soften(f, params.slip * invDt);
    normalise(f, b < 0);
  }
}

// Appends the group of rows[first, first + count) (all on the same two bodies).
void RobotEngine::Impl::addGroup(std::vector<RowGroup>& groups, const std::vector<Row>& rows, int first,
                                 int count) {
  RowGroup& g = groups.emplace_back();
  g.first = first;
  g.count = count;
  const Row* r = rows.data() + first;
  g.a = r[0].a;
  g.b = r[0].b;
  g.single = g.b == fixedBody();
  for (int i = 1; i < count; ++i) {
    for (int k = 0; k < i; ++k) {
      g.coupling[i][k] = hsum(add(add(mul(r[i].jLinA, r[k].mLinA), mul(r[i].jAngA, r[k].mAngA)),
                                  add(mul(r[i].jLinB, r[k].mLinB), mul(r[i].jAngB, r[k].mAngB))));
    }
  }
}

// One Gauss-Seidel pass over a group's rows (see RowGroup): all velocity errors from the velocities
// before the pass, corrected row by row with the couplings to the impulses already applied in it, then
// the pass's impulses applied to both bodies at once.
bool RobotEngine::Impl::solveGroup(const RowGroup& g, std::vector<Row>& all, DeltaV* v) {
  DeltaV& a = v[g.a];
  DeltaV& b = v[g.b];
  Row* rows = all.data() + g.first;
  const int n = g.count;
  float dv[kMaxGroup], delta[kMaxGroup];
  for (int i = 0; i < n; ++i) {
    const Row& r = rows[i];
    dv[i] = g.single ? dot2(r.jLinA, r.jAngA, a) : dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, a, b);
  }
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    Row& r = rows[i];
    float current = dv[i];
    for (int k = 0; k < i; ++k) current += g.coupling[i][k] * delta[k];
    const float d = project<true>(r.applied, r.rhs - current, r.lower, r.upper);
    delta[i] = d;
    changed |= d != 0;
  }
  if (!changed) return false;
  Lane la = zeroLane(), aa = zeroLane(), lb = zeroLane(), ab = zeroLane();
  for (int i = 0; i < n; ++i) {
    const Lane d = splat(delta[i]);
    la = add(la, mul(rows[i].mLinA, d));
    aa = add(aa, mul(rows[i].mAngA, d));
    if (!g.single) {
      lb = add(lb, mul(rows[i].mLinB, d));
      ab = add(ab, mul(rows[i].mAngB, d));
    }
  }
  a.lin = add(a.lin, la);
  a.ang = add(a.ang, aa);
  if (!g.single) {
    b.lin = add(b.lin, lb);
    b.ang = add(b.ang, ab);
  }
  return true;
}

void RobotEngine::Impl::step() {
  const btScalar dt = params.timeStep;
  for (Body& b : bodies) {
    b.extLin = b.gravityForce * b.invMass * dt;
    b.extAng = gyroscopic(b, dt);
  }
  contacts.collide();

  prepareBodies();
  for (DeltaV& d : dv) d.lin = d.ang = zeroLane();
  jointRows.clear();
  contactRows.clear();
  frictionRows.clear();
  contactPoints.clear();
  jointGroups.clear();
  motorRows.clear();
  motorHinge.clear();
  for (std::size_t h = 0; h < joints.size(); ++h) {
    const int first = static_cast<int>(jointRows.size());
    hingeRows(joints[h]);
    hingeFirst[h] = first;
    if (joints[h].motor) {
      motorRows.push_back(first + kPivotRows);
      motorHinge.push_back(static_cast<int>(h));
    }
  }
  bool directStep = false;
  const bool articulated = params.articulatedRows && params.robogenContacts;
  if (params.directJoints && direct.n > 0) {
    for (int p = 0; p < direct.n; ++p)
      direct.first[static_cast<std::size_t>(p)] =
          hingeFirst[static_cast<std::size_t>(direct.order[static_cast<std::size_t>(p)])];
    directStep = direct.factorise(jointRows.data(), fixedBody());
    if (directStep && !articulated) prepareMotors();
  }
  // The swept hinges' row groups (also the fallback of a direct step whose factorisation failed).
  if (!directStep) {
    for (std::size_t h = 0; h < joints.size(); ++h) {
      const int first = hingeFirst[h];
      const int end = h + 1 < joints.size() ? hingeFirst[h + 1] : static_cast<int>(jointRows.size());
      addGroup(jointGroups, jointRows, first, end - first);
    }
  }
  for (Manifold* m : contacts.active) {
    for (int i = 0; i < m->count; ++i) addContactRows(*m, m->points[i]);
  }
  if (articulated && directStep) {
    // Warm starting is the articulated solver's own (addContactRows applied it to the free bodies).
    for (DeltaV& d : dv) d.lin = d.ang = zeroLane();
    solveArticulated(dv.data());
    for (std::size_t i = 0; i < contactRows.size(); ++i) contactPoints[i]->impulse = contactRows[i].applied;
    integrateBodies(false);
    return;
  }

  // Split impulse: deep contacts are pushed apart on a separate channel that moves the bodies without
  // adding velocity.
  bool split = false;
  for (const Row& r : contactRows) split |= r.rhsPenetration != 0;
  if (split) {
    for (DeltaV& d : push) d.lin = d.ang = zeroLane();
    for (int it = 0; it < params.iterations; ++it) {
      bool changed = false;
      for (Row& r : contactRows) {
        if (r.rhsPenetration != 0)
          changed |= solveAny<false>(r, push.data(), fixedBody(), r.rhsPenetration, r.appliedPush);
      }
      if (!changed) break;
    }
  }

  DeltaV* v = dv.data();
  for (int it = 0; it < params.iterations; ++it) {
    bool changed = false;
    // The hinge rows, jointSweeps times: hinges carry the robot's weight and its servos' torques through a
    // chain of bodies, which one Gauss-Seidel pass per iteration leaves far from converged
    // (docs/fidelity.md).
    if (directStep) {
      solveJointsDirect(v);
      changed = true;
      changed |= solveMotorsDirect(v);
    } else {
      for (int sweep = 0; sweep < params.jointSweeps; ++sweep) {
        for (const RowGroup& g : jointGroups) changed |= solveGroup(g, jointRows, v);
      }
    }
    // Contact and friction rows one by one: grouping them by box pair (as the hinges are) measured
    // slower, their groups being small and their friction rows often inactive.
    const int fixed = fixedBody();
    if (params.robogenContacts) {
      for (Row& r : contactRows) changed |= solveSoftAny<false>(r, v, fixed);
    } else {
      for (Row& r : contactRows) changed |= solveAny<false>(r, v, fixed, r.rhs, r.applied);
    }
    for (Row& r : frictionRows) {
      const float normal = contactRows[static_cast<std::size_t>(r.contact)].applied;
      if (!(normal > 0)) continue;
      // Coulomb: the friction impulse is bounded by μ times the contact's current normal impulse.
      r.lower = -(r.friction * normal);
      r.upper = r.friction * normal;
      changed |= params.robogenContacts ? solveSoftAny<true>(r, v, fixed)
                                        : solveAny<true>(r, v, fixed, r.rhs, r.applied);
    }
    if (!changed) break;  // Bullet stops when no row changed (its residual threshold is 0)
  }
  for (std::size_t i = 0; i < contactRows.size(); ++i) contactPoints[i]->impulse = contactRows[i].applied;
  integrateBodies(split);
}

void RobotEngine::Impl::integrateBodies(bool split) {
  const btScalar dt = params.timeStep;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    Body& b = bodies[i];
    b.v += vec(dv[i].lin) + b.extLin;
    b.w += vec(dv[i].ang) + b.extAng;
    if (split) {
      const btVector3 pl = vec(push[i].lin), pa = vec(push[i].ang);
      if (!pl.isZero() || !pa.isZero())
        integrate(b.pose.getOrigin(), b.orientation, pl, pa * params.splitTurnErp, dt);
    }
    integrate(b.pose.getOrigin(), b.orientation, b.v, b.w, dt);
    b.pose.getBasis().setRotation(b.orientation);
    updateInertia(b);
  }
}

}  // namespace recolab::sim::detail
