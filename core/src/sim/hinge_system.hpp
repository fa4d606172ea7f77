// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's hinge system (EngineParams::directJoints): its rows' couplings, their sparse block
// factorisation once per step, and the exact solve of the hinges for given velocity changes. Internal to
// core/src/sim.

#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "engine_lanes.hpp"

namespace recolab::sim::detail {

// The five pivot and axis rows of every hinge form
// one linear system A x = b, A = J M⁻¹ Jᵀ over all hinges, coupled wherever two hinges share a body. Its
// blocks (5 × 5, one per pair of hinges sharing a body) are factorised once per step, A = L Lᵀ, in an order
// that eliminates a hinge only after every hinge further from the root body: then the hinges still
// coupled to it all share one body, already coupled to each other, and L has no block that A has not
// (no fill-in; a body graph with loops would get its fill from the symbolic pass too). Each iteration
// then solves the rows exactly for the velocity changes the other rows have made so far.
struct HingeSystem {
  static constexpr int kRows = 5;            // a hinge's pivot (3) and axis (2) rows
  int n = 0;                                 // hinges
  std::vector<int> order;                    // position → hinge
  std::vector<std::vector<int>> below;       // position p → positions q > p with a block L(q, p), ascending
  std::vector<int> blockOf;                  // n × n: block index of (q, p), q ≥ p, or −1
  std::vector<std::vector<int>> neighbours;  // position → positions of the hinges sharing a body with it
  std::vector<int> position;                 // hinge → position
  std::vector<std::vector<int>> bodyHinges;  // body → positions of the hinges on it
  std::vector<std::array<double, kRows * kRows>> blocks;
  std::vector<int> first;  // position → its first row in jointRows (this step)
  std::vector<double> x;   // 5 n: right-hand side, then the solution
  // The articulated rows' right-hand sides in fours (rows 4k to 4k + 3 in the lanes of one 5 n block).
  struct alignas(32) Four {
    double lane[4];
  };
  std::vector<Four> xs;

  double* block(int q, int p) { return blocks[static_cast<std::size_t>(blockOf[q * n + p])].data(); }
  const double* block(int q, int p) const {
    return blocks[static_cast<std::size_t>(blockOf[q * n + p])].data();
  }

  template <typename Joint>
  void analyse(const std::vector<Joint>& joints, int bodyCount) {
    n = static_cast<int>(joints.size());
    // Depth of every body from body 0 over the hinges (breadth first).
    std::vector<int> depth(static_cast<std::size_t>(bodyCount), -1);
    depth[0] = 0;
    for (bool grew = true; grew;) {
      grew = false;
      for (const Joint& j : joints) {
        int& da = depth[static_cast<std::size_t>(j.a)];
        int& db = depth[static_cast<std::size_t>(j.b)];
        if (da >= 0 && db < 0) db = da + 1, grew = true;
        if (db >= 0 && da < 0) da = db + 1, grew = true;
      }
    }
    auto deeper = [&](int h) {
      const Joint& j = joints[static_cast<std::size_t>(h)];
      return std::max(depth[static_cast<std::size_t>(j.a)], depth[static_cast<std::size_t>(j.b)]);
    };
    order.resize(static_cast<std::size_t>(n));
    for (int h = 0; h < n; ++h) order[static_cast<std::size_t>(h)] = h;
    std::stable_sort(order.begin(), order.end(), [&](int l, int r) { return deeper(l) > deeper(r); });
    // Symbolic elimination: couplings of A, then the fill each elimination adds.
    std::vector<char> coupled(static_cast<std::size_t>(n * n), 0);
    for (int p = 0; p < n; ++p) {
      for (int q = 0; q < n; ++q) {
        const Joint& a = joints[static_cast<std::size_t>(order[static_cast<std::size_t>(p)])];
        const Joint& b = joints[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])];
        coupled[static_cast<std::size_t>(p * n + q)] =
            p == q || a.a == b.a || a.a == b.b || a.b == b.a || a.b == b.b;
      }
    }
    below.assign(static_cast<std::size_t>(n), {});
    for (int p = 0; p < n; ++p) {
      auto& list = below[static_cast<std::size_t>(p)];
      for (int q = p + 1; q < n; ++q)
        if (coupled[static_cast<std::size_t>(q * n + p)]) list.push_back(q);
      for (int q : list)
        for (int r : list) coupled[static_cast<std::size_t>(q * n + r)] = 1;
    }
    // The hinges each hinge shares a body with (itself included), before fill.
    neighbours.assign(static_cast<std::size_t>(n), {});
    for (int p = 0; p < n; ++p) {
      const Joint& a = joints[static_cast<std::size_t>(order[static_cast<std::size_t>(p)])];
      for (int q = 0; q < n; ++q) {
        const Joint& b = joints[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])];
        if (p == q || a.a == b.a || a.a == b.b || a.b == b.a || a.b == b.b)
          neighbours[static_cast<std::size_t>(p)].push_back(q);
      }
    }
    position.resize(static_cast<std::size_t>(n));
    for (int p = 0; p < n; ++p) position[static_cast<std::size_t>(order[static_cast<std::size_t>(p)])] = p;
    bodyHinges.assign(static_cast<std::size_t>(bodyCount), {});
    for (int p = 0; p < n; ++p) {
      const Joint& j = joints[static_cast<std::size_t>(order[static_cast<std::size_t>(p)])];
      bodyHinges[static_cast<std::size_t>(j.a)].push_back(p);
      bodyHinges[static_cast<std::size_t>(j.b)].push_back(p);
    }
    blockOf.assign(static_cast<std::size_t>(n * n), -1);
    int count = 0;
    for (int p = 0; p < n; ++p) {
      blockOf[static_cast<std::size_t>(p * n + p)] = count++;
      for (int q : below[static_cast<std::size_t>(p)]) blockOf[static_cast<std::size_t>(q * n + p)] = count++;
    }
    blocks.resize(static_cast<std::size_t>(count));
    first.resize(static_cast<std::size_t>(n));
    x.resize(static_cast<std::size_t>(kRows * n));
  }

  /// J_i · M⁻¹J_kᵀ over the bodies rows i and k share (rows are stored divided by their effective mass;
  /// `i`'s Jacobian is restored by dividing by its jacDiagInv). `fixed`: the index of the fixed body.
  static double coupling(const lanes::Row& i, const lanes::Row& k, int fixed) {
    double out = 0;
    couplings(&i, k, fixed, &out, 1, 1);
    return out;
  }
  /// coupling(rp[k], r, fixed) for `count` rows rp[0..count) of one hinge (which share their bodies: which
  /// sides meet is decided once), into out[k · step]; the same bits as that many calls of coupling().
  static void couplings(const lanes::Row* rp, const lanes::Row& r, int fixed, double* out, int step,
                        int count = kRows) {
    using namespace lanes;
    const Row& i0 = rp[0];
    const bool aa = i0.a != fixed && i0.a == r.a, ab = i0.a != fixed && i0.a == r.b;
    const bool ba = i0.b != fixed && i0.b == r.a, bb = i0.b != fixed && i0.b == r.b;
    auto dot = [&](const Row& i) __attribute__((always_inline)) {
      Lane sum = zeroLane();
      if (aa) sum = add(sum, add(mul(i.jLinA, r.mLinA), mul(i.jAngA, r.mAngA)));
      if (ab) sum = add(sum, add(mul(i.jLinA, r.mLinB), mul(i.jAngA, r.mAngB)));
      if (ba) sum = add(sum, add(mul(i.jLinB, r.mLinA), mul(i.jAngB, r.mAngA)));
      if (bb) sum = add(sum, add(mul(i.jLinB, r.mLinB), mul(i.jAngB, r.mAngB)));
      return sum;
    };
    int k = 0;
    // Two rows at a time: both horizontal sums (hsum()'s additions, in its order) and both divisions in
    // SSE2 lanes.
    for (; k + 1 < count; k += 2) {
      const Lane s0 = dot(rp[k]), s1 = dot(rp[k + 1]);
      const __m128 lo = _mm_unpacklo_ps(s0, s1), hi = _mm_unpackhi_ps(s0, s1);
      const __m128 pair = _mm_add_ps(lo, hi);
      const __m128 sums = _mm_add_ps(pair, _mm_movehl_ps(pair, pair));  // hsum(s0), hsum(s1)
      const __m128d q = _mm_div_pd(_mm_cvtps_pd(sums), _mm_set_pd(static_cast<double>(rp[k + 1].jacDiagInv),
                                                                  static_cast<double>(rp[k].jacDiagInv)));
      _mm_storel_pd(out + k * step, q);
      _mm_storeh_pd(out + (k + 1) * step, q);
    }
    for (; k < count; ++k)
      out[k * step] = static_cast<double>(hsum(dot(rp[k]))) / static_cast<double>(rp[k].jacDiagInv);
  }
  /// Builds and factorises A for this step's rows (`first` set; `rows`: the engine's hinge rows). False if
  /// a hinge's rows are degenerate (the step then falls back to Gauss-Seidel passes).
  bool factorise(const lanes::Row* rows, int fixed);
  /// x ← A⁻¹ x with the factorisation (L y = x, then Lᵀ x = y).
  void substitute(double* x) const;
  /// The hinge rows' right-hand side for the velocity changes `v`: row e's entry at x[e · step].
  void residuals(const lanes::Row* rows, const lanes::DeltaV* v, double* x, int step) const;
  /// The hinge impulses x (solved) added to the rows and applied to the bodies.
  void applyImpulses(lanes::Row* rows, const double* x, lanes::DeltaV* v) const;
};

}  // namespace recolab::sim::detail
