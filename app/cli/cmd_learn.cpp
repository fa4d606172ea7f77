// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli learn: ReCoAl lifetime learning (OLPOMDP) of one robot's brain in an arena; prints the reward
// of every episode (or a JSON summary) and writes the learned robot.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "field_options.hpp"
#include "progress.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/reward.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {
namespace {

// Episodes averaged for the "first" and "last" mean rewards of the summary.
constexpr int kSummaryWindow = 100;
// Progress lines when piped: one per tenth of the episodes (one per episode when there are fewer).
constexpr int kProgressLines = 10;

int runLearn(Args& args) {
  const std::string arenaName = args.string("--arena", "open");
  const auto goalText = args.option("--goal");
  // The learning fields: defaults, ranges and choices from the experiment's parameter table.
  learning::LearningConfig config;
  config.enabled = true;
  config.episodes = static_cast<int>(fieldInteger(args, "--episodes", "/learning/episodes"));
  config.episodeSeconds = fieldNumber(args, "--episode-seconds", "/learning/episodeSeconds");
  config.alpha = fieldNumber(args, "--alpha", "/learning/alpha");
  config.beta = fieldNumber(args, "--beta", "/learning/beta");
  config.reward = fieldChoice(args, "--reward", "/learning/reward");
  config.method = fieldChoice(args, "--method", "/learning/method");
  config.explorationSigma = fieldNumber(args, "--sigma", "/learning/explorationSigma");
  config.baselineSteps = static_cast<int>(fieldInteger(args, "--baseline-steps", "/learning/baselineSteps"));
  const long long seed = args.integer("--seed", 1);
  const auto output = args.option("--output", "-o");
  const bool json = args.flag("--json");
  const auto csvFile = args.option("--csv");
  sim::SimConfig simConfig;
  simConfig.engine = engineOption(args);
  // Progress goes to stderr, so a terminal is what stderr is: stdout may be a file of --json.
  ProgressReporter progress(progressOption(args, stderrIsTerminal()), stderr);
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one robot file");
  if (seed < 0) throw UsageError("--seed: must not be negative, got " + std::to_string(seed));
  if (auto why = learning::episodeLengthProblem(config, simConfig))
    throw UsageError("--episode-seconds: " + *why);

  const robot::Robot robot = robot::loadRobot(pos[0]);
  if (auto why = brain::checkBrainMatchesBody(robot.brain, robot.body)) throw Error(pos[0] + ": " + *why);
  const arena::Arena arena = arena::loadArena(resolveData(arenaName, "arenas", ".json"));
  arena::Goal goal;
  if (goalText) {
    goal = arena::parseGoal(*goalText, arena);
  } else if (!arena.goals.empty()) {
    goal = arena.goals.front();
  } else {
    throw UsageError("--goal: the arena '" + arena.name + "' names no goal; give one as NAME or X,Y");
  }

  sim::Simulation simulation(robot, arena, simConfig);
  progress.event({{"event", "start"}, {"command", "learn"}, {"robot", pos[0]}, {"of", config.episodes}});
  const int every = std::max(1, config.episodes / kProgressLines);
  float best = 0;
  const auto onEpisode = [&](int episode, float reward) {
    const int done = episode + 1;
    best = done == 1 ? reward : std::max(best, reward);
    const double eta = progress.eta(static_cast<double>(done) / config.episodes);
    if (progress.json()) {
      progress.event({{"event", "episode"},
                      {"episode", done},
                      {"of", config.episodes},
                      {"reward", reward},
                      {"best", best},
                      {"etaSeconds", secondsOrNull(eta)}});
      return;
    }
    char text[256];
    if (progress.bar()) {
      std::snprintf(text, sizeof text, "learn %s %d/%d episodes, reward %.4g, best %.4g, ETA %s",
                    progressBar(static_cast<double>(done) / config.episodes).c_str(), done, config.episodes,
                    static_cast<double>(reward), static_cast<double>(best), formatDuration(eta).c_str());
      progress.status(text);
    } else if (done % every == 0 || done == config.episodes) {
      std::snprintf(text, sizeof text, "learn: episode %d/%d, reward %.6g, best %.6g, ETA %s", done,
                    config.episodes, static_cast<double>(reward), static_cast<double>(best),
                    formatDuration(eta).c_str());
      progress.line(text);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  const learning::LearningResult result =
      learning::learn(simulation, robot, goal, config, static_cast<std::uint64_t>(seed), onEpisode);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.clear();
  progress.event({{"event", "done"},
                  {"status", "finished"},
                  {"episodes", result.episodeRewards.size()},
                  {"skipped", result.skipped},
                  {"valid", result.valid}});
  const auto done = static_cast<double>(result.episodeRewards.size());
  const double perSecond = wall > 0 ? done / wall : 0.0;

  if (output) {
    robot::Robot learned = robot;
    learned.brain = result.learned;
    if (!result.skipped) learned.provenance.origin = "learned";
    robot::saveRobot(*output, learned);
  }

  if (csvFile) {
    std::ofstream csv(*csvFile);
    if (!csv) throw Error(*csvFile + ": cannot write");
    csv << "episode,reward\n";
    csv.precision(17);
    for (std::size_t e = 0; e < result.episodeRewards.size(); ++e)
      csv << e + 1 << "," << static_cast<double>(result.episodeRewards[e]) << "\n";
    if (!csv.flush()) throw Error(*csvFile + ": cannot write");
  }

  const double first = learning::meanFirstRewards(result, kSummaryWindow);
  const double last = learning::meanLastRewards(result, kSummaryWindow);
  if (json) {
    Json j{{"robot", pos[0]},
           {"arena", arena.name},
           {"goal", {{"name", goal.name}, {"x", goal.x}, {"y", goal.y}}},
           {"config", learning::toJson(config)},
           {"seed", seed},
           {"skipped", result.skipped},
           {"valid", result.valid},
           {"rewardUsed", result.rewardUsed},
           {"trainedWeights", result.trainedWeights},
           {"episodes", result.episodeRewards.size()},
           {"episodeRewards", result.episodeRewards},
           {"window", kSummaryWindow},
           {"firstMeanReward", first},
           {"lastMeanReward", last},
           {"episodesPerSecond", perSecond},
           {"wallSeconds", wall}};
    if (result.skipped) j["skipReason"] = result.skipReason;
    if (!result.valid) j["invalidReason"] = result.invalidReason;
    if (!result.rewardNote.empty()) j["rewardNote"] = result.rewardNote;
    if (output) j["output"] = *output;
    std::cout << j.dump(2) << "\n";
    return 0;
  }

  std::printf(
      "robot %s in arena %s, goal %s (%.3f, %.3f); reward %s, alpha %g, beta %g, %d x %g s episodes, seed "
      "%lld\n",
      robot.name.c_str(), arena.name.c_str(), goal.name.c_str(), goal.x, goal.y, result.rewardUsed.c_str(),
      config.alpha, config.beta, config.episodes, config.episodeSeconds, seed);
  if (config.method != learning::LearningConfig{}.method)
    std::printf("method %s, sigma %g, baseline %d steps\n", config.method.c_str(), config.explorationSigma,
                config.baselineSteps);
  if (!result.rewardNote.empty()) std::printf("note: %s\n", result.rewardNote.c_str());
  if (result.skipped) {
    std::printf("learning skipped: %s\n", result.skipReason.c_str());
  } else {
    std::printf("trained weights: %d\n", result.trainedWeights);
    for (std::size_t e = 0; e < result.episodeRewards.size(); ++e)
      std::printf("episode %zu reward %.6g\n", e + 1, static_cast<double>(result.episodeRewards[e]));
    std::printf("mean reward, first %d episodes: %.6g; last %d: %.6g\n", kSummaryWindow, first,
                kSummaryWindow, last);
    std::printf("%.0f episodes in %.2f s (%.1f episodes/s)\n", done, wall, perSecond);
  }
  std::printf("valid: %s\n", result.valid ? "yes" : ("no: " + result.invalidReason).c_str());
  if (output) std::printf("learned robot: %s\n", output->c_str());
  return 0;
}

// The learning options' lines come from the experiment's parameter table (field_options.hpp).
std::string learnUsage() {
  constexpr int kColumn = 25;
  const auto choices = [](const char* pointer) {
    std::string out;
    for (const auto& c : evolution::findParameter(pointer)->choices) out += (out.empty() ? "" : "|") + c;
    return out;
  };
  return "usage: recolab-cli learn ROBOT.json [--arena ARENA] [--goal G] [--episodes N] [--episode-seconds "
         "S]\n"
         "                         [--alpha A] [--beta B] [--reward " +
         choices("/learning/reward") + "] [--seed S]\n                         [--method " +
         choices("/learning/method") +
         "] [--sigma SIGMA] [--baseline-steps TAU]\n"
         "                         [-o LEARNED.json] [--csv REWARDS.csv] [--engine E] [--json]\n"
         "                         [--progress auto|bar|lines|json|none]\n\n"
         "Runs OLPOMDP (thesis Algorithm 4) on ROBOT.json: N episodes of S simulated seconds, each starting "
         "from\n"
         "the arena's start pose with the weights the previous episode ended with; every control step the\n"
         "eligibility trace z <- beta z + grad(pi)/pi and the weights theta <- theta + alpha r z are "
         "updated.\n"
         "Feed-forward brains use backpropagation (Eqs. 5.1-5.22); recurrent brains the thesis's simplified\n"
         "per-neuron error. Gains, biases and oscillator parameters are not trained. A brain whose weights "
         "are\n"
         "all zero is not trained (bootstrapping). With --method stochastic (feed-forward brains only) each\n"
         "output is sampled a = y + SIGMA*N(0,1) (the servo gets a clamped to [0,1]), the score is\n"
         "grad log pi(a) = (a - y)/SIGMA^2 dy/dtheta and theta <- theta + alpha (r - b) z, b a running mean "
         "of\n"
         "the reward; the learned brain is the deterministic y. See docs/learning.md. The learning options'\n"
         "meanings, ranges and defaults are the experiment file's \"learning\" fields "
         "(docs/parameters.md).\n\n"
         "  --arena ARENA          shipped arena name or JSON file (default open)\n"
         "  --goal G               goal name in the arena, or X,Y in metres (default: the arena's first "
         "goal)\n" +
         fieldHelp("--episodes", "N", "/learning/episodes", kColumn) +
         fieldHelp("--episode-seconds", "S", "/learning/episodeSeconds", kColumn) +
         fieldHelp("--alpha", "A", "/learning/alpha", kColumn) +
         fieldHelp("--beta", "B", "/learning/beta", kColumn) +
         fieldHelp("--reward", "R", "/learning/reward", kColumn) +
         fieldHelp("--method", "M", "/learning/method", kColumn) +
         fieldHelp("--sigma", "SIGMA", "/learning/explorationSigma", kColumn, "stochastic: ") +
         fieldHelp("--baseline-steps", "TAU", "/learning/baselineSteps", kColumn, "stochastic: ") +
         "  --seed S               seed of the per-episode noise streams (default 1)\n"
         "  -o, --output FILE      write the robot with the learned brain (ReCoLab JSON)\n"
         "  --json                 print a JSON summary instead of one line per episode: mean reward of the "
         "first\n"
         "                         and last 100 episodes, every episode's reward (episodeRewards), skipped,\n"
         "                         valid, episodes per second\n"
         "  --csv FILE             write every episode's reward to FILE (episode,reward, full precision)\n"
         "  --engine E             physics engine: recolab (ReCoLab's own, default) or bullet (the "
         "reference)\n"
         "  --progress MODE        on stderr: auto (default: a bar when stderr is a terminal, else a line "
         "per\n"
         "                         tenth of the episodes), bar, lines, json (JSON Lines: start, one episode "
         "event\n"
         "                         per episode with its reward and the best so far, done; docs/analysis.md) "
         "or\n"
         "                         none. stdout (the episode lines, --json) is the same whatever the mode\n";
}

const bool kLearnRegistered =
    registerCommand({"learn", "lifetime learning (ReCoAl, OLPOMDP) of a robot's brain in an arena", "",
                     runLearn, learnUsage});

}  // namespace
}  // namespace recolab::cli
