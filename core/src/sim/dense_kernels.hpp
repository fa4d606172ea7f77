// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's dense double-precision kernels, vectorised without changing a bit: substitution
// through the hinge factor for four right-hand sides at a time, and Gaussian elimination with partial
// pivoting. Each runs on AVX where the CPU has it and on SSE2 otherwise, every lane taking exactly the scalar
// operations in the scalar order, so both give the same results (tests/cli/simd-paths.sh). Internal to
// core/src/sim.

#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace recolab::sim::detail {

/// Whether the kernels run on AVX: where the CPU has it, unless the environment variable RECOLAB_SIMD is
/// "sse2".
bool useAvx();

/// Four doubles: entry e of four right-hand sides.
using Quad = double __attribute__((vector_size(32)));

/// The hinge system's block Cholesky factor as the substitution reads it: n hinges of 5 rows, `below[p]` the
/// positions q > p with a block L(q, p), the 5 × 5 blocks (row-major) and their index by (q, p).
struct HingeFactor {
  int n = 0;
  const std::vector<std::vector<int>>* below = nullptr;
  const std::array<double, 25>* blocks = nullptr;
  const int* blockOf = nullptr;
  const double* block(int q, int p) const { return blocks[blockOf[q * n + p]].data(); }
};

/// x ← A⁻¹ x for `count` groups of four right-hand sides, one after the other (each group 5 n Quads): L y =
/// x, then Lᵀ x = y, as RobotEngine's scalar substitution does for one.
void substituteQuads(Quad* x, int count, const HingeFactor& f);

/// L y = x for `count` groups of four right-hand sides (the first half of substituteQuads: y = L⁻¹ x). A
/// hinge whose entries are zero in all four is passed over (its y is zero until an earlier hinge's update
/// reaches it).
void forwardQuads(Quad* x, int count, const HingeFactor& f);

/// out[i · stride + j] = Σ_e y_i(e) y_j(e) for the rows i ≥ j of `count` groups of four (row 4 g + t in lane
/// t of group g, `entries` Quads a group): the Gram matrix of the rows' forward solutions, lower triangle.
void gramQuads(const Quad* y, int count, int entries, double* out, int stride);

/// Solves a x = b in place for a symmetric positive definite a (n × n, row-major, destroyed; x: b on entry)
/// by Gaussian elimination without pivoting on its upper triangle (a = Uᵀ D⁻¹ U, half the operations of
/// gaussSolve); false if a pivot is not above 1e-12 (the matrix is not positive definite to rounding).
bool symmetricSolve(double* a, double* x, std::size_t n);

/// Solves a x = b in place (a: n × n, row-major, destroyed; x: b on entry) by Gaussian elimination with
/// partial pivoting; false if a pivot is negligible.
bool gaussSolve(double* a, double* x, std::size_t n);

}  // namespace recolab::sim::detail
