// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared robots for tests: what many tests start from. No test framework needed (the Qt Test programs in
// tests/widgets may use it too).

#include <cstdint>

#include "recolab/common/rng.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::test {

/// The random robot of `minParts`..`maxParts` parts that `seed` draws (its own generator: the same seed
/// gives the same robot in every test).
inline robot::Robot randomRobot(std::uint64_t seed, int minParts, int maxParts,
                                brain::BrainKind kind = brain::BrainKind::Recurrent) {
  Rng rng(seed);
  robot::RandomRobotConfig config;
  config.minParts = minParts;
  config.maxParts = maxParts;
  config.brain = kind;
  return robot::randomRobot(rng, config);
}

}  // namespace recolab::test
