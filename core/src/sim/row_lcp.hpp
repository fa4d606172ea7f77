// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's articulated rows (EngineParams::articulatedRows): the motor, contact and friction rows
// with the hinges eliminated, and their LCP on the Schur complement, solved by projected Gauss-Seidel and
// block principal pivoting. Internal to core/src/sim.

#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine_lanes.hpp"

namespace recolab::sim::detail {

// The articulated solver's Gauss-Seidel sweeps before pivoting, and its most pivoting rounds.
inline constexpr int kArticulatedSweeps = 3;
inline constexpr int kArticulatedPivots = 20;
// The articulated solver has converged when a sweep changes no row's velocity by more than this (m/s, rad/s).
inline constexpr float kArticulatedTolerance = 1e-6f;
// A free row whose velocity error after the pivoting's exact solve is larger than this (m/s, rad/s) means
// the solve failed; the step then finishes with Gauss-Seidel.
inline constexpr float kArticulatedResidual = 1e-4f;

// The articulated solver (EngineParams::articulatedRows): the motor, contact and friction rows R with
// the hinges eliminated. With w_j the articulated response of row j, the rows' velocities are
// y = y₀ + S λ, S(i, j) = J_i · w_j (symmetric: the Schur complement J_R M⁻¹J_Rᵀ − J_R M⁻¹Jᵀ A⁻¹ J
// M⁻¹J_Rᵀ), y₀ the rows' velocities after the hinges alone are solved. Gauss-Seidel on S with each row's
// bounds and constraint-force mixing solves ODE's LCP for these rows with the hinges held exactly at every
// update.
struct RowLcp {
  using Row = lanes::Row;
  using DeltaV = lanes::DeltaV;
  enum : char { kIsFree, kAtLower, kAtUpper, kIsFixed };  // a row's set in block principal pivoting
  std::vector<Row*> rows;   // motors, contact normals, friction, in solving order
  std::vector<int> normal;  // friction rows: index in `rows` of their contact's normal row; else −1
  std::vector<std::uint64_t> bodyBits;  // the rows' free bodies as bits, body b at bit b % 64 (schurRows)
  std::vector<DeltaV> response;         // rows × (bodies + fixed)
  std::vector<float> s;                 // rows × rows, S(i, j) at [i * stride + j]
  std::vector<float> y, target, cfm, lambda;
  std::vector<float> savedLambda, savedY;  // before pivoting
  std::vector<int> free;                   // pivoting: the free rows
  std::vector<char> state;                 // pivoting: each row free, at its lower or upper bound, or fixed
  std::vector<int> column;                 // pivoting: each row's column among the free rows
  std::vector<double> dense, rhs;          // its matrix (free × free) and right-hand side
  std::vector<float> y0;                   // the rows' velocities before any impulse of this step's rows
  std::vector<float> frictionBound;        // friction rows, with fixedFriction: μ λ_n of the first stage
  /// ODE's friction bounds: each friction row's bounds are ±frictionBound (μ times its contact's normal
  /// impulse with every friction row at zero) instead of following the contact's current impulse.
  bool fixedFriction = false;
  /// Free rows' systems that are symmetric (none of the held friction rows follows a free normal) are solved
  /// by symmetricSolve(), others by Gaussian elimination with partial pivoting (EngineParams::schurRows).
  bool symmetricSolves = false;
  std::vector<double> gram;  // (stride + 4)², row-major: YᵀY and Yᵀz (EngineParams::schurRows)
  int stride = 0;

  /// Room for m rows and their responses over `bodies` bodies (the fixed one included), grown in steps of 16
  /// rows (the largest contact set so far), so that a step allocates only when a robot first touches down
  /// with more points than ever before. True if it grew.
  bool grow(std::size_t m, std::size_t bodies);
  /// Row i's bounds: its own, or for a friction row μ times its contact's current normal impulse (Coulomb).
  void bounds(int i, int firstFriction, float& lower, float& upper) const {
    const Row& r = *rows[static_cast<std::size_t>(i)];
    if (i < firstFriction) {
      lower = r.lower;
      upper = r.upper;
      return;
    }
    if (fixedFriction) {
      upper = frictionBound[static_cast<std::size_t>(i)];
      lower = -upper;
      return;
    }
    const float n = std::max(0.0f, lambda[static_cast<std::size_t>(normal[static_cast<std::size_t>(i)])]);
    lower = -(r.friction * n);
    upper = r.friction * n;
  }
  /// The largest velocity change one projected update of a row would make, every row from the same λ (how
  /// far λ is from solving the rows' LCP; zero at the solution).
  float projectedError(int m, int firstFriction) const;
  /// One Gauss-Seidel sweep over the rows on S. Returns the largest change of a row's velocity.
  float sweep(int m, int firstFriction);
  /// Every row's impulse clamped to its bounds (the changes carried into the rows' velocities).
  void clampToBounds(int m, int firstFriction);
  /// Block principal pivoting (Júdice and Pires) on the rows' LCP, from the current impulses. False if it did
  /// not settle.
  bool pivot(int m, int firstFriction);

 private:
  bool solveFree(int m, int firstFriction);
  void setLambda(int i, int m, float value);
};

}  // namespace recolab::sim::detail
