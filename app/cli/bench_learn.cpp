// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli bench learn: lifetime-learning throughput on one thread (episodes/s, physics steps/s including
// the learner), the learner's own cost per control step, and the projection for the thesis's budget of
// 3000 episodes x 10 s per robot.

#include <chrono>
#include <cstdio>
#include <iostream>

#include "bench.hpp"
#include "bench_reference.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/olpomdp.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The learning budget: 3000 episodes of 10 s per robot in at most 20 s of CPU on one core, learner included.
constexpr double kTargetEpisodes = 3000, kTargetEpisodeSeconds = 10, kTargetWallSeconds = 20;
// Control steps timed for the learner alone (no physics).
constexpr int kLearnerSteps = 200000;

const NumberOption kLearnEpisodes{.flag = "--episodes",
                                  .metavar = "N",
                                  .meaning = "Learning episodes timed",
                                  .range = ValueRange{1, 1'000'000},
                                  .fallback = 100,
                                  .integer = true};
const NumberOption kLearnEpisodeSeconds{.flag = "--episode-seconds",
                                        .metavar = "S",
                                        .meaning = "Simulated time of one episode",
                                        .unit = "s",
                                        .range = sim::ranges::kSeconds,
                                        .fallback = kTargetEpisodeSeconds};
const NumberOption kLearnParts{.flag = "--parts",
                               .metavar = "P",
                               .meaning = "Parts of the generated reference robot",
                               .range = ValueRange{1, 30},
                               .fallback = 10,
                               .integer = true};

int runLearnBench(Args& args) {
  const bool json = args.flag("--json");
  const long long episodes = kLearnEpisodes.readInteger(args);
  const double episodeSeconds = kLearnEpisodeSeconds.read(args);
  const long long parts = kLearnParts.readInteger(args);
  const std::string rewardName = args.string("--reward", "euclid");
  const long long iterations = solverIterationsOption().readInteger(args);
  const sim::Engine engine = engineOption(args);
  finishBench(args);

  const robot::Robot robot = learningReferenceRobot(static_cast<int>(parts));
  const body::BodyStats stats = body::stats(robot.body);
  const arena::Arena arena = arena::loadArena(resolveData("open", "arenas", ".json"));
  const arena::Goal goal = arena.goals.empty() ? arena::Goal{"A", -1.5, 1.5, 0.1} : arena.goals.front();
  sim::SimConfig simConfig;
  simConfig.solverIterations = static_cast<int>(iterations);
  simConfig.engine = engine;
  sim::Simulation sim(robot, arena, simConfig);

  learning::LearningConfig config;
  config.enabled = true;
  config.episodes = static_cast<int>(episodes);
  config.episodeSeconds = episodeSeconds;
  config.reward = rewardName;
  if (auto why = learning::episodeLengthProblem(config, sim.config()))
    throw UsageError("--episode-seconds: " + *why);

  // 1. The whole learning loop: physics, sensors, network, score, trace and update, reward.
  const std::uint64_t before = sim.physicsSteps();
  const auto t0 = Clock::now();
  const double c0 = threadCpuSeconds();
  const learning::LearningResult result = learning::learn(sim, robot, goal, config, 1);
  const double learnCpu = threadCpuSeconds() - c0;
  const double learnWall = secondsSince(t0);
  const auto learnSteps = static_cast<double>(sim.physicsSteps() - before);

  // 2. The same simulated time without learning (plain evaluations), for the learner's share.
  sim::EvaluateOptions plain;
  plain.seconds = episodeSeconds;
  const std::uint64_t before2 = sim.physicsSteps();
  const double c1 = threadCpuSeconds();
  for (long long e = 0; e < episodes; ++e) {
    plain.seed = static_cast<std::uint64_t>(e + 1);
    sim::runEpisode(sim, robot.brain, plain);
  }
  const double plainCpu = threadCpuSeconds() - c1;
  const auto plainSteps = static_cast<double>(sim.physicsSteps() - before2);

  // 3. The learner alone on a fixed sensor vector: its cost per control step.
  learning::OlpomdpLearner learner(robot.brain, config.alpha, config.beta);
  sim.reset(1);
  const std::vector<double> inputs(sim.sensors().begin(), sim.sensors().end());
  std::vector<double> outputs(static_cast<std::size_t>(sim.motorCount()));
  learner.beginEpisode();
  const double period = sim.config().controlPeriod();
  const double c2 = threadCpuSeconds();
  for (int k = 0; k < kLearnerSteps; ++k) {
    learner.act(inputs, k * period, outputs);
    learner.reinforce(-1e-3);
  }
  const double learnerNs = (threadCpuSeconds() - c2) * 1e9 / kLearnerSteps;

  const double done = static_cast<double>(result.episodeRewards.size());
  const double episodesPerSecond = done / learnCpu;
  const double stepsPerSecond = learnSteps / learnCpu;
  const double simulated = done * episodeSeconds;
  const double projected = learnCpu / simulated * kTargetEpisodes * kTargetEpisodeSeconds;
  const double plainStepsPerSecond = plainSteps / plainCpu;
  const double controlStepsPerEpisode = episodeSeconds / period;
  const double learnerShare = learnerNs * 1e-9 * controlStepsPerEpisode * done / learnCpu;

  if (json) {
    Json j{{"benchmark", "learn"},
           {"threads", 1},
           {"parts", stats.parts},
           {"motors", stats.motors},
           {"inputs", sim.inputCount()},
           {"trainedWeights", result.trainedWeights},
           {"reward", result.rewardUsed},
           {"episodes", done},
           {"episodeSeconds", episodeSeconds},
           {"solverIterations", iterations},
           {"engine", sim::engineName(engine)},
           {"skipped", result.skipped},
           {"valid", result.valid},
           {"cpuSeconds", learnCpu},
           {"wallSeconds", learnWall},
           {"episodesPerSecond", episodesPerSecond},
           {"physicsStepsPerSecond", stepsPerSecond},
           {"plainPhysicsStepsPerSecond", plainStepsPerSecond},
           {"learnerNanosecondsPerControlStep", learnerNs},
           {"learnerShare", learnerShare},
           {"projectedSecondsFor3000x10s", projected},
           {"targetSeconds", kTargetWallSeconds},
           {"meetsTarget", projected <= kTargetWallSeconds}};
    if (!result.valid) j["invalidReason"] = result.invalidReason;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "bench learn: one thread, reference robot of %d parts (%d motors, %d inputs, %d trained weights),\n"
      "arena open, reward %s, %.0f episodes x %g s, engine %s, %lld solver iterations\n\n",
      stats.parts, stats.motors, sim.inputCount(), result.trainedWeights, result.rewardUsed.c_str(), done,
      episodeSeconds, std::string(sim::engineName(engine)).c_str(), iterations);
  if (result.skipped) std::printf("learning skipped: %s\n", result.skipReason.c_str());
  if (!result.valid) std::printf("learning diverged: %s\n", result.invalidReason.c_str());
  std::printf("(rates per second of this thread's CPU time)\n");
  std::printf("learning:            %9.1f episodes/s  %10.0f physics steps/s  (%.2f s CPU, %.2f s wall)\n",
              episodesPerSecond, stepsPerSecond, learnCpu, learnWall);
  std::printf("plain evaluation:    %9.1f episodes/s  %10.0f physics steps/s\n", done / plainCpu,
              plainStepsPerSecond);
  std::printf(
      "learner alone:       %9.0f ns per control step (network, score, trace, update): %.1f%% of learning\n",
      learnerNs, 100.0 * learnerShare);
  std::printf("3000 x 10 s episodes: %.1f s projected (target <= %.0f s): %s\n", projected,
              kTargetWallSeconds, projected <= kTargetWallSeconds ? "met" : "NOT met");
  return 0;
}

const bool kBenchLearnRegistered = registerBenchmark(
    {"learn", "lifetime learning episodes/s, learner cost, 3000 x 10 s projection",
     benchUsage(
         "usage: recolab-cli bench learn [--episodes N] [--episode-seconds S] [--parts P] [--reward R]\n"
         "                              [--iterations N] [--engine E] [--json]\n"
         "  OLPOMDP learning of a generated reference robot (P parts, feed-forward brain; fixed seed) on "
         "the\n"
         "  'open' arena: N episodes of S simulated seconds on one thread. Reports episodes/s and physics\n"
         "  steps/s including the learner, the same simulated time without learning, the learner's own cost\n"
         "  per control step, and the projected time for the target budget of 3000 episodes x 10 s (target:\n"
         "  20 s, about 300,000 physics steps/s). Rates use the thread's CPU time, so a busy machine does\n"
         "  not distort them (wall time is printed too). --iterations shows the speed/accuracy trade.\n",
         {&kLearnEpisodes, &kLearnEpisodeSeconds, &kLearnParts, &solverIterationsOption()},
         "  --reward R       the reward learned (default euclid)\n"
         "  --engine E       physics engine: recolab (ReCoLab's own, default) or bullet (the reference)\n"
         "  --json           print one JSON object instead of the report\n"),
     runLearnBench});

}  // namespace
}  // namespace recolab::cli
