// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/executor.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

namespace recolab::evolution {

namespace {

// How often a paused executor looks at the control again.
constexpr auto kPausePoll = std::chrono::milliseconds(20);

class ThreadExecutor final : public Executor {
 public:
  ThreadExecutor(int threads, EvaluateFn evaluate)
      : arena_(threads > 0 ? threads : tbb::task_arena::automatic), evaluate_(std::move(evaluate)) {}

  void evaluate(const Experiment& experiment, std::uint64_t runSeed, std::span<const robot::Robot> robots,
                std::span<EvaluationResult> results, const std::function<void(int, int)>& progress) override {
    const int total = static_cast<int>(robots.size());
    std::atomic<int> done{0};
    std::mutex progressMutex;  // progress callbacks arrive one at a time, in increasing `done`
    arena_.execute([&] {
      // One robot per task: evaluations are long (seconds) and vary a lot in cost.
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, robots.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
              if (!waitWhilePaused()) return;
              results[i] = evaluate_(experiment, robots[i], runSeed);
              if (progress) {
                std::lock_guard lock(progressMutex);
                progress(++done, total);
              }
            }
          },
          tbb::simple_partitioner());
    });
  }

  std::string name() const override { return "threads"; }

 private:
  tbb::task_arena arena_;
  EvaluateFn evaluate_;
};

// The executors. "mpi" is listed without a factory: an MPI build supplies it at start-up
// (mpi::registerMpiExecutor, which needs the run's options), and without one the entry says why not.
Registry<ExecutorInfo>& registry() {
  static Registry<ExecutorInfo> r(
      "executor",
      {
          {"threads", "oneTBB worker threads in this process",
           [](int threads) { return makeThreadExecutor(threads); }, ""},
          {"mpi", "OpenMPI ranks: rank 0 evolves, the other ranks evaluate", nullptr,
           "this build of ReCoLab was not built with MPI (configure with -DRECOLAB_WITH_MPI=ON and OpenMPI "
           "installed); use --executor threads"},
      });
  return r;
}

bool available(const ExecutorInfo& e) {
  return static_cast<bool>(e.make);
}

}  // namespace

bool Executor::waitWhilePaused() const {
  if (!control_) return true;
  while (control_->pause.load() && !control_->stop.load()) std::this_thread::sleep_for(kPausePoll);
  return !control_->stop.load();
}

std::unique_ptr<Executor> makeThreadExecutor(int threads) {
  return makeThreadExecutor(threads, evaluateRobot);
}

std::unique_ptr<Executor> makeThreadExecutor(int threads, EvaluateFn evaluate) {
  return std::make_unique<ThreadExecutor>(threads, std::move(evaluate));
}

const Registry<ExecutorInfo>& executorRegistry() {
  return registry();
}

bool registerExecutor(const std::string& name, ExecutorFactory factory) {
  auto entry = registry().find(name).value_or(ExecutorInfo{name, "", nullptr, ""});
  entry.make = std::move(factory);
  entry.unavailable.clear();
  return registry().add(std::move(entry));
}

std::unique_ptr<Executor> makeExecutor(const std::string& name, int threads) {
  const auto e = registry().find(name);
  if (e && available(*e)) return e->make(threads);
  if (e) throw Error("executor '" + name + "': " + e->unavailable);
  throw Error("unknown executor '" + name + "' (known: " + Registry<ExecutorInfo>::join(executorNames()) +
              ")");
}

std::vector<std::string> executorNames() {
  return registry().names(available);
}

}  // namespace recolab::evolution
