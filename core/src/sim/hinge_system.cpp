// SPDX-License-Identifier: GPL-3.0-or-later
#include "hinge_system.hpp"

#include <cmath>

namespace recolab::sim::detail {

using namespace lanes;

bool HingeSystem::factorise(const Row* rows, int fixed) {
  HingeSystem& d = *this;
  const int n = d.n;
  for (int p = 0; p < n; ++p) {
    const Row* rp = rows + d.first[static_cast<std::size_t>(p)];
    for (int i = 0; i < kRows; ++i)
      if (!(rp[i].jacDiagInv > 0)) return false;
    // coupling() for every pair of the two hinges' rows, which share the same bodies (couplings(): which
    // sides meet is decided once). Of a diagonal block only the lower triangle is used.
    auto fill = [&](int q, double* out, bool lowerOnly) {
      const Row* rq = rows + d.first[static_cast<std::size_t>(q)];
      for (int k = 0; k < kRows; ++k) {
        const int from = lowerOnly ? k : 0;
        couplings(rq + from, rp[k], fixed, out + from * kRows + k, kRows, kRows - from);
      }
    };
    fill(p, d.block(p, p), true);
    for (int q : d.below[static_cast<std::size_t>(p)]) fill(q, d.block(q, p), false);
  }
  // Right-looking block Cholesky.
  for (int p = 0; p < n; ++p) {
    double* l = d.block(p, p);
    for (int c = 0; c < kRows; ++c) {
      double s = l[c * kRows + c];
      for (int k = 0; k < c; ++k) s -= l[c * kRows + k] * l[c * kRows + k];
      if (!(s > 0)) return false;
      const double root = std::sqrt(s);
      l[c * kRows + c] = root;
      for (int r = c + 1; r < kRows; ++r) {
        double t = l[r * kRows + c];
        for (int k = 0; k < c; ++k) t -= l[r * kRows + k] * l[c * kRows + k];
        l[r * kRows + c] = t / root;
      }
    }
    const auto& list = d.below[static_cast<std::size_t>(p)];
    // L(q, p) = A(q, p) L(p, p)⁻ᵀ: each row of A(q, p) forward-substituted through L(p, p).
    // Rows 0-1 and 2-3 in the two lanes of SSE2 doubles (the same operations as the scalar row 4 takes).
    for (int q : list) {
      double* a = d.block(q, p);
      for (int r = 0; r + 1 < kRows; r += 2) {
        double* a0 = a + r * kRows;
        double* a1 = a0 + kRows;
        __m128d done[kRows];
        for (int c = 0; c < kRows; ++c) {
          __m128d t = _mm_set_pd(a1[c], a0[c]);
          for (int k = 0; k < c; ++k) t = _mm_sub_pd(t, _mm_mul_pd(done[k], _mm_set1_pd(l[c * kRows + k])));
          done[c] = _mm_div_pd(t, _mm_set1_pd(l[c * kRows + c]));
        }
        for (int c = 0; c < kRows; ++c) {
          _mm_storel_pd(a0 + c, done[c]);
          _mm_storeh_pd(a1 + c, done[c]);
        }
      }
      for (int r = kRows - 1; r < kRows; ++r) {
        for (int c = 0; c < kRows; ++c) {
          double t = a[r * kRows + c];
          for (int k = 0; k < c; ++k) t -= a[r * kRows + k] * l[c * kRows + k];
          a[r * kRows + c] = t / l[c * kRows + c];
        }
      }
    }
    // A(q, r) −= L(q, p) L(r, p)ᵀ for q ≥ r both below p (the lower triangle of a diagonal block).
    for (std::size_t qi = 0; qi < list.size(); ++qi) {
      const double* lq = d.block(list[qi], p);
      for (std::size_t ri = 0; ri <= qi; ++ri) {
        const double* lr = d.block(list[ri], p);
        double* a = d.block(list[qi], list[ri]);
        for (int r = 0; r < kRows; ++r)
          for (int c = 0; c < (qi == ri ? r + 1 : kRows); ++c) {
            double t = 0;
            for (int k = 0; k < kRows; ++k) t += lq[r * kRows + k] * lr[c * kRows + k];
            a[r * kRows + c] -= t;
          }
      }
    }
  }
  return true;
}

void HingeSystem::residuals(const Row* rows, const DeltaV* v, double* x, int step) const {
  const HingeSystem& d = *this;
  for (int p = 0; p < d.n; ++p) {
    const Row* rp = rows + d.first[static_cast<std::size_t>(p)];
    for (int i = 0; i < kRows; ++i) {
      const Row& r = rp[i];
      const float dvRow = dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, v[r.a], v[r.b]);
      x[(p * kRows + i) * step] = static_cast<double>(r.rhs - dvRow) / static_cast<double>(r.jacDiagInv);
    }
  }
}

void HingeSystem::applyImpulses(Row* rows, const double* x, DeltaV* v) const {
  const HingeSystem& d = *this;
  const int n = d.n;
  for (int p = 0; p < n; ++p) {
    Row* rp = rows + d.first[static_cast<std::size_t>(p)];
    Lane la = zeroLane(), aa = zeroLane(), lb = zeroLane(), ab = zeroLane();
    for (int i = 0; i < kRows; ++i) {
      const float xi = static_cast<float>(x[p * kRows + i]);
      rp[i].applied += xi;
      const Lane s = splat(xi);
      la = add(la, mul(rp[i].mLinA, s));
      aa = add(aa, mul(rp[i].mAngA, s));
      lb = add(lb, mul(rp[i].mLinB, s));
      ab = add(ab, mul(rp[i].mAngB, s));
    }
    DeltaV& a = v[rp[0].a];
    DeltaV& b = v[rp[0].b];
    a.lin = add(a.lin, la);
    a.ang = add(a.ang, aa);
    b.lin = add(b.lin, lb);
    b.ang = add(b.ang, ab);
  }
}

void HingeSystem::substitute(double* x) const {
  const HingeSystem& d = *this;
  const int n = d.n;
  for (int p = 0; p < n; ++p) {
    const double* l = d.block(p, p);
    double* xp = x + p * kRows;
    for (int r = 0; r < kRows; ++r) {
      double t = xp[r];
      for (int k = 0; k < r; ++k) t -= l[r * kRows + k] * xp[k];
      xp[r] = t / l[r * kRows + r];
    }
    for (int q : d.below[static_cast<std::size_t>(p)]) {
      const double* lq = d.block(q, p);
      double* xq = x + q * kRows;
      for (int r = 0; r < kRows; ++r) {
        double t = 0;
        for (int k = 0; k < kRows; ++k) t += lq[r * kRows + k] * xp[k];
        xq[r] -= t;
      }
    }
  }
  for (int p = n - 1; p >= 0; --p) {
    double* xp = x + p * kRows;
    for (int q : d.below[static_cast<std::size_t>(p)]) {
      const double* lq = d.block(q, p);
      const double* xq = x + q * kRows;
      for (int k = 0; k < kRows; ++k) {
        double t = 0;
        for (int r = 0; r < kRows; ++r) t += lq[r * kRows + k] * xq[r];
        xp[k] -= t;
      }
    }
    const double* l = d.block(p, p);
    for (int r = kRows - 1; r >= 0; --r) {
      double t = xp[r];
      for (int k = r + 1; k < kRows; ++k) t -= l[k * kRows + r] * xp[k];
      xp[r] = t / l[r * kRows + r];
    }
  }
}

}  // namespace recolab::sim::detail
