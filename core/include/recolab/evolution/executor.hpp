// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Executors evaluate a batch of robots. Results depend only on (experiment, robot, run seed), never on
/// which thread or rank evaluated what. Chosen by name ("threads", "mpi") through makeExecutor.

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "recolab/common/registry.hpp"
#include "recolab/evolution/evaluate.hpp"

namespace recolab::evolution {

/// Shared between a running evolver and whoever steers it (CLI signal handler, GUI). Thread-safe.
struct RunControl {
  std::atomic<bool> pause{false};  ///< executors finish the evaluations in progress, then wait
  std::atomic<bool> stop{false};   ///< no new evaluations; the unfinished generation is discarded
};

/// The function an executor applies to each robot (evaluateRobot by default; tests substitute formulas).
using EvaluateFn =
    std::function<EvaluationResult(const Experiment&, const robot::Robot&, std::uint64_t runSeed)>;

class Executor {
 public:
  virtual ~Executor() = default;
  /// Evaluates robots[i] into results[i]. `progress(done, total)` may be called from any thread.
  /// If the control's `stop` is set, remaining robots are left unevaluated (results[i] untouched) and the
  /// caller must discard the batch; while `pause` is set, no new evaluation starts.
  virtual void evaluate(const Experiment& experiment, std::uint64_t runSeed,
                        std::span<const robot::Robot> robots, std::span<EvaluationResult> results,
                        const std::function<void(int done, int total)>& progress = {}) = 0;
  virtual std::string name() const = 0;
  /// Pause/stop requests to honour between robot evaluations (nullptr: none). Not owned. Virtual so an
  /// executor that keeps its own pointer (the MPI executor) sees what the evolver hands over.
  virtual void setControl(RunControl* control) { control_ = control; }
  RunControl* control() const { return control_; }

 protected:
  /// Blocks while paused; returns false if the run was asked to stop. Call before each evaluation.
  bool waitWhilePaused() const;

 private:
  RunControl* control_ = nullptr;
};

/// oneTBB pool with `threads` workers (0 = all cores), applying `evaluate` (default evaluateRobot).
std::unique_ptr<Executor> makeThreadExecutor(int threads = 0);
std::unique_ptr<Executor> makeThreadExecutor(int threads, EvaluateFn evaluate);

/// Factory of a named executor (`threads` = worker threads per process where it applies).
using ExecutorFactory = std::function<std::unique_ptr<Executor>(int threads)>;
/// One executor's entry in the registry (recolab/common/registry.hpp).
struct ExecutorInfo {
  std::string name;
  std::string summary;   ///< one line
  ExecutorFactory make;  ///< empty: not available in this build (then `unavailable` says why)
  std::string unavailable;
};
/// Every executor this build knows of, available or not: "threads", then "mpi" (available once an MPI build
/// registered its factory), then any registered later.
const Registry<ExecutorInfo>& executorRegistry();
/// Gives the executor `name` its factory (adding the entry if it is new; the MPI executor registers "mpi"
/// when built with MPI). Returns true.
bool registerExecutor(const std::string& name, ExecutorFactory factory);
/// The executor called `name`: "threads" always; "mpi" once registered, else Error "not built with MPI".
std::unique_ptr<Executor> makeExecutor(const std::string& name, int threads);
/// Names accepted by makeExecutor (always includes "threads"), in the registry's order.
std::vector<std::string> executorNames();

}  // namespace recolab::evolution
