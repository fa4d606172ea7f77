// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the benchmarks share (and tools/experiments reuses): the fixed seed of the generated reference robots,
// the learning benchmark's reference robot, and the per-thread CPU clock the rates are measured with.

#include <time.h>

#include <cstdint>

#include "recolab/common/rng.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {

/// Seed of every generated reference robot, so every machine benches the same robots.
inline constexpr std::uint64_t kReferenceSeed = 20260101;

/// CPU time of the calling thread, s. The machines are shared, so throughput is measured in it: time spent
/// descheduled does not count, which wall-clock rates would include.
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// `bench learn`'s reference robot of `parts` parts: feed-forward brain (ReCoAl's network), fixed seed.
inline robot::Robot learningReferenceRobot(int parts) {
  Rng rng(deriveSeed(kReferenceSeed, static_cast<std::uint64_t>(parts), Purpose::RandomRobot));
  robot::RandomRobotConfig cfg;
  cfg.minParts = cfg.maxParts = parts;
  cfg.constraints.maxParts = parts;
  cfg.brain = brain::BrainKind::FeedForward;
  return robot::randomRobot(rng, cfg);
}

}  // namespace recolab::cli
