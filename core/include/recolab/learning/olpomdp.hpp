// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file OLPOMDP (Baxter & Bartlett), as the thesis's Algorithm 4 runs it, in two layers:
/// - OlpomdpLearner: the policy and its update, with no simulator (lines 7, 9–13), so a step can be checked
///   by hand with a known reward;
/// - LearningSession: the learner wired to a Simulation and a Reward, one episode (lines 3–15) at a time.
/// learn() (learning.hpp) runs a LearningSession for all episodes. Neither allocates per control step.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "recolab/brain/network.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/learning/gradient.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/reward.hpp"

namespace recolab::learning {

/// "thesis" / "stochastic"; throws Error for another name.
LearningMethod learningMethod(const std::string& name);

/// The policy π(θ, y) (the brain's network) and the OLPOMDP update of its trained weights θ.
///
/// Stochastic method: every non-oscillator output k samples a_k = μ_k + σ ε_k, ε_k ~ N(0, 1) from the
/// learner's own Rng (seedExploration), μ = the network's output; the servo gets a_k clamped to [0, 1]
/// (the policy is the unclamped Gaussian, the clamp is part of the environment). The score is
/// ∇θ log π(a|s) = Σ_k (a_k − μ_k)/σ² ∂μ_k/∂θ, by the same backpropagation as the thesis's score
/// (PolicyGradient::computeFor). The reward baseline b starts at the episode's first reward and follows
/// b ← b + (r − b)/τ after each update, so θ ← θ + α (r − b) z uses the baseline of the rewards before r.
class OlpomdpLearner {
 public:
  /// θ_0 = the genome's weights; the thesis's method. Throws Error if the genome cannot be built into a
  /// network.
  OlpomdpLearner(const brain::BrainGenome& brain, double alpha, double beta);
  /// The method, α, β, σ and τ of `config`. Throws Error for the stochastic method on a recurrent brain
  /// (its score is not a gradient).
  OlpomdpLearner(const brain::BrainGenome& brain, const LearningConfig& config);

  /// Line 7: z = 0, the network's neuron states cleared, and (stochastic) the baseline forgotten (θ is kept
  /// across episodes).
  void beginEpisode();
  /// Seeds the exploration noise (stochastic method; the thesis's draws nothing).
  void seedExploration(std::uint64_t seed) { rng_.seedWith(seed); }
  /// Lines 9–10: u_t = π(θ, y_t) at time `t` (s) into `outputs`; also computes the score there (thesis:
  /// ∇π/π as the thesis defines it; stochastic: the action is sampled, `outputs` gets it clamped to [0, 1],
  /// the score is ∇log π of the unclamped action).
  void act(std::span<const double> inputs, double t, std::span<double> outputs);
  /// Lines 11–13: with the reward r(i_{t+1}) of the step just taken, z ← βz + score, θ ← θ + α r z
  /// (stochastic: θ ← θ + α (r − b) z, then b ← b + (r − b)/τ).
  /// Returns false (and leaves θ unchanged) if θ would stop being finite.
  bool reinforce(double reward);

  LearningMethod method() const { return method_; }
  /// Stochastic: μ (the deterministic outputs) and the sampled actions a of the last act(); the baseline b
  /// the next reinforce() compares its reward with (meaningless before the episode's first reward).
  const Eigen::VectorXd& means() const { return means_; }
  const Eigen::VectorXd& actions() const { return actions_; }
  double baseline() const { return baseline_; }
  /// The factor of z in the last reinforce(): r (thesis) or r − b (stochastic).
  double lastAdvantage() const { return advantage_; }

  int parameterCount() const { return gradient_.size(); }
  const Eigen::VectorXd& theta() const { return theta_; }
  const Eigen::VectorXd& trace() const { return z_; }
  /// The score of the last act().
  const Eigen::VectorXd& score() const { return score_; }
  const PolicyGradient& gradient() const { return gradient_; }
  const brain::Network& network() const { return net_; }

  /// Replaces θ (size K) and writes it into the network.
  void setTheta(const Eigen::VectorXd& theta);

  /// The genome with θ written into its connection weights (everything else unchanged).
  brain::BrainGenome learnedBrain() const;

 private:
  brain::BrainGenome genome_;
  brain::Network net_;
  PolicyGradient gradient_;
  LearningMethod method_ = LearningMethod::Thesis;
  double alpha_, beta_;
  double sigma_ = 0.1, tau_ = 25.0;
  double baseline_ = 0.0, advantage_ = 0.0;
  bool haveBaseline_ = false;
  Rng rng_;
  Eigen::VectorXd theta_, z_, score_, next_;
  Eigen::VectorXd means_, actions_;  // stochastic: μ and a per output
};

/// One robot's learning run: a Simulation, a Reward and the learner, episode by episode.
class LearningSession {
 public:
  /// `sim` must outlive the session and be built for the robot whose brain is `brain`; `body` (optional)
  /// lets the "sensor" reward find the IR sensors. Throws Error on a brain/simulation mismatch or an
  /// unknown reward.
  LearningSession(sim::Simulation& sim, const brain::BrainGenome& brain, const body::Body* body,
                  const arena::Goal& goal, const LearningConfig& config, std::uint64_t seed);

  /// Control steps per episode (episodeSeconds at the simulation's actuation rate, at least 1).
  int stepsPerEpisode() const { return steps_; }
  /// Starts episode `episode` (0-based): resets the simulation with this episode's seed, z = 0.
  void beginEpisode(int episode);
  /// One control step of the current episode (sense, act, reward, update). Returns false if the simulation
  /// diverged or θ stopped being finite (see valid()).
  bool step();
  /// Runs the remaining steps of the current episode; returns its total reward. If the episode fails, θ is
  /// restored to its value at the start of the episode.
  double finishEpisode();

  double episodeReward() const { return episodeReward_; }
  double lastReward() const { return lastReward_; }
  int stepInEpisode() const { return stepIndex_; }
  std::span<const double> outputs() const { return outputs_; }
  bool valid() const { return valid_; }
  const std::string& invalidReason() const { return invalidReason_; }
  const OlpomdpLearner& learner() const { return learner_; }
  const Reward& reward() const { return *reward_; }

  /// Per-episode seed for sim.reset (derived from the session seed; Purpose::Learning).
  static std::uint64_t episodeSeed(std::uint64_t seed, int episode);

  /// Where the motor outputs of the next episodes are recorded (nullptr: not recorded). The buffer must hold
  /// recordSteps × motors floats (row-major, one row per control step); later steps are not recorded.
  void recordInto(float* buffer, int recordSteps) {
    record_ = buffer;
    recordSteps_ = recordSteps;
  }
  /// Rows written into the record buffer in the current episode.
  int recordedRows() const { return recordedRows_; }

 private:
  void fail(const std::string& why);

  sim::Simulation& sim_;
  OlpomdpLearner learner_;
  std::unique_ptr<Reward> reward_;
  std::uint64_t seed_;
  Eigen::VectorXd thetaAtStart_;
  int steps_ = 1;
  int episode_ = 0;
  int stepIndex_ = 0;
  int recordedRows_ = 0;
  std::vector<double> outputs_;
  double episodeReward_ = 0.0, lastReward_ = 0.0;
  bool valid_ = true;
  std::string invalidReason_;
  float* record_ = nullptr;
  int recordSteps_ = 0;
};

}  // namespace recolab::learning
