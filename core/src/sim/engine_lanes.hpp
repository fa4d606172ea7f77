// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's SIMD lanes and constraint rows: a 3-vector in an SSE register (w lane zero), a row as
// the iterations use it (Jacobians divided by the effective mass, M⁻¹Jᵀ per side, bounds and impulse), a
// body's velocity changes, and one projected Gauss-Seidel update of a row. Internal to core/src/sim.

#pragma once

#include <LinearMath/btVector3.h>

#if !defined(__SSE2__)
#error "RobotEngine needs SSE2 (x86-64)"
#endif
#include <immintrin.h>

namespace recolab::sim::detail::lanes {

using Lane = __m128;
inline Lane lane(const btVector3& v) {
  return _mm_and_ps(_mm_loadu_ps(v.m_floats), _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)));
}
inline Lane zeroLane() {
  return _mm_setzero_ps();
}
inline btVector3 vec(Lane l) {
  alignas(16) float f[4];
  _mm_store_ps(f, l);
  return {f[0], f[1], f[2]};
}

// One constraint row as the iterations use it: the Jacobian of each side divided by the row's effective
// mass J M⁻¹ Jᵀ (so J·Δv is the impulse change directly), the velocity change a unit impulse gives that side
// (M⁻¹Jᵀ; zero on a fixed side, which points at a body whose velocity changes stay zero), the right-hand
// side, the bounds and the accumulated impulse. No row has constraint-force mixing (Bullet's default 0).
struct alignas(16) Row {
  // The lanes are not zeroed (`= default` would have emplace_back() clear them): setRow() writes all eight of
  // every row it makes, and clearing them first was a tenth of a hinge's rows' instructions.
  Row() {}
  Lane jLinA, jAngA, jLinB, jAngB;
  Lane mLinA, mAngA, mLinB, mAngB;
  float rhs = 0, jacDiagInv = 0, lower = 0, upper = 0, applied = 0;
  float rhsPenetration = 0, appliedPush = 0;
  float friction = 0;  // friction rows: the Coulomb coefficient
  // Soft rows (constraint-force mixing c, impulse space): λ += s·(rhs − J·Δv − γ·λ) with s = d/(d + c) and
  // γ = c/d for the row's effective mass d; hard rows have s = 1, γ = 0 and take the plain update.
  float softScale = 1, softGamma = 0;
  int a = 0, b = 0;
  int contact = 0;  // friction rows: index of their contact's normal row
};

// Velocity changes of one body during the iterations (w lanes zero).
struct alignas(16) DeltaV {
  Lane lin, ang;
};

inline float hsum(__m128 d) {
  const __m128 pair = _mm_add_ps(d, _mm_movehl_ps(d, d));
  return _mm_cvtss_f32(_mm_add_ss(pair, _mm_shuffle_ps(pair, pair, 0x55)));
}
inline float dot2(Lane jl, Lane ja, const DeltaV& a) {
  return hsum(_mm_add_ps(_mm_mul_ps(jl, a.lin), _mm_mul_ps(ja, a.ang)));
}
inline Lane scaled(Lane l, float s) {
  return _mm_mul_ps(l, _mm_set1_ps(s));
}
inline Lane add(Lane a, Lane b) {
  return _mm_add_ps(a, b);
}
inline Lane sub(Lane a, Lane b) {
  return _mm_sub_ps(a, b);
}
inline Lane mul(Lane a, Lane b) {
  return _mm_mul_ps(a, b);
}
inline Lane neg(Lane a) {
  return _mm_sub_ps(_mm_setzero_ps(), a);
}
inline Lane splat(float s) {
  return _mm_set1_ps(s);
}
inline Lane splatX(Lane a) {
  return _mm_shuffle_ps(a, a, _MM_SHUFFLE(0, 0, 0, 0));
}
inline Lane splatY(Lane a) {
  return _mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 1, 1, 1));
}
inline Lane splatZ(Lane a) {
  return _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 2, 2, 2));
}
// a × b with w staying zero.
inline Lane cross(Lane a, Lane b) {
  const __m128 ayzx = _mm_shuffle_ps(a, a, _MM_SHUFFLE(3, 0, 2, 1));
  const __m128 byzx = _mm_shuffle_ps(b, b, _MM_SHUFFLE(3, 0, 2, 1));
  const __m128 c = _mm_sub_ps(_mm_mul_ps(a, byzx), _mm_mul_ps(ayzx, b));
  return _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 0, 2, 1));
}
inline float dot(Lane a, Lane b) {
  return hsum(_mm_mul_ps(a, b));
}
inline float dot4(Lane jla, Lane jaa, Lane jlb, Lane jab, const DeltaV& a, const DeltaV& b) {
  return hsum(_mm_add_ps(_mm_add_ps(_mm_mul_ps(jla, a.lin), _mm_mul_ps(jaa, a.ang)),
                         _mm_add_ps(_mm_mul_ps(jlb, b.lin), _mm_mul_ps(jab, b.ang))));
}
inline void addScaled(Lane& to, Lane dir, float s) {
  to = _mm_add_ps(to, _mm_mul_ps(dir, _mm_set1_ps(s)));
}

// The projection of a Gauss-Seidel step: the row's accumulated impulse `applied` moves by `delta`, clamped
// to [lower, upper] (`kBounded` false: no upper bound); returns the change actually made.
template <bool kBounded>
inline float project(float& applied, float delta, float lower, float upper) {
  const float before = applied;
  const float sum = before + delta;
  if (sum < lower) {
    applied = lower;
    return lower - before;
  }
  if (kBounded && sum > upper) {
    applied = upper;
    return upper - before;
  }
  applied = sum;
  return delta;
}

// One projected Gauss-Seidel update of `r` on the velocity channel `v` (or the split-impulse channel):
// λ += (rhs − J·Δv)/(J M⁻¹ Jᵀ), clamped to [lower, upper]; the change is applied to both bodies. `kSingle`:
// side B is fixed (the floor or an arena box), so only A is read and moved. `kSoft`: the row has
// constraint-force mixing (Row::softScale, softGamma; ODE's CFM in Gauss-Seidel form), λ += s·(rhs − J·Δv −
// γ·λ). Returns true if λ changed.
template <bool kBounded, bool kSingle, bool kSoft = false>
inline bool solve(Row& r, DeltaV* v, float rhs, float& applied) {
  DeltaV& a = v[r.a];
  DeltaV& b = v[r.b];
  const float dv = kSingle ? dot2(r.jLinA, r.jAngA, a) : dot4(r.jLinA, r.jAngA, r.jLinB, r.jAngB, a, b);
  const float error = kSoft ? r.softScale * (rhs - dv - r.softGamma * applied) : rhs - dv;
  const float delta = project<kBounded>(applied, error, r.lower, r.upper);
  // A row that stays where it was (a separated contact clamped at zero, a saturated motor) leaves the
  // bodies alone; skipping the update also spares the next row from waiting for it.
  if (delta == 0) return false;
  addScaled(a.lin, r.mLinA, delta);
  addScaled(a.ang, r.mAngA, delta);
  if (!kSingle) {
    addScaled(b.lin, r.mLinB, delta);
    addScaled(b.ang, r.mAngB, delta);
  }
  return true;
}

template <bool kBounded>
inline bool solveAny(Row& r, DeltaV* v, int fixed, float rhs, float& applied) {
  return r.b == fixed ? solve<kBounded, true>(r, v, rhs, applied)
                      : solve<kBounded, false>(r, v, rhs, applied);
}

template <bool kBounded>
inline bool solveSoftAny(Row& r, DeltaV* v, int fixed) {
  return r.b == fixed ? solve<kBounded, true, true>(r, v, r.rhs, r.applied)
                      : solve<kBounded, false, true>(r, v, r.rhs, r.applied);
}

// Makes `r` a soft row with constraint-force mixing `c` (impulse space), once jacDiagInv is known.
inline void soften(Row& r, float c) {
  if (!(r.jacDiagInv > 0)) return;
  const float d = 1.0f / r.jacDiagInv;
  r.softScale = d / (d + c);
  r.softGamma = c / d;
}

// Divides the row's Jacobian by its effective mass once jacDiagInv is known (`single`: side B is fixed and
// its Jacobian zero).
inline void normalise(Row& r, bool single = false) {
  r.jLinA = scaled(r.jLinA, r.jacDiagInv);
  r.jAngA = scaled(r.jAngA, r.jacDiagInv);
  if (single) return;
  r.jLinB = scaled(r.jLinB, r.jacDiagInv);
  r.jAngB = scaled(r.jAngB, r.jacDiagInv);
}

}  // namespace recolab::sim::detail::lanes
