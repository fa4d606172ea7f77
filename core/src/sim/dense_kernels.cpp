// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_kernels.hpp"

#include <emmintrin.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace recolab::sim::detail {

bool useAvx() {
  static const bool avx = [] {
    const char* forced = std::getenv("RECOLAB_SIMD");
    return __builtin_cpu_supports("avx") && !(forced && std::strcmp(forced, "sse2") == 0);
  }();
  return avx;
}

namespace {

// L y = x, group by group. A hinge whose entries are zero in all four lanes is passed over: its updates would
// leave every entry as it is (a zero divided, zeros subtracted).
__attribute__((always_inline)) inline void forwardQuadsBody(Quad* x, int count, const HingeFactor& f) {
  constexpr int kRows = 5;
  const int n = f.n;
  for (int c = 0; c < count; ++c, x += kRows * n) {
    for (int p = 0; p < n; ++p) {
      Quad* xp = x + p * kRows;
      bool zero = true;
      for (int r = 0; r < kRows; ++r)
        for (int t = 0; t < 4; ++t) zero = zero && xp[r][t] == 0;
      if (zero) continue;
      const double* l = f.block(p, p);
      for (int r = 0; r < kRows; ++r) {
        Quad t = xp[r];
        for (int k = 0; k < r; ++k) t = t - l[r * kRows + k] * xp[k];
        xp[r] = t / l[r * kRows + r];
      }
      for (int q : (*f.below)[static_cast<std::size_t>(p)]) {
        const double* lq = f.block(q, p);
        Quad* xq = x + q * kRows;
        for (int r = 0; r < kRows; ++r) {
          Quad t = {0, 0, 0, 0};
          for (int k = 0; k < kRows; ++k) t = t + lq[r * kRows + k] * xp[k];
          xq[r] = xq[r] - t;
        }
      }
    }
  }
}

// Every lane takes exactly the operations RobotEngine::Impl::substitute() gives one right-hand side, in the
// same order (but for the zeros forwardQuadsBody passes over), so each result is bit for bit substitute()'s,
// whichever instructions carry the lanes.
__attribute__((always_inline)) inline void substituteQuadsBody(Quad* x, int count, const HingeFactor& f) {
  constexpr int kRows = 5;
  const int n = f.n;
  forwardQuadsBody(x, count, f);
  for (int c = 0; c < count; ++c, x += kRows * n) {
    for (int p = n - 1; p >= 0; --p) {
      Quad* xp = x + p * kRows;
      for (int q : (*f.below)[static_cast<std::size_t>(p)]) {
        const double* lq = f.block(q, p);
        const Quad* xq = x + q * kRows;
        for (int k = 0; k < kRows; ++k) {
          Quad t = {0, 0, 0, 0};
          for (int r = 0; r < kRows; ++r) t = t + lq[r * kRows + k] * xq[r];
          xp[k] = xp[k] - t;
        }
      }
      const double* l = f.block(p, p);
      for (int r = kRows - 1; r >= 0; --r) {
        Quad t = xp[r];
        for (int k = r + 1; k < kRows; ++k) t = t - l[k * kRows + r] * xp[k];
        xp[r] = t / l[r * kRows + r];
      }
    }
  }
}

__attribute__((target("avx"))) void substituteQuadsAvx(Quad* x, int count, const HingeFactor& f) {
  substituteQuadsBody(x, count, f);
}
void substituteQuadsSse2(Quad* x, int count, const HingeFactor& f) {
  substituteQuadsBody(x, count, f);
}

}  // namespace

void substituteQuads(Quad* x, int count, const HingeFactor& f) {
  if (useAvx())
    substituteQuadsAvx(x, count, f);
  else
    substituteQuadsSse2(x, count, f);
}

namespace {

__attribute__((always_inline)) inline void gramQuadsBody(const Quad* y, int count, int entries, double* out,
                                                         int stride) {
  for (int g = 0; g < count; ++g) {
    const Quad* yg = y + static_cast<std::ptrdiff_t>(g) * entries;
    for (int h = 0; h <= g; ++h) {
      const double* bh = reinterpret_cast<const double*>(y + static_cast<std::ptrdiff_t>(h) * entries);
      Quad acc[4] = {};
      for (int e = 0; e < entries; ++e) {
        const Quad a = yg[e];
        for (int u = 0; u < 4; ++u) acc[u] = acc[u] + a * bh[4 * e + u];  // broadcast from memory
      }
      // acc[u][t]: row 4 g + t with row 4 h + u.
      for (int t = 0; t < 4; ++t)
        for (int u = 0; u < 4 && 4 * h + u <= 4 * g + t; ++u)
          out[static_cast<std::ptrdiff_t>(4 * g + t) * stride + 4 * h + u] = acc[u][t];
    }
  }
}

__attribute__((target("avx"))) void forwardQuadsAvx(Quad* x, int count, const HingeFactor& f) {
  forwardQuadsBody(x, count, f);
}
void forwardQuadsSse2(Quad* x, int count, const HingeFactor& f) {
  forwardQuadsBody(x, count, f);
}
__attribute__((target("avx"))) void gramQuadsAvx(const Quad* y, int count, int entries, double* out,
                                                 int stride) {
  gramQuadsBody(y, count, entries, out, stride);
}
void gramQuadsSse2(const Quad* y, int count, int entries, double* out, int stride) {
  gramQuadsBody(y, count, entries, out, stride);
}

}  // namespace

void forwardQuads(Quad* x, int count, const HingeFactor& f) {
  if (useAvx())
    forwardQuadsAvx(x, count, f);
  else
    forwardQuadsSse2(x, count, f);
}

void gramQuads(const Quad* y, int count, int entries, double* out, int stride) {
  if (useAvx())
    gramQuadsAvx(y, count, entries, out, stride);
  else
    gramQuadsSse2(y, count, entries, out, stride);
}

// Elimination on the upper triangle: row c's entries right of the diagonal are also its column's below it.
// Its rows are short (a step's systems have about ten rows), where the compiler's vectorised loops cost more
// in set-up than their lanes save: pairs of SSE2 doubles instead, which give the same bits on every x86-64.
bool symmetricSolve(double* __restrict a, double* __restrict x, std::size_t n) {
  for (std::size_t c = 0; c < n; ++c) {
    const double* __restrict ac = a + c * n;
    const double p = ac[c];
    if (!(p > 1e-12)) return false;
    const double xc = x[c];
    for (std::size_t r = c + 1; r < n; ++r) {
      const double q = ac[r] / p;
      if (q == 0) continue;
      double* __restrict ar = a + r * n;
      std::size_t k = r;
      if ((n - k) % 2 != 0) ar[k] -= q * ac[k], ++k;
      const __m128d qq = _mm_set1_pd(q);
      for (; k < n; k += 2)
        _mm_storeu_pd(ar + k, _mm_sub_pd(_mm_loadu_pd(ar + k), _mm_mul_pd(qq, _mm_loadu_pd(ac + k))));
      x[r] -= q * xc;
    }
  }
  for (std::size_t r = n; r-- > 0;) {
    const double* __restrict ar = a + r * n;
    double t = x[r];
    for (std::size_t k = r + 1; k < n; ++k) t -= ar[k] * x[k];
    x[r] = t / ar[r];
  }
  return true;
}

namespace {

// The elimination's row updates are element by element, so they give the same bits whether AVX or SSE2
// carries them.
__attribute__((always_inline)) inline bool gaussSolveBody(double* __restrict a, double* __restrict x,
                                                          std::size_t n) {
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(a[r * n + c]) > std::fabs(a[pivot * n + c])) pivot = r;
    const double p = a[pivot * n + c];
    if (!(std::fabs(p) > 1e-9 * std::fabs(a[c * n + c]) + 1e-300) || !(std::fabs(p) > 1e-12)) return false;
    if (pivot != c) {
      for (std::size_t k = 0; k < n; ++k) std::swap(a[c * n + k], a[pivot * n + k]);
      std::swap(x[c], x[pivot]);
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double q = a[r * n + c] / p;
      if (q == 0) continue;
      double* __restrict ar = a + r * n;
      const double* __restrict ac = a + c * n;
      for (std::size_t k = c + 1; k < n; ++k) ar[k] -= q * ac[k];
      x[r] -= q * x[c];
    }
  }
  for (std::size_t r = n; r-- > 0;) {
    double t = x[r];
    for (std::size_t k = r + 1; k < n; ++k) t -= a[r * n + k] * x[k];
    x[r] = t / a[r * n + r];
  }
  return true;
}

__attribute__((target("avx"))) bool gaussSolveAvx(double* a, double* x, std::size_t n) {
  return gaussSolveBody(a, x, n);
}
bool gaussSolveSse2(double* a, double* x, std::size_t n) {
  return gaussSolveBody(a, x, n);
}

}  // namespace

bool gaussSolve(double* a, double* x, std::size_t n) {
  return useAvx() ? gaussSolveAvx(a, x, n) : gaussSolveSse2(a, x, n);
}

}  // namespace recolab::sim::detail
