// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file ReCoAl lifetime learning (OLPOMDP, thesis Algorithm 4, SPEC §6): before its fitness evaluation a
/// robot learns its controller's weights with a policy gradient; the learned weights can be written back
/// into its genome (Lamarckian) or not (Baldwinian).
///
/// Evaluator contract (see docs/learning.md): the fitness trials after learning always run the *learned*
/// brain (Algorithm 4 lines 19–20, "update weights from θ_ep"). `LearningConfig::writeBack` only decides what
/// the population keeps and children inherit: the learned brain (Lamarckian, true) or the evolved one
/// (Baldwinian, false). `inheritedBrain()` implements that choice.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/range.hpp"
#include "recolab/common/words.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::learning {

/// Learning settings, part of the experiment file ("learning": {...}).
struct LearningConfig {
  bool enabled = false;           ///< off = "standard EA"
  int episodes = 3000;            ///< EP
  double episodeSeconds = 10.0;   ///< s per episode
  double alpha = 0.01;            ///< learning rate
  double beta = 0.95;             ///< eligibility-trace discount
  std::string reward = "euclid";  ///< euclid (Eq. 5.23) | steer (Eq. 5.24) | sensor (Eq. 5.25)
  bool writeBack = true;          ///< Lamarckian (true) or Baldwinian (false)
  int recordMotorSteps = 250;     ///< control steps of motor signals kept for the first and last episode
  /// Update rule (docs/learning.md, "The stochastic method"):
  /// - "thesis": Algorithm 4 as the thesis runs it — deterministic policy, score ∇E of the Eq. 5.22 targets,
  ///   θ ← θ + α r z;
  /// - "stochastic": OLPOMDP for a Gaussian policy a = μ(θ, s) + σε (feed-forward brains only), score
  ///   ∇log π(a|s) = (a − μ)/σ² ∂μ/∂θ, θ ← θ + α (r − b) z with a running-mean reward baseline b.
  std::string method = "thesis";
  double explorationSigma = 0.1;  ///< "stochastic": σ of the action noise, in output units ([0,1] range)
  int baselineSteps = 25;         ///< "stochastic": τ of the baseline b ← b + (r − b)/τ, control steps
  bool operator==(const LearningConfig&) const = default;
};
/// The range of every number of the "learning" object, stated once: learningConfigFromJson() checks them and
/// the experiment's parameter table (evolution/parameters.hpp), whence the workbench's hints and
/// docs/parameters.md, states them.
namespace ranges {
inline constexpr ValueRange kEpisodes{1.0, 1e8};
inline constexpr ValueRange kEpisodeSeconds{0.0, sim::kMaxSeconds, true};  ///< an hour at most, as a trial
inline constexpr ValueRange kAlpha{0.0, sim::ranges::kUnbounded};
inline constexpr ValueRange kBeta{0.0, 1.0, true};
inline constexpr ValueRange kRecordMotorSteps{0.0, 1e6};
inline constexpr ValueRange kExplorationSigma{0.0, 1.0, true};
inline constexpr ValueRange kBaselineSteps{1.0, 1e6};
}  // namespace ranges

/// The update rule (LearningConfig::method).
enum class LearningMethod {
  Thesis,      ///< "thesis": deterministic policy, score ∇E (Eq. 5.22 targets), θ ← θ + α r z
  Stochastic,  ///< "stochastic": Gaussian policy, score ∇log π(a|s), θ ← θ + α (r − b) z
};
/// The methods' words (common/words.hpp), "thesis" first (the default).
inline constexpr EnumWord<LearningMethod> kLearningMethodWords[] = {
    {LearningMethod::Thesis, "thesis"}, {LearningMethod::Stochastic, "stochastic"}};
/// The method names, "thesis" first (the default).
inline std::vector<std::string> learningMethodNames() {
  return currentWords(kLearningMethodWords);
}
/// The method a LearningConfig::method word names; nullopt for another word.
inline std::optional<LearningMethod> learningMethodFromName(std::string_view name) {
  return fromWord(kLearningMethodWords, name);
}
/// Whether `method` names the stochastic method: the one whose σ (explorationSigma) and τ (baselineSteps)
/// apply, and whose score is a gradient only for a feed-forward brain.
inline bool isStochastic(std::string_view method) {
  return learningMethodFromName(method) == LearningMethod::Stochastic;
}
Json toJson(const LearningConfig& c);
/// Every field optional (defaults above). Throws FieldError for episodes < 1, episodeSeconds ≤ 0,
/// alpha < 0, beta outside (0, 1], recordMotorSteps < 0, an unknown reward or method name,
/// explorationSigma outside (0, 1] or baselineSteps < 1.
LearningConfig learningConfigFromJson(const JsonCursor& c);
/// Why an episode of `c` would run no control step at `sim`'s control period (it rounds to none, as an
/// evaluation of sim.seconds does in sim::timeProblem); nullopt when it runs at least one. Checked for
/// experiments with learning on (/learning/episodeSeconds), `recolab-cli learn` and `bench learn`.
std::optional<std::string> episodeLengthProblem(const LearningConfig& c, const sim::SimConfig& sim);

/// What learning did for one robot.
struct LearningResult {
  bool skipped = false;  ///< all-zero weights (bootstrapping) or learning disabled
  std::string skipReason;
  std::vector<float> episodeRewards;  ///< total reward per episode
  /// Motor outputs of the first and last episode: recordMotorSteps × motors, row-major.
  std::vector<float> firstEpisodeMotors, lastEpisodeMotors;
  int motors = 0;
  brain::BrainGenome learned;  ///< the brain after learning (== input brain if skipped)
  bool valid = true;           ///< false if the simulation diverged during learning
  std::string invalidReason;
  /// The reward actually used, and why if it differs from the configured one (e.g. "sensor" on a robot
  /// without IR sensors falls back to "steer").
  std::string rewardUsed;
  std::string rewardNote;
  int trainedWeights = 0;  ///< K, the number of weights OLPOMDP adjusts
  bool operator==(const LearningResult&) const = default;
};
Json toJson(const LearningResult& r);
LearningResult learningResultFromJson(const JsonCursor& c);

/// Called after each completed episode with its index (0, 1, ...) and total reward (as stored in
/// `LearningResult::episodeRewards`), for progress displays; it cannot change the result.
using EpisodeObserver = std::function<void(int episode, float reward)>;

/// Runs OLPOMDP on `sim` (built for the robot, reset per episode) starting from `brain`. Deterministic in
/// `seed`. Allocates nothing per control step. `onEpisode`, if set, is called after every episode. Without
/// the body, the "sensor" reward cannot know where the IR sensors look and falls back to "steer" (noted in
/// the result); use the Robot overload for it. Throws Error if the brain does not match the simulation's
/// inputs/outputs or the reward is unknown.
LearningResult learn(sim::Simulation& sim, const brain::BrainGenome& brain, const arena::Goal& goal,
                     const LearningConfig& config, std::uint64_t seed, const EpisodeObserver& onEpisode = {});
/// Same, for a whole robot: its brain is learned, its body tells the "sensor" reward where the IR sensors
/// point. `sim` must have been built for `robot`.
LearningResult learn(sim::Simulation& sim, const robot::Robot& robot, const arena::Goal& goal,
                     const LearningConfig& config, std::uint64_t seed, const EpisodeObserver& onEpisode = {});

/// The brain the population keeps after learning: `result.learned` if `config.writeBack` (Lamarckian) and
/// learning ran validly, else `original` (Baldwinian, skipped or diverged).
const brain::BrainGenome& inheritedBrain(const brain::BrainGenome& original, const LearningResult& result,
                                         const LearningConfig& config);

/// Mean of the first / last `window` episode rewards (fewer if there are fewer episodes; 0 if none).
double meanFirstRewards(const LearningResult& r, int window);
double meanLastRewards(const LearningResult& r, int window);

/// Names of the registered rewards.
std::vector<std::string> rewardNames();

}  // namespace recolab::learning
