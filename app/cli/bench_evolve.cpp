// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli bench evolve: evaluation throughput of the thread executor on 1 and N threads, the speed-up,
// the cost of committing a generation, and an estimate of a chapter 4 run (mu = lambda = 40, 100
// generations, 100 s evaluations) from the measured time per evaluation.

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bench.hpp"
#include "recolab/evolution/executor.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {
namespace {

using Clock = std::chrono::steady_clock;

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct Measurement {
  int threads = 0;
  double wall = 0, cpu = 0;  // s
  std::vector<evolution::EvaluationResult> results;
};

Measurement measure(const evolution::Experiment& e, const std::vector<robot::Robot>& robots, int threads) {
  auto ex = evolution::makeThreadExecutor(threads);
  Measurement m;
  m.threads = threads;
  m.results.resize(robots.size());
  const double c0 = processCpuSeconds();
  const auto t0 = Clock::now();
  ex->evaluate(e, e.seed, robots, m.results);
  m.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  m.cpu = processCpuSeconds() - c0;
  return m;
}

const NumberOption kEvolveRobots{.flag = "--robots",
                                 .metavar = "N",
                                 .meaning = "Random initial robots of the preset evaluated",
                                 .unit = "robots",
                                 .range = ValueRange{1, 100'000},
                                 .fallback = 16,
                                 .integer = true};
const NumberOption kEvolveSeconds{.flag = "--seconds",
                                  .metavar = "S",
                                  .meaning = "Evaluation length, instead of the preset's",
                                  .unit = "s",
                                  .range = sim::ranges::kSeconds,
                                  .fallback = -1,
                                  .defaultText = "the preset's, 100 s for ch4"};
// At least 2: the run is compared with 1 thread.
const NumberOption kEvolveThreads{.flag = "--threads",
                                  .metavar = "N",
                                  .meaning = "Threads of the second measurement (the first is on 1 thread)",
                                  .range = ValueRange{2, static_cast<double>(kMaxCliThreads)},
                                  .fallback = 2,
                                  .integer = true};

const std::string kBenchEvolveUsage = benchUsage(
    "usage: recolab-cli bench evolve [--preset NAME] [--robots N] [--seconds S] [--threads N] [--json]\n"
    "  Evaluates N random initial robots of the preset on 1 thread and on N threads, reports\n"
    "  evaluations/s, CPU seconds per evaluation, the speed-up, the cost of committing a generation to the\n"
    "  run database, and estimates a chapter 4 run (mu = lambda = 40, 100 generations) from the measured\n"
    "  wall time per evaluation. Results on 1 and N threads must be identical.\n"
    "  --preset NAME    a shipped preset (default ch4: A* fitness to goal B in the thesis arena)\n",
    {&kEvolveRobots, &kEvolveSeconds, &kEvolveThreads},
    "  --json           print one JSON object instead of the report\n");

int runEvolveBench(Args& args) {
  const std::string preset = args.string("--preset", "ch4");
  const long long count = kEvolveRobots.readInteger(args);
  const double seconds = kEvolveSeconds.read(args);
  const long long threads = kEvolveThreads.readInteger(args);
  const bool json = args.flag("--json");
  finishBench(args);

  evolution::Experiment e = evolution::loadPreset(preset);
  if (seconds > 0) e.sim.seconds = seconds;
  evolution::validateExperiment(e);

  // The preset's initial population, made exactly as the evolver makes it.
  const robot::RandomRobotConfig rc = evolution::randomRobotConfig(e);
  std::vector<robot::Robot> robots;
  for (long long i = 1; i <= count; ++i) {
    const auto id = static_cast<std::uint64_t>(i);
    Rng rng(deriveSeed(e.seed, id, Purpose::RandomRobot));
    robots.push_back(robot::randomRobot(rng, rc));
    robots.back().provenance.id = id;
  }

  const Measurement one = measure(e, robots, 1);
  const Measurement many = measure(e, robots, static_cast<int>(threads));
  bool identical = true;
  for (std::size_t i = 0; i < robots.size(); ++i) identical = identical && one.results[i] == many.results[i];

  // Committing a generation of these robots to a scratch database.
  const auto dir =
      std::filesystem::temp_directory_path() / ("recolab-bench-evolve-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  double commitSeconds = 0;
  {
    auto store = evolution::RunStore::create(dir / "bench.db", e, true);
    std::vector<evolution::StoredRobot> stored;
    evolution::RunState st;
    st.generation = 0;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      stored.push_back({robots[i], one.results[i]});
      st.population.push_back(robots[i].provenance.id);
    }
    st.rngState = Rng(1).stateString();
    st.nextRobotId = robots.size() + 1;
    evolution::GenerationStats gs;
    const auto t0 = Clock::now();
    store.commitGeneration(stored, gs, st);
    commitSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);

  const double n = static_cast<double>(count);
  const double speedup = one.wall / many.wall;
  // Chapter 4: mu + 100 lambda evaluations of 100 s, plus one commit per generation.
  constexpr int kCh4Mu = 40, kCh4Lambda = 40, kCh4Generations = 100;
  constexpr double kCh4Seconds = 100.0;
  constexpr double kCh4TargetMinutes = 3.0;  // a chapter 4 run on 2 cores (docs/performance.md)
  const double evalScale = kCh4Seconds / e.sim.seconds;
  const double ch4Evaluations = kCh4Mu + static_cast<double>(kCh4Lambda) * kCh4Generations;
  const double ch4Minutes = (ch4Evaluations * (many.wall / n) * evalScale +
                             (kCh4Generations + 1) * commitSeconds * (kCh4Lambda / n)) /
                            60.0;

  // The same from CPU time, assuming the threads get idle cores (what the wall-time figure shows on a
  // quiet machine; on a loaded one only this figure is meaningful).
  const double ch4CpuMinutes =
      ch4Evaluations * (one.cpu / n) * evalScale / static_cast<double>(threads) / 60.0;

  if (json) {
    Json j = {{"preset", preset},
              {"robots", count},
              {"evaluationSeconds", e.sim.seconds},
              {"threads1", {{"wall", one.wall}, {"cpu", one.cpu}, {"evaluationsPerSecond", n / one.wall}}},
              {"threadsN",
               {{"threads", threads},
                {"wall", many.wall},
                {"cpu", many.cpu},
                {"evaluationsPerSecond", n / many.wall}}},
              {"speedup", speedup},
              {"identical", identical},
              {"commitSeconds", commitSeconds},
              {"ch4EstimateMinutes", ch4Minutes},
              {"ch4EstimateMinutesFromCpu", ch4CpuMinutes},
              {"ch4TargetMinutes", kCh4TargetMinutes}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("bench evolve: %lld random robots of preset '%s', %.0f s evaluations (fitness %s)\n", count,
                preset.c_str(), e.sim.seconds, e.fitness.name.c_str());
    std::printf("  1 thread : %7.2f s wall, %7.2f s CPU, %7.2f evaluations/s, %.3f s CPU per evaluation\n",
                one.wall, one.cpu, n / one.wall, one.cpu / n);
    std::printf("  %lld threads: %7.2f s wall, %7.2f s CPU, %7.2f evaluations/s\n", threads, many.wall,
                many.cpu, n / many.wall);
    std::printf("  speed-up %.2fx on %lld threads (target >= 1.8x on 2 idle cores); results %s\n", speedup,
                threads, identical ? "identical" : "DIFFER (bug)");
    std::printf("  committing a generation of %lld robots: %.1f ms\n", count, commitSeconds * 1e3);
    std::printf(
        "  estimated chapter 4 run (mu = lambda = 40, 100 generations, 100 s): %.1f minutes on %lld threads "
        "(target <= %.0f on 2 cores): %s\n",
        ch4Minutes, threads, kCh4TargetMinutes, ch4Minutes <= kCh4TargetMinutes ? "met" : "NOT met");
    std::printf("  the same from CPU time per evaluation on %lld idle cores: %.1f minutes\n", threads,
                ch4CpuMinutes);
  }
  return identical ? 0 : 1;
}

const bool kBenchEvolveRegistered =
    registerBenchmark({"evolve", "evaluations/s and speed-up of the thread executor; chapter 4 run estimate",
                       kBenchEvolveUsage, runEvolveBench});

}  // namespace
}  // namespace recolab::cli
