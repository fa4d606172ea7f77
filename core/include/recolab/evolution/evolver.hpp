// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The evolution engine (SPEC §4, Algorithms 1 and 3): (μ+λ) or (μ,λ), deterministic binary tournament,
/// body and brain variation, optional crossover, NSGA-II selection when the fitness is multi-objective.
/// Evaluations go to an Executor; every generation is committed to the RunStore.

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "recolab/evolution/executor.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::evolution {

/// RunControl (pause/stop) is declared in executor.hpp: executors honour it between evaluations.

/// Callbacks from the run (called on the evolver's thread).
struct RunCallbacks {
  /// After each committed generation, with its stats and ranked population.
  std::function<void(const GenerationStats&, const std::vector<StoredRobot>& population)> onGeneration;
  /// Evaluation progress within the current generation.
  std::function<void(int generation, int done, int total)> onProgress;
};

/// Selection helpers, exposed for tests.
/// Deterministic binary tournament on random pairs: picks `count` parent indices from `fitness` (higher is
/// better; ties go to the lower index).
std::vector<int> binaryTournament(const std::vector<double>& fitness, int count, Rng& rng);
/// Survivor selection: indices of the best `mu` of `fitness` (stable for ties: lower index first).
std::vector<int> bestIndices(const std::vector<double>& fitness, int mu);

/// Variation producing child `id` of generation `generation` from parent `a` (and crossover partner `b`, may
/// be null): optional body crossover, body mutation, brain::adaptToBody after any body change, brain
/// mutation. Uses only Rng(deriveSeed(runSeed, id, Purpose::Variation)), so a child is the same whoever makes
/// it.
robot::Robot makeChild(const Experiment& experiment, std::uint64_t runSeed, std::uint64_t id, int generation,
                       const robot::Robot& a, const robot::Robot* b);

class Evolver {
 public:
  /// A new run on `store` (already created with the experiment).
  Evolver(RunStore& store, Executor& executor);

  /// Runs until `untilGeneration` is complete (generation 0 = the initial population), or until stopped.
  /// Resumes from the store's last complete generation. Returns the last complete generation.
  /// Each generation is computed only from what the store holds (population, RNG state, next id), so a run
  /// resumed after a crash continues exactly as an uninterrupted one. `control` is handed to the executor for
  /// the duration of the call.
  int run(int untilGeneration, RunControl* control = nullptr, const RunCallbacks& callbacks = {});

 private:
  RunStore& store_;
  Executor& executor_;
};

}  // namespace recolab::evolution
