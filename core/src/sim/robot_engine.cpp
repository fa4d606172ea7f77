// SPDX-License-Identifier: GPL-3.0-or-later
#include "robot_engine.hpp"

#include <LinearMath/btMatrix3x3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "bullet_math.hpp"
#include "dense_kernels.hpp"
#include "engine_lanes.hpp"
#include "hinge_system.hpp"
#include "robot_contacts.hpp"
#include "row_lcp.hpp"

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

struct RobotEngine::Impl {
  EngineParams params;

  std::vector<Body> bodies;
  std::vector<Joint> joints;
  Contacts contacts{bodies, params};  // after `bodies` and `params`

  // Solver scratch (sized once, reused).
  std::vector<Row> jointRows, contactRows, frictionRows;
  // A hinge's rows (consecutive rows on the same two bodies) as one group: Gauss-Seidel over them in order,
  // with each row's velocity error after the earlier rows' impulses obtained from their couplings instead of
  // from the updated body velocities. That is the same sequence of updates (to rounding), but the rows' dot
  // products no longer wait on each other: see solveGroup().
  static constexpr int kMaxGroup = 6;  // rows of a powered hinge
  struct RowGroup {
    int first = 0, count = 0;
    int a = 0, b = 0;
    bool single = false;                        // side B is fixed
    float coupling[kMaxGroup][kMaxGroup] = {};  // [i][k], k < i: J_i·M⁻¹J_kᵀ / (J_i M⁻¹ J_iᵀ)
  };
  std::vector<RowGroup> jointGroups;
  std::vector<int> hingeFirst;  // each hinge's first row in jointRows (this step)
  std::vector<int> motorRows;   // the motor rows in jointRows (this step)
  std::vector<int> motorHinge;  // the hinge of each

  // Appends the group of rows[first, first + count) (all on the same two bodies).
  void addGroup(std::vector<RowGroup>& groups, const std::vector<Row>& rows, int first, int count) {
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
  // The hinges' pivot and axis rows as one system, factorised once per step (hinge_system.hpp).
  static constexpr int kPivotRows = HingeSystem::kRows;
  HingeSystem direct;

  // Solves every hinge's pivot and axis rows exactly for the current velocity changes `v` and applies the
  // impulses.
  void solveJointsDirect(DeltaV* v) {
    double* x = direct.x.data();
    direct.residuals(jointRows.data(), v, x, 1);
    direct.substitute(x);
    direct.applyImpulses(jointRows.data(), x, v);
  }

  // The motors on the jointed robot (direct joint solver): a motor's impulse also moves the hinge rows'
  // impulses so that every hinge keeps holding, so its effective mass is that of the articulated robot,
  // J_m (M⁻¹ − M⁻¹Jᵀ A⁻¹ J M⁻¹) J_mᵀ, and a unit impulse changes every body's velocity (its response, w_m).
  // Gauss-Seidel on these rows converges the servos without disturbing the hinges.
  struct Motor {
    int row = 0;
    double mass = 0;  // 1 / (J_m · w_m)
  };
  std::vector<Motor> motors;
  std::vector<DeltaV> motorResponse;  // motors × (bodies + fixed)

  // The response w of row `mr` on the articulated robot: every body's velocity change for a unit impulse on
  // the row, the hinges' reactions included, M⁻¹J_mᵀ − M⁻¹Jᵀ A⁻¹ J M⁻¹J_mᵀ. `hinges`: the positions of the
  // hinges sharing a body with the row (the only ones with a share of J M⁻¹ J_mᵀ); a list may repeat one.
  template <typename... Lists>
  void articulatedResponse(const Row& mr, DeltaV* w, const Lists&... hinges) {
    HingeSystem& d = direct;
    const int fixed = fixedBody();
    double* x = d.x.data();
    std::fill(d.x.begin(), d.x.end(), 0.0);
    auto share = [&](const std::vector<int>& list) {
      for (int p : list) {
        const Row* rp = jointRows.data() + d.first[static_cast<std::size_t>(p)];
        for (int i = 0; i < kPivotRows; ++i) x[p * kPivotRows + i] = HingeSystem::coupling(rp[i], mr, fixed);
      }
    };
    (share(hinges), ...);
    d.substitute(x);
    responseFromHinges(mr, w, [x](int p, int k) { return x[p * kPivotRows + k]; });
  }

  // w = M⁻¹J_mᵀ − M⁻¹Jᵀ x for row `mr`, with x(p, k) the solved hinge impulse of hinge p's row k. A hinge's
  // rows all act on its two bodies: their sums are kept in registers, added in row order.
  template <typename Solution>
  void responseFromHinges(const Row& mr, DeltaV* w, const Solution& x) {
    const HingeSystem& d = direct;
    const std::size_t stride = bodies.size() + 1;
    for (std::size_t b = 0; b < stride; ++b) w[b].lin = w[b].ang = zeroLane();
    w[mr.a].lin = add(w[mr.a].lin, mr.mLinA);
    w[mr.a].ang = add(w[mr.a].ang, mr.mAngA);
    w[mr.b].lin = add(w[mr.b].lin, mr.mLinB);
    w[mr.b].ang = add(w[mr.b].ang, mr.mAngB);
    for (int p = 0; p < d.n; ++p) {
      const Row* rp = jointRows.data() + d.first[static_cast<std::size_t>(p)];
      DeltaV& wa = w[rp[0].a];
      DeltaV& wb = w[rp[0].b];
      Lane la = wa.lin, aa = wa.ang, lb = wb.lin, ab = wb.ang;
      for (int k = 0; k < kPivotRows; ++k) {
        const double xi = x(p, k);
        if (xi == 0) continue;
        const Lane s = splat(-static_cast<float>(xi));
        const Row& r = rp[k];
        la = add(la, mul(r.mLinA, s));
        aa = add(aa, mul(r.mAngA, s));
        lb = add(lb, mul(r.mLinB, s));
        ab = add(ab, mul(r.mAngB, s));
      }
      wa.lin = la;
      wa.ang = aa;
      wb.lin = lb;
      wb.ang = ab;
    }
    w[fixedBody()].lin = w[fixedBody()].ang = zeroLane();
  }

  void prepareMotors() {
    HingeSystem& d = direct;
    const std::size_t stride = bodies.size() + 1;
    motors.clear();
    for (std::size_t m = 0; m < motorRows.size(); ++m) {
      const Row& mr = jointRows[static_cast<std::size_t>(motorRows[m])];
      DeltaV* w = motorResponse.data() + m * stride;
      articulatedResponse(
          mr, w, d.neighbours[static_cast<std::size_t>(d.position[static_cast<std::size_t>(motorHinge[m])])]);
      // J_m · w_m, with J_m restored from the stored (divided) Jacobian.
      const double k = static_cast<double>(dot4(mr.jLinA, mr.jAngA, mr.jLinB, mr.jAngB, w[mr.a], w[mr.b])) /
                       static_cast<double>(mr.jacDiagInv);
      motors.push_back({motorRows[m], k > 0 ? 1.0 / k : 0.0});
    }
  }

  bool solveMotorsDirect(DeltaV* v) {
    bool changed = false;
    const std::size_t stride = bodies.size() + 1;
    for (std::size_t m = 0; m < motors.size(); ++m) {
      Row& r = jointRows[static_cast<std::size_t>(motors[m].row)];
      const float dvRow = dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, v[r.a], v[r.b]);
      const float error = static_cast<float>(static_cast<double>(r.rhs - dvRow) /
                                             static_cast<double>(r.jacDiagInv) * motors[m].mass);
      const float delta = project<true>(r.applied, error, r.lower, r.upper);
      if (delta == 0) continue;
      changed = true;
      const Lane s = splat(delta);
      const DeltaV* w = motorResponse.data() + m * stride;
      for (std::size_t b = 0; b + 1 < stride; ++b) {
        v[b].lin = add(v[b].lin, mul(w[b].lin, s));
        v[b].ang = add(v[b].ang, mul(w[b].ang, s));
      }
    }
    return changed;
  }

  // The motor, contact and friction rows' LCP on the articulated robot (row_lcp.hpp).
  RowLcp art;

  void growArticulated(std::size_t m) {
    if (art.grow(m, bodies.size() + 1))
      direct.xs.resize(static_cast<std::size_t>(kPivotRows * direct.n) *
                       (static_cast<std::size_t>(art.stride) / 4 + 1));  // rows and y₀
  }

  // Every row's articulated response (as articulatedResponse() gives it, bit for bit) into art.response:
  // the hinges' shares of all rows as the columns of one right-hand side, one substitution for them all.
  // A motor row shares the hinges next to its own; a contact or friction row those on its bodies.
  void articulatedResponses(int m, int firstContact, DeltaV* v) {
    RowLcp& ar = art;
    HingeSystem& d = direct;
    const int n = d.n, fixed = fixedBody();
    const std::size_t stride = bodies.size() + 1;
    const std::size_t block = static_cast<std::size_t>(kPivotRows * n);
    double* x = d.xs.data()->lane;  // entry e of row i at x[4 (block (i / 4) + e) + i % 4]
    const auto at = [&](int i, int p, int k) -> double& {
      return x[4 * (block * static_cast<std::size_t>(i / 4) + static_cast<std::size_t>(p * kPivotRows + k)) +
               static_cast<std::size_t>(i % 4)];
    };
    // Column m: the hinges alone for `v` (solveJointsDirect's right-hand side).
    const std::size_t fours = static_cast<std::size_t>((m + 4) / 4);
    std::fill(x, x + 4 * fours * block, 0.0);
    d.residuals(jointRows.data(), v, &at(m, 0, 0), 4);
    for (int i = 0; i < m; ++i) {
      const Row& r = *ar.rows[static_cast<std::size_t>(i)];
      auto share = [&](const std::vector<int>& list) {
        for (int p : list) {
          const Row* rp = jointRows.data() + d.first[static_cast<std::size_t>(p)];
          for (int k = 0; k < kPivotRows; ++k) at(i, p, k) = HingeSystem::coupling(rp[k], r, fixed);
        }
      };
      if (i < firstContact) {
        share(d.neighbours[static_cast<std::size_t>(
            d.position[static_cast<std::size_t>(motorHinge[static_cast<std::size_t>(i)])])]);
      } else {
        if (r.a != fixed) share(d.bodyHinges[static_cast<std::size_t>(r.a)]);
        if (r.b != fixed) share(d.bodyHinges[static_cast<std::size_t>(r.b)]);
      }
    }
    // GCC's vector types may alias their elements.
    const HingeFactor factor{n, &d.below, d.blocks.data(), d.blockOf.data()};
    substituteQuads(reinterpret_cast<Quad*>(d.xs.data()), static_cast<int>(fours), factor);
    for (std::size_t e = 0; e < block; ++e) d.x[e] = (&at(m, 0, 0))[4 * e];
    d.applyImpulses(jointRows.data(), d.x.data(), v);
    for (int i = 0; i < m; ++i)
      responseFromHinges(*ar.rows[static_cast<std::size_t>(i)],
                         ar.response.data() + static_cast<std::size_t>(i) * stride,
                         [&at, i](int p, int k) { return at(i, p, k); });
  }

  // One step's motor, contact and friction rows on the articulated robot (the hinges' rows and factorisation
  // ready, `v` all zero): solves the hinges alone, then the rows on S, then applies the rows' impulses and
  // solves the hinges again for them.
  void solveArticulated(DeltaV* v) {
    RowLcp& ar = art;
    const std::size_t stride = bodies.size() + 1;
    ar.rows.clear();
    for (int r : motorRows) ar.rows.push_back(&jointRows[static_cast<std::size_t>(r)]);
    const int firstContact = static_cast<int>(ar.rows.size());
    for (Row& r : contactRows) ar.rows.push_back(&r);
    const int firstFriction = static_cast<int>(ar.rows.size());
    for (Row& r : frictionRows) ar.rows.push_back(&r);
    const int m = static_cast<int>(ar.rows.size());
    growArticulated(static_cast<std::size_t>(m));
    const int ms = ar.stride;

    articulatedResponses(m, firstContact, v);  // and the hinges alone: y₀
    for (int i = 0; i < m; ++i) {
      const Row& r = *ar.rows[static_cast<std::size_t>(i)];
      // Rows are stored divided by their free effective mass K = 1/jacDiagInv: J·x = K (jStored·x).
      const float k = r.jacDiagInv > 0 ? 1.0f / r.jacDiagInv : 0.0f;
      ar.y[static_cast<std::size_t>(i)] = k * dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, v[r.a], v[r.b]);
      ar.target[static_cast<std::size_t>(i)] = k * r.rhs;
      ar.cfm[static_cast<std::size_t>(i)] = r.softGamma * k;
      ar.normal[static_cast<std::size_t>(i)] = i >= firstFriction ? firstContact + r.contact : -1;
      ar.lambda[static_cast<std::size_t>(i)] = i >= firstContact && i < firstFriction ? r.applied : 0.0f;
    }
    for (int i = 0; i < m; ++i) {
      const Row& r = *ar.rows[static_cast<std::size_t>(i)];
      const float k = r.jacDiagInv > 0 ? 1.0f / r.jacDiagInv : 0.0f;
      float* si = ar.s.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(ms);
      // Four columns at a time: their dot products summed lane by lane after a transpose, in hsum()'s order
      // ((x0 + x2) + (x1 + x3)), so each is bit for bit dot4()'s.
      int j = 0;
      for (; j + 4 <= i + 1; j += 4) {
        __m128 d[4];
        for (int u = 0; u < 4; ++u) {
          const DeltaV* w = ar.response.data() + static_cast<std::size_t>(j + u) * stride;
          d[u] = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r.jLinA, w[r.a].lin), _mm_mul_ps(r.jAngA, w[r.a].ang)),
                            _mm_add_ps(_mm_mul_ps(r.jLinB, w[r.b].lin), _mm_mul_ps(r.jAngB, w[r.b].ang)));
        }
        _MM_TRANSPOSE4_PS(d[0], d[1], d[2], d[3]);
        alignas(16) float out[4];
        _mm_store_ps(out,
                     _mm_mul_ps(_mm_set1_ps(k), _mm_add_ps(_mm_add_ps(d[0], d[2]), _mm_add_ps(d[1], d[3]))));
        for (int u = 0; u < 4; ++u) {
          si[j + u] = out[u];
          ar.s[static_cast<std::size_t>(j + u) * static_cast<std::size_t>(ms) + static_cast<std::size_t>(i)] =
              out[u];
        }
      }
      for (; j <= i; ++j) {
        const DeltaV* w = ar.response.data() + static_cast<std::size_t>(j) * stride;
        const float sij = k * dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, w[r.a], w[r.b]);
        si[j] = sij;
        ar.s[static_cast<std::size_t>(j) * static_cast<std::size_t>(ms) + static_cast<std::size_t>(i)] = sij;
      }
    }
    // Warm start: the contacts' impulses of the last step.
    for (int j = firstContact; j < firstFriction; ++j) {
      const float l = ar.lambda[static_cast<std::size_t>(j)];
      if (l == 0) continue;
      const float* sj = ar.s.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(ms);
      for (int i = 0; i < m; ++i) ar.y[static_cast<std::size_t>(i)] += sj[i] * l;
    }
    if (!params.odeFriction || firstFriction == m) {
      solveRows(m, firstFriction);
      finishArticulated(v, m);
      return;
    }
    // ODE's friction bounds (its Dantzig solver, which RoboGen's dWorldStep uses, puts the friction rows
    // last and, on reaching the first of them, fixes every friction row's bounds at ±μ times its contact's
    // normal impulse of that moment): the motors and normals are solved first with every friction impulse
    // zero, then all rows with the friction rows' bounds fixed from those normals.
    std::copy(ar.y.begin(), ar.y.begin() + m, ar.y0.begin());
    for (int j = firstContact; j < firstFriction; ++j) {  // undo the warm start for the friction rows' y₀
      const float l = ar.lambda[static_cast<std::size_t>(j)];
      if (l == 0) continue;
      const float* sj = ar.s.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(ms);
      for (int i = firstFriction; i < m; ++i) ar.y0[static_cast<std::size_t>(i)] -= sj[i] * l;
    }
    solveRows(firstFriction, firstFriction);
    for (int i = firstFriction; i < m; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const float n = ar.lambda[static_cast<std::size_t>(ar.normal[k])];
      ar.frictionBound[k] = n == 0 ? 0.0f : std::fabs(ar.rows[k]->friction * n);
      // The friction rows' velocities for the first stage's impulses.
      const float* si = ar.s.data() + k * static_cast<std::size_t>(ms);
      float y = ar.y0[k];
      for (int j = 0; j < firstFriction; ++j) y += si[j] * ar.lambda[static_cast<std::size_t>(j)];
      ar.y[k] = y;
    }
    ar.fixedFriction = true;
    solveRows(m, firstFriction);
    ar.fixedFriction = false;
    finishArticulated(v, m);
  }

  // The LCP of art's first m rows, from its current impulses: a few Gauss-Seidel sweeps find which rows are
  // at a bound; block principal pivoting then solves the LCP exactly (it settles in 77-91 % of the steps of
  // RoboGen's starfish, wheg car and rotator robot); Gauss-Seidel sweeps finish a step whose pivoting does
  // not settle in kArticulatedPivots rounds or whose solve is not accurate.
  void solveRows(int m, int firstFriction) {
    RowLcp& ar = art;
    int it = 0;
    for (; it < std::min(kArticulatedSweeps, params.iterations); ++it)
      if (art.sweep(m, firstFriction) < kArticulatedTolerance) return;
    // Pivoting either finds the exact solution or Gauss-Seidel goes on from the better of where it was and
    // where pivoting stopped (clamped to the bounds), by the rows' largest projected velocity error.
    std::copy(ar.lambda.begin(), ar.lambda.begin() + m, ar.savedLambda.begin());
    std::copy(ar.y.begin(), ar.y.begin() + m, ar.savedY.begin());
    const float before = art.projectedError(m, firstFriction);
    if (art.pivot(m, firstFriction)) return;
    art.clampToBounds(m, firstFriction);
    if (!(art.projectedError(m, firstFriction) < before)) {
      std::copy(ar.savedLambda.begin(), ar.savedLambda.begin() + m, ar.lambda.begin());
      std::copy(ar.savedY.begin(), ar.savedY.begin() + m, ar.y.begin());
    }
    for (; it < params.iterations; ++it)
      if (art.sweep(m, firstFriction) < kArticulatedTolerance) break;
  }

  void finishArticulated(DeltaV* v, int m) {
    RowLcp& ar = art;
    const int fixed = fixedBody();
    // The impulses on the free bodies, then the hinges solved again: every body ends at y₀ + S λ.
    for (int i = 0; i < m; ++i) {
      Row& r = *ar.rows[static_cast<std::size_t>(i)];
      const float l = ar.lambda[static_cast<std::size_t>(i)];
      r.applied = l;
      if (l == 0) continue;
      addScaled(v[r.a].lin, r.mLinA, l);
      addScaled(v[r.a].ang, r.mAngA, l);
      if (r.b != fixed) {
        addScaled(v[r.b].lin, r.mLinB, l);
        addScaled(v[r.b].ang, r.mAngB, l);
      }
    }
    v[fixed].lin = v[fixed].ang = zeroLane();
    solveJointsDirect(v);
  }

  std::vector<Point*> contactPoints;  // the point behind each contact row
  std::vector<DeltaV> dv, push;       // bodies, then the fixed body

  Impl(const RobotModel& model, const std::vector<RayBox>& arena, const btTransform& startFrame,
       const EngineParams& p)
      : params(p) {
    const btVector3 g(0, 0, -p.gravity);
    for (const auto& mb : model.bodies) {
      Body b;
      b.start = startFrame * bt(mb.pose);
      b.pose = b.start;
      const btScalar mass = static_cast<btScalar>(mb.mass);
      b.invMass = btScalar(1) / mass;
      b.inertia = bt(mb.inertia);
      for (int i = 0; i < 3; ++i) b.invInertia[i] = b.inertia[i] != 0 ? btScalar(1) / b.inertia[i] : 0;
      b.gravityForce = g * (btScalar(1) / b.invMass);
      bodies.push_back(b);
      for (const auto& box : mb.boxes) {
        auto x = std::make_unique<Box>(bt(box.halfExtents), box.cylinder);
        x->body = static_cast<int>(bodies.size()) - 1;
        x->part = box.part;
        x->setLocal(bt(box.pose));
        x->radius = x->half.length();
        contacts.boxes.push_back(std::move(x));
      }
    }
    for (const auto& j : model.joints) {
      Joint joint;
      joint.a = j.bodyA;
      joint.b = j.bodyB;
      joint.frameA = bt(j.frameA);
      joint.frameB = bt(j.frameB);
      joints.push_back(joint);
    }
    if (p.directJoints) direct.analyse(joints, static_cast<int>(model.bodies.size()));
    for (const auto& s : arena) {
      auto x = std::make_unique<ArenaBox>(bt(s.halfExtents));
      x->pose = bt(s);
      boxAabb(x->pose, x->half, x->aabbMin, x->aabbMax);
      contacts.arenaBoxes.push_back(std::move(x));
    }
    // Bounding spheres and box ranges of the bodies.
    const auto& boxes = contacts.boxes;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      Body& b = bodies[static_cast<std::size_t>(boxes[i]->body)];
      if (b.boxCount == 0) b.firstBox = static_cast<int>(i);
      ++b.boxCount;
      b.radius = btMax(b.radius, boxes[i]->local.getOrigin().length() + boxes[i]->half.length());
    }
    // Breaking thresholds: Bullet's relative one, a fraction of the radius of the body's bounding sphere
    // (about the centre of its local bounding box) plus that centre's distance from the centre of mass.
    for (Body& b : bodies) {
      btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi = -lo;
      for (int i = b.firstBox; i < b.firstBox + b.boxCount; ++i) {
        btVector3 bl, bh;
        boxAabb(boxes[static_cast<std::size_t>(i)]->local, boxes[static_cast<std::size_t>(i)]->half, bl, bh);
        lo.setMin(bl);
        hi.setMax(bh);
      }
      const btVector3 centre = (lo + hi) * btScalar(0.5);
      b.threshold = p.breakingFactor * ((hi - lo).length() * btScalar(0.5) + centre.length());
    }
    contacts.build(joints);
    const std::size_t fixed = bodies.size() + 1;
    dv.resize(fixed);
    push.resize(fixed);
    // Every buffer at its largest now, so a step never allocates.
    const std::size_t manifolds = contacts.floorManifolds.size() + contacts.pairManifolds.size();
    contacts.active.reserve(manifolds);
    jointRows.reserve(6 * joints.size());
    jointGroups.reserve(joints.size());
    hingeFirst.resize(joints.size());
    motorRows.reserve(joints.size());
    motorHinge.reserve(joints.size());
    motors.reserve(joints.size());
    motorResponse.resize(joints.size() * (bodies.size() + 1));
    if (p.articulatedRows) growArticulated(joints.size() + 3 * 4 * kMaxPoints);
    contactRows.reserve(kMaxPoints * manifolds);
    contactPoints.reserve(kMaxPoints * manifolds);
    frictionRows.reserve(2 * kMaxPoints * manifolds);
    bodyLanes.reserve(bodies.size());
    reset();
  }

  void updateInertia(Body& b) {
    b.invInertiaWorld = b.pose.getBasis().scaled(b.invInertia) * b.pose.getBasis().transpose();
  }

  void reset() {
    for (Body& b : bodies) {
      b.pose = b.start;
      b.orientation = b.start.getRotation();
      b.v.setZero();
      b.w.setZero();
      updateInertia(b);
    }
    for (Joint& j : joints) {
      j.motor = false;
      j.velocity = 0;
      j.maxImpulse = 0;
    }
    contacts.reset();
  }

  // ---- solver ----------------------------------------------------------------------------------------

  int fixedBody() const { return static_cast<int>(bodies.size()); }

  // The implicit gyroscopic impulse of a body for this step (Bullet's computeGyroscopicImpulseImplicit_Body):
  // one Newton step on Euler's equation in the body frame.
  btVector3 gyroscopic(const Body& b, btScalar dt) const {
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

  // Per-step body state in SSE form for building rows.
  struct alignas(16) BodyLanes {
    Lane pos, vExt, w, wExt;  // centre of mass; linear velocity with, angular without and with this step's
                              // external impulses
    Lane inv0, inv1, inv2;    // columns of the world inverse inertia
    float invMass = 0;
  };
  std::vector<BodyLanes> bodyLanes;

  void prepareBodies() {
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

  static Lane inertiaTimes(const BodyLanes& b, Lane x) {
    return add(add(mul(b.inv0, splatX(x)), mul(b.inv1, splatY(x))), mul(b.inv2, splatZ(x)));
  }

  // A row between bodies a and b (−1: fixed) with Jacobian (linA, angA, linB, angB): its M⁻¹Jᵀ, effective
  // mass and the relative velocity J·(v + external) it starts from (`torqueExt` false: angular velocity
  // without the external torque impulse, as Bullet's friction rows have it). Returns that velocity; the
  // Jacobian is left undivided (normalise() divides it once rhs is set).
  // `kLinear` false: the row has no linear part (linA and linB are zero), as a hinge's angular rows.
  template <bool kLinear = true>
  float setRow(Row& row, int a, int b, Lane linA, Lane angA, Lane linB, Lane angB, bool torqueExt) const {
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
  void hingeRows(const Joint& j) {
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
  void addContactRows(const Manifold& m, Point& pt) {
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

  // One Gauss-Seidel pass over a group's rows (see RowGroup): all velocity errors from the velocities
  // before the pass, corrected row by row with the couplings to the impulses already applied in it, then
  // the pass's impulses applied to both bodies at once.
  bool solveGroup(const RowGroup& g, std::vector<Row>& all, DeltaV* v) {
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

  void step() {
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

  void integrateBodies(bool split) {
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

  float hingeAngle(int j) const {
    const Joint& joint = joints[static_cast<std::size_t>(j)];
    const btMatrix3x3& ra = bodies[static_cast<std::size_t>(joint.a)].pose.getBasis();
    const btMatrix3x3& rb = bodies[static_cast<std::size_t>(joint.b)].pose.getBasis();
    const btVector3 ref0 = ra * joint.frameA.getBasis().getColumn(0);
    const btVector3 ref1 = ra * joint.frameA.getBasis().getColumn(1);
    const btVector3 swing = rb * joint.frameB.getBasis().getColumn(1);
    return btAtan2(swing.dot(ref0), swing.dot(ref1));
  }
};

RobotEngine::RobotEngine(const RobotModel& model, const std::vector<RayBox>& statics,
                         const btTransform& start, const EngineParams& params)
    : impl_(std::make_unique<Impl>(model, statics, start, params)) {}
RobotEngine::~RobotEngine() = default;

void RobotEngine::reset() {
  impl_->reset();
}
void RobotEngine::step() {
  impl_->step();
}
void RobotEngine::setMotor(int j, bool on, float velocity, float maxImpulse) {
  auto& joint = impl_->joints[static_cast<std::size_t>(j)];
  joint.motor = on;
  joint.velocity = velocity;
  joint.maxImpulse = maxImpulse;
}
int RobotEngine::bodyCount() const {
  return static_cast<int>(impl_->bodies.size());
}
const btTransform& RobotEngine::pose(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].pose;
}
const btVector3& RobotEngine::linearVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].v;
}
const btVector3& RobotEngine::angularVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].w;
}
float RobotEngine::hingeAngle(int j) const {
  return impl_->hingeAngle(j);
}
void RobotEngine::hingePivots(int j, btVector3& onA, btVector3& onB) const {
  const auto& joint = impl_->joints[static_cast<std::size_t>(j)];
  onA = impl_->bodies[static_cast<std::size_t>(joint.a)].pose * joint.frameA.getOrigin();
  onB = impl_->bodies[static_cast<std::size_t>(joint.b)].pose * joint.frameB.getOrigin();
}
int RobotEngine::contactCount() const {
  return static_cast<int>(impl_->contactRows.size());
}

}  // namespace recolab::sim::detail
