// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Seeded, platform-independent random numbers. All randomness in ReCoLab flows from a run seed
/// through `deriveSeed`, so results do not depend on thread count or evaluation order.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace recolab {

/// SplitMix64 step: a good 64-bit mixer, used for seeding and for deriving stream seeds.
constexpr std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// What a random stream is used for; part of the derived seed so streams never overlap by accident.
enum class Purpose : std::uint64_t {
  Evolver = 1,      ///< selection and the order of variation in the evolver
  Variation = 2,    ///< mutation/crossover producing one robot
  Evaluation = 3,   ///< sensor and motor noise during fitness evaluation
  Learning = 4,     ///< noise during lifetime learning
  RandomRobot = 5,  ///< random initial robots
  Trial = 6,        ///< one of several fitness trials
};

/// Seed for (run seed, robot id, purpose, extra): the same inputs give the same stream on any machine.
constexpr std::uint64_t deriveSeed(std::uint64_t runSeed, std::uint64_t robotId, Purpose purpose,
                                   std::uint64_t extra = 0) {
  std::uint64_t h = splitMix64(runSeed ^ 0x5245434F4C4142ULL);  // "RECOLAB"
  h = splitMix64(h ^ robotId);
  h = splitMix64(h ^ static_cast<std::uint64_t>(purpose));
  return splitMix64(h ^ extra);
}

/// xoshiro256** generator with portable uniform and normal variates (std:: distributions differ between
/// standard libraries, so they are not used). Its full state can be saved and restored.
class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed = 1) { seedWith(seed); }

  void seedWith(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : s_) {
      x = splitMix64(x);
      s = x;
    }
    hasSpare_ = false;
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0. Uses rejection so it is unbiased.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t v;
    do v = next();
    while (v >= limit);
    return v % n;
  }
  /// Uniform integer in [lo, hi] (inclusive).
  int intIn(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo + 1))); }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Marsaglia polar method), times sigma plus mean.
  double normal(double mean = 0.0, double sigma = 1.0) {
    if (hasSpare_) {
      hasSpare_ = false;
      return mean + sigma * spare_;
    }
    double u, v, s;
    do {
      u = uniform(-1.0, 1.0);
      v = uniform(-1.0, 1.0);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    hasSpare_ = true;
    return mean + sigma * u * m;
  }

  State state() const { return s_; }
  void setState(const State& s) {
    s_ = s;
    hasSpare_ = false;
  }
  /// The state as a hex string (for storage), and back.
  std::string stateString() const;
  static Rng fromStateString(const std::string& s);

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  State s_{};
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace recolab
