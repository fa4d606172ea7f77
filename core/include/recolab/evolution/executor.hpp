#pragma once
/// @file Executors evaluate a batch of robots. Results depend only on (experiment, robot, run seed), never on
/// which thread or rank evaluated what. Chosen by name ("threads", "mpi").

#include <functional>
#include <memory>
#include <span>
#include <string>

#include "recolab/evolution/evaluate.hpp"

namespace recolab::evolution {

class Executor {
 public:
  virtual ~Executor() = default;
  /// Evaluates robots[i] into results[i]. `progress(done, total)` may be called from any thread.
  virtual void evaluate(const Experiment& experiment, std::uint64_t runSeed, std::span<const robot::Robot> robots,
                        std::span<EvaluationResult> results,
                        const std::function<void(int done, int total)>& progress = {}) = 0;
  virtual std::string name() const = 0;
};

/// oneTBB pool with `threads` workers (0 = all cores).
std::unique_ptr<Executor> makeThreadExecutor(int threads = 0);

}  // namespace recolab::evolution
