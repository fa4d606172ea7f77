// SPDX-License-Identifier: GPL-3.0-or-later
// RobotEngine's rows on the articulated robot (robot_engine_impl.hpp): with the hinges' rows factorised
// (hinge_system.hpp), every servo, contact and friction row's response, the hinges' reactions included,
// worked out through that factor (dense_kernels.hpp, four rows at a time), their couplings S (the Schur
// complement of the hinge system) and their LCP on S (row_lcp.hpp), with ODE's friction bounds (physics
// revision 6 on); and the servos of the direct hinge solve, Gauss-Seidel on their articulated responses
// (revision 5).
#include <algorithm>
#include <cmath>

#include "dense_kernels.hpp"
#include "robot_engine_impl.hpp"

namespace recolab::sim::detail {

using namespace lanes;

// The response w of row `mr` on the articulated robot: every body's velocity change for a unit impulse on
// the row, the hinges' reactions included, M⁻¹J_mᵀ − M⁻¹Jᵀ A⁻¹ J M⁻¹J_mᵀ. `hinges`: the positions of the
// hinges sharing a body with the row (the only ones with a share of J M⁻¹ J_mᵀ); a list may repeat one.
template <typename... Lists>
void RobotEngine::Impl::articulatedResponse(const Row& mr, DeltaV* w, const Lists&... hinges) {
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
void RobotEngine::Impl::responseFromHinges(const Row& mr, DeltaV* w, const Solution& x) {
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

void RobotEngine::Impl::prepareMotors() {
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

bool RobotEngine::Impl::solveMotorsDirect(DeltaV* v) {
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

void RobotEngine::Impl::growArticulated(std::size_t m) {
  if (art.grow(m, bodies.size() + 1))
    direct.xs.resize(static_cast<std::size_t>(kPivotRows * direct.n) *
                     (static_cast<std::size_t>(art.stride) / 4 + 1));  // rows and y₀
}

// Every row's articulated response (as articulatedResponse() gives it, bit for bit) into art.response:
// the hinges' shares of all rows as the columns of one right-hand side, one substitution for them all.
// A motor row shares the hinges next to its own; a contact or friction row those on its bodies.
void RobotEngine::Impl::articulatedResponses(int m, int firstContact, DeltaV* v) {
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

// The rows' velocities y₀ (the hinges alone applied to `v`) and couplings S(i, j) = J_i · w_j from their
// responses w_j (physics revisions 6 to 10).
void RobotEngine::Impl::responseCouplings(int m, const DeltaV* v) {
  RowLcp& ar = art;
  const std::size_t stride = bodies.size() + 1;
  const int ms = ar.stride;
  for (int i = 0; i < m; ++i) {
    const Row& r = *ar.rows[static_cast<std::size_t>(i)];
    // Rows are stored divided by their free effective mass K = 1/jacDiagInv: J·x = K (jStored·x).
    const float k = r.jacDiagInv > 0 ? 1.0f / r.jacDiagInv : 0.0f;
    ar.y[static_cast<std::size_t>(i)] = k * dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, v[r.a], v[r.b]);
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
}

// The rows' couplings S = D − YᵀY into art.s and their velocities y₀ after the hinges alone are solved into
// art.y (physics revision 11). B(i): the couplings J_h M⁻¹J_iᵀ of row i to the hinges on its bodies; Y = L⁻¹B
// their forward solve through the hinge factor A = L Lᵀ, so that YᵀY = Bᵀ A⁻¹ B; D(i, j) = J_i M⁻¹J_jᵀ,
// non-zero only for rows sharing a free body. That is the S of J_i · w_j from every row's response, with
// half the substitution and no responses. The hinges alone for `v` would add the impulses A⁻¹r (r: the
// hinge rows' residuals) and change row i's velocity by B(i)ᵀA⁻¹r = Y(i) · z, z = L⁻¹r: z is solved as one
// more row (row m) beside the others, and `v` is left as it is (finishArticulated's hinge solve then takes
// the hinges' whole impulses at once).
void RobotEngine::Impl::schurCouplings(int m, const DeltaV* v) {
  RowLcp& ar = art;
  HingeSystem& d = direct;
  const int n = d.n, fixed = fixedBody();
  const auto ms = static_cast<std::size_t>(ar.stride);
  const std::size_t block = static_cast<std::size_t>(kPivotRows * n);
  double* x = d.xs.data()->lane;  // entry e of row i at x[4 (block (i / 4) + e) + i % 4]
  const auto at = [&](int i, int p, int k) -> double& {
    return x[4 * (block * static_cast<std::size_t>(i / 4) + static_cast<std::size_t>(p * kPivotRows + k)) +
             static_cast<std::size_t>(i % 4)];
  };
  const int fours = (m + 4) / 4;  // rows and z
  std::fill(x, x + 4 * static_cast<std::size_t>(fours) * block, 0.0);
  for (int i = 0; i < m; ++i) {
    const Row& r = *ar.rows[static_cast<std::size_t>(i)];
    for (const int body : {r.a, r.b}) {
      if (body == fixed) continue;
      for (int p : d.bodyHinges[static_cast<std::size_t>(body)]) {
        const Row* rp = jointRows.data() + d.first[static_cast<std::size_t>(p)];
        // A hinge between the row's two bodies (a servo's own) is on both lists: once is enough.
        if (body == r.b && r.a != fixed && (rp[0].a == r.a || rp[0].b == r.a)) continue;
        HingeSystem::couplings(rp, r, fixed, &at(i, p, 0), 4);
      }
    }
  }
  d.residuals(jointRows.data(), v, &at(m, 0, 0), 4);
  // GCC's vector types may alias their elements.
  const HingeFactor factor{n, &d.below, d.blocks.data(), d.blockOf.data()};
  forwardQuads(reinterpret_cast<Quad*>(d.xs.data()), fours, factor);
  const std::size_t gs = ms + 4;
  gramQuads(reinterpret_cast<const Quad*>(d.xs.data()), fours, static_cast<int>(block), ar.gram.data(),
            static_cast<int>(gs));
  const double* gz = ar.gram.data() + static_cast<std::size_t>(m) * gs;  // Y(i) · z
  // D(i, j) is non-zero where rows i and j share a free body. Each row's free bodies as bits (body b at
  // b % 64): rows whose bits do not meet share none; the others are checked body by body.
  std::uint64_t* bits = ar.bodyBits.data();
  for (int i = 0; i < m; ++i) {
    const Row& r = *ar.rows[static_cast<std::size_t>(i)];
    bits[i] = (r.a == fixed ? 0 : std::uint64_t{1} << (r.a % 64)) |
              (r.b == fixed ? 0 : std::uint64_t{1} << (r.b % 64));
  }
  for (int i = 0; i < m; ++i) {
    const Row& ri = *ar.rows[static_cast<std::size_t>(i)];
    // Rows are stored divided by their free effective mass K = 1/jacDiagInv: J·x = K (jStored·x).
    const double k = ri.jacDiagInv > 0 ? 1.0 / static_cast<double>(ri.jacDiagInv) : 0.0;
    ar.y[static_cast<std::size_t>(i)] = static_cast<float>(
        k * static_cast<double>(dot4(ri.jLinA, ri.jAngA, ri.jLinB, ri.jAngB, v[ri.a], v[ri.b])) + gz[i]);
    float* si = ar.s.data() + static_cast<std::size_t>(i) * ms;
    const double* gi = ar.gram.data() + static_cast<std::size_t>(i) * gs;
    for (int j = 0; j <= i; ++j) {
      double dij = 0.0;
      if (bits[i] & bits[j]) {
        const Row& rj = *ar.rows[static_cast<std::size_t>(j)];
        const bool shared = (ri.a != fixed && (ri.a == rj.a || ri.a == rj.b)) ||
                            (ri.b != fixed && (ri.b == rj.a || ri.b == rj.b));
        if (shared) dij = HingeSystem::coupling(ri, rj, fixed);
      }
      const auto sij = static_cast<float>(dij - gi[j]);
      si[j] = sij;
      ar.s[static_cast<std::size_t>(j) * ms + static_cast<std::size_t>(i)] = sij;
    }
  }
}

// One step's motor, contact and friction rows on the articulated robot (the hinges' rows and factorisation
// ready, `v` all zero): solves the hinges alone, then the rows on S, then applies the rows' impulses and
// solves the hinges again for them.
void RobotEngine::Impl::solveArticulated(DeltaV* v) {
  RowLcp& ar = art;
  ar.rows.clear();
  for (int r : motorRows) ar.rows.push_back(&jointRows[static_cast<std::size_t>(r)]);
  const int firstContact = static_cast<int>(ar.rows.size());
  for (Row& r : contactRows) ar.rows.push_back(&r);
  const int firstFriction = static_cast<int>(ar.rows.size());
  for (Row& r : frictionRows) ar.rows.push_back(&r);
  const int m = static_cast<int>(ar.rows.size());
  growArticulated(static_cast<std::size_t>(m));
  const int ms = ar.stride;

  if (params.schurRows) {
    schurCouplings(m, v);  // and y₀
  } else {
    articulatedResponses(m, firstContact, v);  // and the hinges alone
    responseCouplings(m, v);
  }
  for (int i = 0; i < m; ++i) {
    const Row& r = *ar.rows[static_cast<std::size_t>(i)];
    // Rows are stored divided by their free effective mass K = 1/jacDiagInv: J·x = K (jStored·x).
    const float k = r.jacDiagInv > 0 ? 1.0f / r.jacDiagInv : 0.0f;
    ar.target[static_cast<std::size_t>(i)] = k * r.rhs;
    ar.cfm[static_cast<std::size_t>(i)] = r.softGamma * k;
    ar.normal[static_cast<std::size_t>(i)] = i >= firstFriction ? firstContact + r.contact : -1;
    ar.lambda[static_cast<std::size_t>(i)] = i >= firstContact && i < firstFriction ? r.applied : 0.0f;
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
void RobotEngine::Impl::solveRows(int m, int firstFriction) {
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

void RobotEngine::Impl::finishArticulated(DeltaV* v, int m) {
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

}  // namespace recolab::sim::detail
