// SPDX-License-Identifier: GPL-3.0-or-later
// OLPOMDP as the thesis's Algorithm 4 runs it: the learner (policy + update), the session that wires it to a
// simulation and a reward, and learn() that runs every episode and collects the result.

#include "recolab/learning/olpomdp.hpp"

#include <algorithm>
#include <cmath>

#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"

namespace recolab::learning {

// ---------------------------------------------------------------------------------------------------------
// OlpomdpLearner

LearningMethod learningMethod(const std::string& name) {
  if (auto m = learningMethodFromName(name)) return *m;
  throw Error("unknown learning method '" + name + "' (known: " + wordList(kLearningMethodWords) + ")");
}

OlpomdpLearner::OlpomdpLearner(const brain::BrainGenome& brain, double alpha, double beta)
    : genome_(brain), net_(brain), gradient_(net_), alpha_(alpha), beta_(beta) {
  gradient_.readTheta(net_, theta_);  // line 5: θ_0 from the evolver
  z_ = Eigen::VectorXd::Zero(gradient_.size());
  score_ = Eigen::VectorXd::Zero(gradient_.size());
  next_ = Eigen::VectorXd::Zero(gradient_.size());
  means_ = Eigen::VectorXd::Zero(net_.outputCount());
  actions_ = Eigen::VectorXd::Zero(net_.outputCount());
}

OlpomdpLearner::OlpomdpLearner(const brain::BrainGenome& brain, const LearningConfig& config)
    : OlpomdpLearner(brain, config.alpha, config.beta) {
  method_ = learningMethod(config.method);
  sigma_ = config.explorationSigma;
  tau_ = static_cast<double>(std::max(1, config.baselineSteps));
  if (method_ == LearningMethod::Stochastic && gradient_.model() != ScoreModel::Backprop)
    throw Error(
        "learning method 'stochastic' needs a feed-forward brain (ffn): a recurrent brain's score "
        "is the thesis's simplified error, not a gradient");
  if (!(sigma_ > 0.0)) throw Error("explorationSigma must be positive");
}

void OlpomdpLearner::beginEpisode() {
  z_.setZero();  // line 7
  net_.reset();  // a fresh episode starts from rest, like a fresh evaluation
  haveBaseline_ = false;
}

void OlpomdpLearner::act(std::span<const double> inputs, double t, std::span<double> outputs) {
  gradient_.beforeStep(net_, inputs);
  net_.step(inputs, t, outputs);  // line 10: u_t = π(θ, y_t)
  if (method_ == LearningMethod::Thesis) {
    gradient_.compute(net_, score_);  // ∇π/π at (θ, y_t), used by line 12
    return;
  }
  // Stochastic: a = μ + σε per output (oscillator outputs do not depend on θ: no noise); the servo gets a
  // clamped to the output range; the score is ∇log N(a; μ, σ²) = −(1/σ²) ∇ ½ Σ (a − μ)².
  const int firstOut = net_.inputCount() + net_.hiddenCount();
  for (int k = 0; k < net_.outputCount(); ++k) {
    const auto o = static_cast<std::size_t>(k);
    const double mu = outputs[o];
    const double a = net_.isOscillator(firstOut + k) ? mu : mu + sigma_ * rng_.normal();
    means_[k] = mu;
    actions_[k] = a;
    outputs[o] = std::clamp(a, 0.0, 1.0);
  }
  gradient_.computeFor(net_, actions_, -1.0 / (sigma_ * sigma_), score_);
}

bool OlpomdpLearner::reinforce(double reward) {
  z_ = beta_ * z_ + score_;  // line 12 (coefficient-wise, in place)
  if (method_ == LearningMethod::Thesis) {
    next_ = theta_ + (alpha_ * reward) * z_;  // line 13
    advantage_ = reward;
  } else {
    if (!haveBaseline_) {  // the episode's first reward: nothing to compare it with yet
      baseline_ = reward;
      haveBaseline_ = true;
    }
    advantage_ = reward - baseline_;
    next_ = theta_ + (alpha_ * advantage_) * z_;
    baseline_ += (reward - baseline_) / tau_;
  }
  if (!next_.allFinite()) return false;
  theta_.swap(next_);  // swaps storage, no copy or allocation
  gradient_.writeTheta(theta_, net_);
  return true;
}

void OlpomdpLearner::setTheta(const Eigen::VectorXd& theta) {
  theta_ = theta;
  gradient_.writeTheta(theta_, net_);
}

brain::BrainGenome OlpomdpLearner::learnedBrain() const {
  brain::BrainGenome g = genome_;
  net_.writeWeightsTo(g);
  return g;
}

// ---------------------------------------------------------------------------------------------------------
// LearningSession

LearningSession::LearningSession(sim::Simulation& sim, const brain::BrainGenome& brain,
                                 const body::Body* body, const arena::Goal& goal,
                                 const LearningConfig& config, std::uint64_t seed)
    : sim_(sim), learner_(brain, config), seed_(seed) {
  const brain::Network& net = learner_.network();
  if (net.inputCount() != sim.inputCount() || net.outputCount() != sim.motorCount()) {
    throw Error("brain does not match the body: it has " + std::to_string(net.inputCount()) + " inputs and " +
                std::to_string(net.outputCount()) + " outputs, the body " + std::to_string(sim.inputCount()) +
                " sensor values and " + std::to_string(sim.motorCount()) + " motors");
  }
  RewardContext context;
  context.goal = goal;
  context.motors = sim.motorCount();
  if (body) {
    context.bodyKnown = true;
    context.irSensors = irSensorDirections(*body);
  }
  reward_ = makeReward(config.reward, context);
  const sim::SimConfig& sc = sim.config();
  const double period = sc.controlPeriod();
  steps_ = std::max(1, static_cast<int>(std::lround(config.episodeSeconds / period)));
  outputs_.assign(static_cast<std::size_t>(sim.motorCount()), 0.5);
  thetaAtStart_ = learner_.theta();
}

std::uint64_t LearningSession::episodeSeed(std::uint64_t seed, int episode) {
  return deriveSeed(seed, static_cast<std::uint64_t>(episode), Purpose::Learning);
}

void LearningSession::beginEpisode(int episode) {
  episode_ = episode;
  sim_.reset(episodeSeed(seed_, episode));  // line 4: initial state, simulator initialised with the robot
  learner_.beginEpisode();                  // line 7 (θ carries over: line 6)
  // Stochastic method: the exploration noise, a stream of its own (the thesis's method draws nothing).
  learner_.seedExploration(deriveSeed(seed_, static_cast<std::uint64_t>(episode), Purpose::Learning, 1));
  reward_->begin(sim_);
  thetaAtStart_ = learner_.theta();  // same size every episode: no allocation
  stepIndex_ = 0;
  recordedRows_ = 0;
  episodeReward_ = 0.0;
  lastReward_ = 0.0;
}

bool LearningSession::step() {
  if (!valid_ || stepIndex_ >= steps_) return false;
  // Lines 9–10: observe y_t, act u_t = π(θ, y_t).
  learner_.act(sim_.sensors(), sim_.time(), outputs_);
  sim_.setMotorTargets(outputs_);
  if (record_ && stepIndex_ < recordSteps_) {
    float* row = record_ + static_cast<std::size_t>(stepIndex_) * outputs_.size();
    for (std::size_t m = 0; m < outputs_.size(); ++m) row[m] = static_cast<float>(outputs_[m]);
    recordedRows_ = stepIndex_ + 1;
  }
  if (!sim_.stepControl()) {
    fail("simulation diverged: " + sim_.invalidReason());
    return false;
  }
  // Line 11: r(i_{t+1}); lines 12–13: trace and policy update.
  lastReward_ = reward_->reward(sim_, outputs_);
  episodeReward_ += lastReward_;
  if (!std::isfinite(lastReward_) || !learner_.reinforce(lastReward_)) {
    fail("a weight or the reward became non-finite (learning rate too large?)");
    return false;
  }
  ++stepIndex_;
  return true;
}

double LearningSession::finishEpisode() {
  while (step()) {
  }
  return episodeReward_;
}

void LearningSession::fail(const std::string& why) {
  valid_ = false;
  invalidReason_ = "learning episode " + std::to_string(episode_ + 1) + ", step " +
                   std::to_string(stepIndex_ + 1) + ": " + why;
  learner_.setTheta(thetaAtStart_);  // keep the last complete episode's weights
}

// ---------------------------------------------------------------------------------------------------------
// learn()

namespace {

LearningResult learnImpl(sim::Simulation& sim, const brain::BrainGenome& brain, const body::Body* body,
                         const arena::Goal& goal, const LearningConfig& config, std::uint64_t seed,
                         const EpisodeObserver& onEpisode) {
  LearningResult result;
  result.learned = brain;
  result.motors = sim.motorCount();
  result.rewardUsed = config.reward;
  if (!config.enabled) {
    result.skipped = true;
    result.skipReason = "learning disabled";
    return result;
  }
  if (brain::allWeightsZero(brain)) {
    // Thesis §5.1, "bootstrapping": an all-zero network cannot learn usefully; save the time.
    result.skipped = true;
    result.skipReason = "all connection weights are zero (bootstrapping, thesis §5.1)";
    return result;
  }
  if (isStochastic(config.method) && brain.kind != brain::BrainKind::FeedForward) {
    result.skipped = true;
    result.skipReason = "learning method 'stochastic' needs a feed-forward brain (ffn)";
    return result;
  }
  LearningSession session(sim, brain, body, goal, config, seed);
  result.trainedWeights = session.learner().parameterCount();
  result.rewardUsed = session.reward().name();
  result.rewardNote = session.reward().note();
  if (result.trainedWeights == 0) {
    result.skipped = true;
    result.skipReason = "no trainable weights (no connection into a sigmoid neuron)";
    return result;
  }

  const std::size_t motors = static_cast<std::size_t>(result.motors);
  const int recordRows = std::min(config.recordMotorSteps, session.stepsPerEpisode());
  std::vector<float> first(static_cast<std::size_t>(recordRows) * motors);
  std::vector<float> last(first.size());
  result.episodeRewards.reserve(static_cast<std::size_t>(config.episodes));
  int firstRows = 0, lastRows = 0;
  for (int ep = 0; ep < config.episodes; ++ep) {
    const bool isFirst = ep == 0, isLast = ep == config.episodes - 1;
    session.recordInto(isFirst ? first.data() : isLast ? last.data() : nullptr, recordRows);
    session.beginEpisode(ep);
    const double total = session.finishEpisode();
    if (isFirst) firstRows = session.recordedRows();
    if (isLast && !isFirst) lastRows = session.recordedRows();
    if (!session.valid()) {
      result.valid = false;
      result.invalidReason = session.invalidReason();
      break;  // a diverged middle episode was not recorded; a diverged first or last one is, up to the
              // failure
    }
    result.episodeRewards.push_back(static_cast<float>(total));
    if (onEpisode) onEpisode(ep, result.episodeRewards.back());
  }
  if (config.episodes == 1) {
    last = first;
    lastRows = firstRows;
  }
  first.resize(static_cast<std::size_t>(firstRows) * motors);
  last.resize(static_cast<std::size_t>(lastRows) * motors);
  result.firstEpisodeMotors = std::move(first);
  result.lastEpisodeMotors = std::move(last);
  result.learned = session.learner().learnedBrain();
  return result;
}

}  // namespace

LearningResult learn(sim::Simulation& sim, const brain::BrainGenome& brain, const arena::Goal& goal,
                     const LearningConfig& config, std::uint64_t seed, const EpisodeObserver& onEpisode) {
  return learnImpl(sim, brain, nullptr, goal, config, seed, onEpisode);
}

LearningResult learn(sim::Simulation& sim, const robot::Robot& robot, const arena::Goal& goal,
                     const LearningConfig& config, std::uint64_t seed, const EpisodeObserver& onEpisode) {
  return learnImpl(sim, robot.brain, &robot.body, goal, config, seed, onEpisode);
}

const brain::BrainGenome& inheritedBrain(const brain::BrainGenome& original, const LearningResult& result,
                                         const LearningConfig& config) {
  return config.writeBack && !result.skipped && result.valid ? result.learned : original;
}

double meanFirstRewards(const LearningResult& r, int window) {
  const std::size_t n = std::min(r.episodeRewards.size(), static_cast<std::size_t>(std::max(window, 0)));
  if (n == 0) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += r.episodeRewards[i];
  return s / static_cast<double>(n);
}

double meanLastRewards(const LearningResult& r, int window) {
  const std::size_t n = std::min(r.episodeRewards.size(), static_cast<std::size_t>(std::max(window, 0)));
  if (n == 0) return 0.0;
  double s = 0.0;
  for (std::size_t i = r.episodeRewards.size() - n; i < r.episodeRewards.size(); ++i)
    s += r.episodeRewards[i];
  return s / static_cast<double>(n);
}

}  // namespace recolab::learning
