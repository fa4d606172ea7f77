// SPDX-License-Identifier: GPL-3.0-or-later
#include "row_lcp.hpp"

#include <algorithm>
#include <cmath>

#include "dense_kernels.hpp"

namespace recolab::sim::detail {

using namespace lanes;

bool RowLcp::grow(std::size_t m, std::size_t bodies) {
  RowLcp& ar = *this;
  if (static_cast<int>(m) <= ar.stride) return false;
  const int stride = static_cast<int>((m + 15) / 16 * 16);
  ar.stride = stride;
  const auto n = static_cast<std::size_t>(stride);
  ar.rows.reserve(n);
  ar.normal.resize(n);
  ar.bodyBits.resize(n);
  ar.response.resize(n * bodies);
  ar.s.resize(n * n);
  ar.y.resize(n);
  ar.target.resize(n);
  ar.cfm.resize(n);
  ar.lambda.resize(n);
  ar.savedLambda.resize(n);
  ar.savedY.resize(n);
  ar.free.reserve(n);
  ar.state.resize(n);
  ar.column.resize(n);
  ar.dense.resize(n * n);
  ar.gram.resize((n + 4) * (n + 4));  // and a row for one more right-hand side
  ar.rhs.resize(n);
  ar.y0.resize(n);
  ar.frictionBound.resize(n);
  return true;
}

float RowLcp::projectedError(int m, int firstFriction) const {
  const RowLcp& ar = *this;
  const auto ms = static_cast<std::size_t>(ar.stride);
  float largest = 0;
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const float diag = ar.s[k * ms + k] + ar.cfm[k];
    if (!(diag > 0)) continue;
    float lower, upper;
    bounds(i, firstFriction, lower, upper);
    const float l = ar.lambda[k];
    const float next = std::min(upper, std::max(lower, l + (ar.target[k] - ar.y[k] - ar.cfm[k] * l) / diag));
    largest = std::max(largest, std::fabs(next - l) * diag);
  }
  return largest;
}

float RowLcp::sweep(int m, int firstFriction) {
  RowLcp& ar = *this;
  const auto ms = static_cast<std::size_t>(ar.stride);
  float* y = ar.y.data();
  float largest = 0;
  for (int i = 0; i < m; ++i) {
    const float* si = ar.s.data() + static_cast<std::size_t>(i) * ms;
    const float cfm = ar.cfm[static_cast<std::size_t>(i)];
    const float diag = si[i] + cfm;
    if (!(diag > 0)) continue;
    float lower, upper;
    bounds(i, firstFriction, lower, upper);
    float& l = ar.lambda[static_cast<std::size_t>(i)];
    const float error = (ar.target[static_cast<std::size_t>(i)] - y[i] - cfm * l) / diag;
    const float delta = project<true>(l, error, lower, upper);
    if (delta == 0) continue;
    largest = std::max(largest, std::fabs(delta) * diag);
    for (int k = 0; k < m; ++k) y[k] += si[k] * delta;
  }
  return largest;
}

// Δλ_F for the rows in `free` with the others held, into `rhs`: (S_FF + CFM_F) Δλ_F = the free rows'
// residuals, where a friction row held at a bound of a free contact follows it (Δλ_f = ±μ Δλ_n: ODE's
// friction index), which makes the matrix unsymmetric. In double precision: a symmetric system by
// elimination on its upper triangle (symmetricSolve, with `symmetricSolves`), any other, or one that is not
// positive definite, by Gaussian elimination with partial pivoting. False if the matrix is singular.
bool RowLcp::solveFree(int m, int firstFriction) {
  RowLcp& ar = *this;
  const auto ms = static_cast<std::size_t>(ar.stride);
  const std::vector<int>& f = ar.free;
  const std::size_t n = f.size();
  double* a = ar.dense.data();
  double* x = ar.rhs.data();
  std::vector<int>& column = ar.column;  // row index → its column among the free rows, or −1
  std::fill(column.begin(), column.begin() + m, -1);
  for (std::size_t c = 0; c < n; ++c) column[static_cast<std::size_t>(f[c])] = static_cast<int>(c);
  // A friction row held at a bound of a free contact makes the system unsymmetric.
  bool symmetric = true;
  for (int h = firstFriction; h < m && !ar.fixedFriction && symmetric; ++h) {
    const char st = ar.state[static_cast<std::size_t>(h)];
    if ((st == kAtLower || st == kAtUpper) &&
        column[static_cast<std::size_t>(ar.normal[static_cast<std::size_t>(h)])] >= 0)
      symmetric = false;
  }
  // S_FF + CFM_F from S, all of it or (`upper`) its upper triangle and diagonal, and the right-hand side.
  const auto system = [&](bool upper) {
    for (std::size_t r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(f[r]);
      const float* si = ar.s.data() + i * ms;
      for (std::size_t c = upper ? r : 0; c < n; ++c) a[r * n + c] = static_cast<double>(si[f[c]]);
      a[r * n + r] += static_cast<double>(ar.cfm[i]);
      x[r] = static_cast<double>(ar.target[i]) - static_cast<double>(ar.y[i]) -
             static_cast<double>(ar.cfm[i]) * static_cast<double>(ar.lambda[i]);
    }
  };
  if (symmetric && ar.symmetricSolves) {
    // symmetricSolve() reads and updates the upper triangle only; should the system not be positive
    // definite, it is set up again, whole, for Gaussian elimination.
    system(true);
    if (symmetricSolve(a, x, n)) return true;
    system(false);
    return gaussSolve(a, x, n);
  }
  system(false);
  for (int h = firstFriction; h < m && !ar.fixedFriction; ++h) {
    const char st = ar.state[static_cast<std::size_t>(h)];
    if (st != kAtLower && st != kAtUpper) continue;
    const int c = column[static_cast<std::size_t>(ar.normal[static_cast<std::size_t>(h)])];
    if (c < 0) continue;
    const double follow =
        (st == kAtUpper ? 1.0 : -1.0) * static_cast<double>(ar.rows[static_cast<std::size_t>(h)]->friction);
    for (std::size_t r = 0; r < n; ++r)
      a[r * n + static_cast<std::size_t>(c)] +=
          follow *
          static_cast<double>(ar.s[static_cast<std::size_t>(f[r]) * ms + static_cast<std::size_t>(h)]);
  }
  return gaussSolve(a, x, n);
}

// Sets λ_i = value and carries the change into the rows' velocities.
void RowLcp::setLambda(int i, int m, float value) {
  RowLcp& ar = *this;
  float& l = ar.lambda[static_cast<std::size_t>(i)];
  const float delta = value - l;
  if (delta == 0) return;
  l = value;
  const float* si = ar.s.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(ar.stride);
  float* y = ar.y.data();
  for (int k = 0; k < m; ++k) y[k] += si[k] * delta;
}

void RowLcp::clampToBounds(int m, int firstFriction) {
  for (int i = 0; i < m; ++i) {
    float lower, upper;
    bounds(i, firstFriction, lower, upper);
    setLambda(i, m, std::min(upper, std::max(lower, lambda[static_cast<std::size_t>(i)])));
  }
}

// Block principal pivoting (Júdice and Pires) on the rows' LCP: every row is free, at its lower or at its
// upper bound; the free rows are solved exactly with the others at their bounds, then every row whose
// impulse left its bounds, or whose velocity would pull it off its bound, changes set, until none does.
// The sets start from the current impulses. Returns false if it did not settle.
bool RowLcp::pivot(int m, int firstFriction) {
  RowLcp& ar = *this;
  std::vector<char>& state = ar.state;
  for (int i = 0; i < m; ++i) {
    float lower, upper;
    bounds(i, firstFriction, lower, upper);
    const float l = ar.lambda[static_cast<std::size_t>(i)];
    const float diag = ar.s[static_cast<std::size_t>(i) * static_cast<std::size_t>(ar.stride) +
                            static_cast<std::size_t>(i)] +
                       ar.cfm[static_cast<std::size_t>(i)];
    state[static_cast<std::size_t>(i)] = !(diag > 0)  ? kIsFixed
                                         : l <= lower ? kAtLower
                                         : l >= upper ? kAtUpper
                                                      : kIsFree;
  }
  int best = m + 1, stale = 0;
  for (int round = 0; round < kArticulatedPivots; ++round) {
    // The held rows at their bounds (normals first: the friction bounds follow them), then the free rows.
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = pass == 0 ? 0 : firstFriction; i < (pass == 0 ? firstFriction : m); ++i) {
        const char st = state[static_cast<std::size_t>(i)];
        if (st != kAtLower && st != kAtUpper) continue;
        float lower, upper;
        bounds(i, firstFriction, lower, upper);
        setLambda(i, m, st == kAtLower ? lower : upper);
      }
    }
    ar.free.clear();
    for (int i = 0; i < m; ++i)
      if (state[static_cast<std::size_t>(i)] == kIsFree) ar.free.push_back(i);
    if (!ar.free.empty()) {
      if (!solveFree(m, firstFriction)) return false;
      for (std::size_t r = 0; r < ar.free.size(); ++r) {
        const int i = ar.free[r];
        setLambda(i, m, ar.lambda[static_cast<std::size_t>(i)] + static_cast<float>(ar.rhs[r]));
      }
      // The held friction rows follow their contacts' new normal impulses.
      for (int h = firstFriction; h < m; ++h) {
        const char st = state[static_cast<std::size_t>(h)];
        if (st != kAtLower && st != kAtUpper) continue;
        float lower, upper;
        bounds(h, firstFriction, lower, upper);
        setLambda(h, m, st == kAtLower ? lower : upper);
      }
    }
    bool settled = true;
    // Júdice and Pires' safeguard: while the number of rows that change set does not fall, only the last
    // of them changes (Murty's rule), which cannot cycle.
    int changes = 0, lastChange = -1;
    char lastNext = kIsFree;
    const bool single = stale >= 3;
    for (int i = 0; i < m; ++i) {
      char& st = state[static_cast<std::size_t>(i)];
      if (st == kIsFixed) continue;
      float lower, upper;
      bounds(i, firstFriction, lower, upper);
      const float l = ar.lambda[static_cast<std::size_t>(i)];
      const float slack = 1e-6f * std::fabs(l) + 1e-12f;
      const float residual = ar.target[static_cast<std::size_t>(i)] - ar.y[static_cast<std::size_t>(i)] -
                             ar.cfm[static_cast<std::size_t>(i)] * l;
      char next = st;
      if (st == kIsFree) {
        if (l < lower - slack) next = kAtLower;
        if (l > upper + slack) next = kAtUpper;
        // The solve itself failed (a nearly singular matrix): not a solution.
        if (next == kIsFree && std::fabs(residual) > kArticulatedResidual) return false;
      } else {
        // A friction row's bound moves with its contact's normal impulse: held at the old one, it is set
        // to the new one in the next round.
        if (std::fabs(l - (st == kAtLower ? lower : upper)) > slack) settled = false;
        if (upper - lower > slack) {
          if (st == kAtLower && residual > kArticulatedTolerance) next = kIsFree;
          if (st == kAtUpper && residual < -kArticulatedTolerance) next = kIsFree;
        }
      }
      if (next != st) {
        settled = false;
        ++changes;
        lastChange = i;
        lastNext = next;
        if (!single) st = next;
      }
    }
    if (single && lastChange >= 0) state[static_cast<std::size_t>(lastChange)] = lastNext;
    if (changes < best) {
      best = changes;
      stale = 0;
    } else {
      ++stale;
    }
    if (settled) {
      clampToBounds(m, firstFriction);  // within bounds to rounding
      return true;
    }
  }
  return false;
}

}  // namespace recolab::sim::detail
