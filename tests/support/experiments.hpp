// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared experiments for tests that run or store one: a tiny run (a few small robots, a few generations,
// short evaluations) whose size each test states next to its use, and the shipped open arena. No test
// framework needed: the GoogleTest binaries and the Qt Test programs (tests/widgets) both use it.

#include <cstdint>
#include <string>

#include "recolab/arena/arena.hpp"
#include "recolab/evolution/experiment.hpp"
#include "support/paths.hpp"

namespace recolab::test {

/// What a tiny experiment's tests vary; the rest of the experiment keeps its defaults. Name the fields
/// that differ: tinyExperiment({.seed = 11, .mu = 3, .lambda = 3}).
struct TinyExperiment {
  std::string name = "tiny";
  std::uint64_t seed = 5;
  int mu = 2;
  int lambda = 2;
  int generations = 3;
  int minParts = 2;  ///< body size of random robots and mutants
  int maxParts = 4;
  double seconds = 1.0;  ///< evaluation length, s
};

/// A (μ + λ) run with distance fitness that finishes in seconds (in the default arena: no file read).
inline evolution::Experiment tinyExperiment(const TinyExperiment& t = {}) {
  evolution::Experiment e;
  e.name = t.name;
  e.seed = t.seed;
  e.ea.mu = t.mu;
  e.ea.lambda = t.lambda;
  e.ea.generations = t.generations;
  e.body.minParts = t.minParts;
  e.body.maxParts = t.maxParts;
  e.sim.seconds = t.seconds;
  e.fitness.name = "distance";
  return e;
}

/// The shipped open arena (arenas/open.json), as a run stores it.
inline void useOpenArena(evolution::Experiment& e) {
  e.arena = arena::loadArena(sourceDir() / "arenas" / "open.json");
  e.arenaFile = "open";
}

}  // namespace recolab::test
