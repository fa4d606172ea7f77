// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli bench mpi: throughput of the MPI executor and the cost of one evaluation message, to be started
// with mpirun (mpirun -np N recolab-cli bench mpi). Rank 0 measures; the other ranks are workers.

#include <chrono>
#include <iostream>

#include "bench.hpp"
#include "recolab/evolution/executor.hpp"
#include "recolab/evolution/experiment.hpp"
#include "recolab/robot/robot.hpp"

#ifdef RECOLAB_HAVE_MPI
#include "recolab/mpi/mpi_executor.hpp"
#endif

namespace recolab::cli {
namespace {

const NumberOption kMpiRobots{.flag = "--robots",
                              .metavar = "N",
                              .meaning = "Random robots of the default preset in the measured batch",
                              .unit = "robots",
                              .range = ValueRange{1, 1'000'000},
                              .fallback = 24,
                              .integer = true};
const NumberOption kMpiSeconds{.flag = "--seconds",
                               .metavar = "S",
                               .meaning = "Simulated time of each evaluation",
                               .unit = "s",
                               .range = sim::ranges::kSeconds,
                               .fallback = 4};
constexpr int kPingRounds = 2000;  // round trips averaged for the message cost
constexpr std::uint64_t kBenchSeed = 7;

int runMpiBench(Args& args) {
  const int robots = static_cast<int>(kMpiRobots.readInteger(args));
  const double seconds = kMpiSeconds.read(args);
  const bool json = args.flag("--json");
  finishBench(args);
#ifndef RECOLAB_HAVE_MPI
  (void)robots;
  (void)seconds;
  (void)json;
  throw Error("this recolab-cli was built without MPI (libopenmpi-dev)");
#else
  evolution::Experiment e = evolution::loadPreset("default");
  e.sim.seconds = seconds;
  Rng rng(kBenchSeed);
  const robot::RandomRobotConfig cfg = evolution::randomRobotConfig(e);
  std::vector<robot::Robot> batch;
  for (int i = 0; i < robots; ++i) {
    batch.push_back(robot::randomRobot(rng, cfg));
    batch.back().provenance.id = static_cast<std::uint64_t>(i + 1);
  }
  std::vector<evolution::EvaluationResult> results(batch.size());

  const double roundTrip = mpi::measureMessageRoundTrip(kPingRounds);
  auto executor = evolution::makeExecutor("mpi", 1);
  const auto start = std::chrono::steady_clock::now();
  executor->evaluate(e, kBenchSeed, batch, results);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double evalSeconds = 0;
  for (const auto& r : results) evalSeconds += r.seconds;
  const double perEval = evalSeconds / robots;
  const int ranks = mpi::size();
  if (json) {
    std::cout << Json{{"ranks", ranks},
                      {"workers", ranks - 1},
                      {"robots", robots},
                      {"evaluationSeconds", seconds},
                      {"wallSeconds", wall},
                      {"evaluationsPerSecond", robots / wall},
                      {"meanEvaluationCost", perEval},
                      {"messageRoundTrip", roundTrip},
                      {"overheadRatio", perEval > 0 ? roundTrip / perEval : 0.0}}
                     .dump()
              << "\n";
  } else {
    std::cout << "ranks " << ranks << " (" << ranks - 1 << " worker(s)), " << robots << " robots of "
              << seconds << " s: " << wall << " s wall, " << robots / wall << " evaluations/s\n"
              << "mean evaluation cost " << perEval * 1e3 << " ms; empty message round trip "
              << roundTrip * 1e6 << " us (" << (perEval > 0 ? 100.0 * roundTrip / perEval : 0.0)
              << " % of an evaluation)\n";
  }
  return 0;
#endif
}

const bool kBenchMpiRegistered = registerBenchmark(
    {"mpi", "MPI executor throughput and per-message cost (run under mpirun)",
     benchUsage("usage: mpirun -np N recolab-cli bench mpi [--robots N] [--seconds S] [--json]\n"
                "  Evaluates N random robots of the default preset for S simulated seconds with the MPI\n"
                "  executor and reports evaluations per second, the mean cost of one evaluation and the\n"
                "  round-trip time of an empty message to a worker (and their ratio). With -np 1 rank 0\n"
                "  evaluates alone.\n",
                {&kMpiRobots, &kMpiSeconds},
                "  --json           print one JSON object instead of the report\n"),
     runMpiBench});

}  // namespace
}  // namespace recolab::cli
