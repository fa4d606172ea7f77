// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/executor.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <map>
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

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}

std::map<std::string, ExecutorFactory>& registry() {
  static std::map<std::string, ExecutorFactory> r;
  return r;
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

bool registerExecutor(const std::string& name, ExecutorFactory factory) {
  std::lock_guard lock(registryMutex());
  registry()[name] = std::move(factory);
  return true;
}

std::unique_ptr<Executor> makeExecutor(const std::string& name, int threads) {
  if (name == "threads") return makeThreadExecutor(threads);
  {
    std::lock_guard lock(registryMutex());
    auto it = registry().find(name);
    if (it != registry().end()) return it->second(threads);
  }
  if (name == "mpi")
    throw Error(
        "executor 'mpi': this build of ReCoLab was not built with MPI (configure with "
        "-DRECOLAB_WITH_MPI=ON and OpenMPI installed); use --executor threads");
  std::string known;
  for (const auto& n : executorNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown executor '" + name + "' (known: " + known + ")");
}

std::vector<std::string> executorNames() {
  std::vector<std::string> names{"threads"};
  std::lock_guard lock(registryMutex());
  for (const auto& [n, f] : registry())
    if (n != "threads") names.push_back(n);
  return names;
}

}  // namespace recolab::evolution
