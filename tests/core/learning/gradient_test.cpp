// SPDX-License-Identifier: GPL-3.0-or-later
// The score ∇π/π: against central finite differences of ℓ = ½Σ(t−y)² (t frozen) on random feed-forward
// networks, against the thesis's Eqs. 5.12/5.21 worked by hand, and the recurrent simplified error by hand.
// The stochastic method: ∇log π by hand and by finite differences, the baseline (no drift from rewards that
// ignore the actions), and a known reward it climbs where the thesis's rule goes to 0.5.

#include "recolab/learning/gradient.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/brain/network.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/learning/olpomdp.hpp"
#include "support/fixtures.hpp"

namespace recolab::learning {
namespace {

using brain::BrainGenome;
using brain::BrainKind;
using brain::Layer;
using brain::Network;
using brain::NeuronType;

// A body with `hinges` active hinges chained on the core's four faces, and `irs` (≤ 3) IR sensors ending
// chains. Only its I/O layout matters here (no simulation), so overlaps are irrelevant.
body::Body testBody(int hinges, int irs) {
  std::array<std::vector<body::PartType>, 4> chains;
  for (int h = 0; h < hinges; ++h)
    chains[static_cast<std::size_t>(h % 4)].push_back(body::PartType::ActiveHinge);
  for (int s = 0; s < irs; ++s)
    chains[static_cast<std::size_t>((hinges + s) % 4)].push_back(body::PartType::IrSensor);
  body::Body b;
  int id = 1;
  for (int face = 0; face < 4; ++face) {
    const auto& chain = chains[static_cast<std::size_t>(face)];
    body::BodyNode* parent = &b.root;
    for (std::size_t i = 0; i < chain.size(); ++i) {
      body::BodyNode node{"P" + std::to_string(id++), chain[i], 0, i == 0 ? face : 0, {}, {}};
      parent->children.push_back(node);
      parent = &parent->children.back();
    }
  }
  return b;
}

BrainGenome randomFfn(std::uint64_t seed, int hinges, int irs) {
  Rng rng(seed);
  brain::BrainMutationConfig cfg;
  BrainGenome g = brain::randomBrain(BrainKind::FeedForward, testBody(hinges, irs), rng, cfg);
  // Spread gains and biases too, so the test covers more than the defaults.
  for (auto& n : g.neurons) {
    if (n.layer == Layer::Input || n.type == NeuronType::Oscillator) continue;
    n.gain = rng.uniform(0.5, 3.0);
    n.bias = rng.uniform(-1.0, 1.0);
  }
  return g;
}

// ℓ(θ) for the network at weights θ, inputs and time, with the targets frozen.
double surrogate(Network& net, const PolicyGradient& pg, const Eigen::VectorXd& theta,
                 std::span<const double> in, double t, const Eigen::VectorXd& targets) {
  pg.writeTheta(theta, net);
  std::vector<double> out(static_cast<std::size_t>(net.outputCount()));
  net.reset();
  net.step(in, t, out);
  return outputError(net, targets);
}

TEST(PolicyGradient, MatchesCentralFiniteDifferencesOnRandomFeedForwardNetworks) {
  constexpr double kStep = 1e-6;
  constexpr double kRelTol = 1e-5;
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed * 7919);
    const int hinges = 1 + static_cast<int>(seed % 6), irs = static_cast<int>(seed % 3);
    BrainGenome g = randomFfn(seed, hinges, irs);
    Network net(g);
    PolicyGradient pg(net);
    ASSERT_EQ(pg.model(), ScoreModel::Backprop);
    std::vector<double> in(static_cast<std::size_t>(net.inputCount()));
    for (double& v : in) v = rng.uniform(-2.0, 2.0);
    const double t = rng.uniform(0.0, 5.0);
    std::vector<double> out(static_cast<std::size_t>(net.outputCount()));
    net.reset();
    pg.beforeStep(net, in);
    net.step(in, t, out);
    Eigen::VectorXd score(pg.size());
    pg.compute(net, score);
    const Eigen::VectorXd targets = pg.targets();
    for (int k = 0; k < net.outputCount(); ++k)
      EXPECT_EQ(targets[k], out[static_cast<std::size_t>(k)] > 0.5 ? 0.0 : 1.0);

    Eigen::VectorXd theta;
    pg.readTheta(net, theta);
    Eigen::VectorXd fd(pg.size());
    for (int k = 0; k < pg.size(); ++k) {
      Eigen::VectorXd plus = theta, minus = theta;
      plus[k] += kStep;
      minus[k] -= kStep;
      fd[k] = (surrogate(net, pg, plus, in, t, targets) - surrogate(net, pg, minus, in, t, targets)) /
              (2 * kStep);
    }
    const double scale = fd.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1e-6) << "a degenerate network would make the comparison meaningless";
    for (int k = 0; k < pg.size(); ++k) {
      EXPECT_LE(std::abs(score[k] - fd[k]), kRelTol * std::max(std::abs(fd[k]), scale))
          << "seed " << seed << " weight " << k << " (" << pg.dest(k) << " <- " << pg.src(k) << ")";
    }
    EXPECT_LT((score - fd).norm() / fd.norm(), kRelTol);
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST(PolicyGradient, TrainsExactlyTheLayeredSigmoidWeights) {
  BrainGenome g = randomFfn(5, 3, 2);
  Network net(g);
  PolicyGradient pg(net);
  const int nIn = net.inputCount(), nOut = net.outputCount();
  // 5 sigmoid hidden neurons see every input; every output sees all 6 hidden (the oscillator too).
  EXPECT_EQ(pg.size(), nIn * brain::kFfnSigmoidHidden + (brain::kFfnSigmoidHidden + 1) * nOut);
  for (int k = 0; k < pg.size(); ++k) {
    EXPECT_FALSE(net.isOscillator(pg.dest(k))) << "a weight into an oscillator must not be trained";
    EXPECT_GE(pg.dest(k), nIn);
  }
}

// A one-input, one-hidden, one-output FFN worked through Eqs. 5.12 and 5.21 and Algorithm 4 lines 12-13 by
// hand (values from the closed forms, computed separately to 17 digits).
BrainGenome tinyFfn() {
  BrainGenome g;
  g.kind = BrainKind::FeedForward;
  g.neurons = {
      {"Core-0", Layer::Input, NeuronType::Linear, "Core", 0, 0.0, 1.0, 1.0, 0.0},
      {"H1", Layer::Hidden, NeuronType::Sigmoid, "", 0, 0.2, 1.5, 1.0, 0.0},
      {"P1-0", Layer::Output, NeuronType::Sigmoid, "P1", 0, -0.1, 2.0, 1.0, 0.0},
  };
  g.connections = {{"Core-0", "H1", 0.8}, {"H1", "P1-0", -1.2}};
  return g;
}

TEST(OlpomdpLearner, TwoStepsWithAKnownRewardMatchTheHandComputation) {
  const double alpha = 0.1, beta = 0.9;
  OlpomdpLearner learner(tinyFfn(), alpha, beta);
  ASSERT_EQ(learner.parameterCount(), 2);
  // θ order: destination-major, so (H1 <- input) then (output <- H1).
  learner.beginEpisode();
  const std::vector<double> in{0.5};
  std::vector<double> out(1);

  learner.act(in, 0.0, out);
  // y_h = σ(1.5 (0.8·0.5 − 0.2)), y_o = σ(2 (−1.2 y_h + 0.1)); y_o < 0.5 so t = 1.
  EXPECT_NEAR(out[0], 0.23529285021575616, test::kTight);
  // Eq. 5.21: g_j y_i y_j (y_j − 1) w_jk g_k y_k (t − y_k)(1 − y_k); Eq. 5.12: −g_k y_k y_j (t − y_k)(1 −
  // y_k).
  EXPECT_NEAR(learner.score()[0], 0.060544729778291832, test::kTight);
  EXPECT_NEAR(learner.score()[1], -0.15807951835758688, test::kTight);
  ASSERT_TRUE(learner.reinforce(-2.0));
  EXPECT_NEAR(learner.trace()[0], 0.060544729778291832, test::kTight);  // z_1 = β·0 + score
  EXPECT_NEAR(learner.theta()[0], 0.78789105404434168, test::kTight);   // θ_1 = θ_0 + α r z_1
  EXPECT_NEAR(learner.theta()[1], -1.1683840963284826, test::kTight);

  learner.act(in, 0.04, out);
  EXPECT_NEAR(out[0], 0.24284443701108135, test::kTight);  // the negative reward pushed y toward t = 1
  ASSERT_TRUE(learner.reinforce(-0.5));
  EXPECT_NEAR(learner.trace()[0], 0.11421558719819785, test::kTight);  // z_2 = β z_1 + score_2
  EXPECT_NEAR(learner.trace()[1], -0.30159957565367568, test::kTight);
  EXPECT_NEAR(learner.theta()[0], 0.78218027468443174, test::kTight);
  EXPECT_NEAR(learner.theta()[1], -1.1533041175457988, test::kTight);

  // The learned genome carries θ; neuron parameters are untouched.
  const BrainGenome learned = learner.learnedBrain();
  EXPECT_NEAR(learned.connections[0].weight, 0.78218027468443174, test::kTight);
  EXPECT_NEAR(learned.connections[1].weight, -1.1533041175457988, test::kTight);
  EXPECT_EQ(learned.neurons, tinyFfn().neurons);

  // A new episode clears the trace but keeps θ (Algorithm 4 lines 6-7).
  learner.beginEpisode();
  EXPECT_EQ(learner.trace().norm(), 0.0);
  EXPECT_NEAR(learner.theta()[0], 0.78218027468443174, test::kTight);
}

TEST(OlpomdpLearner, ZeroRewardOrZeroRateLeavesTheWeightsAlone) {
  OlpomdpLearner zeroRate(tinyFfn(), 0.0, 0.95);
  OlpomdpLearner zeroReward(tinyFfn(), 0.5, 0.95);
  std::vector<double> in{0.3}, out(1);
  for (int i = 0; i < 5; ++i) {
    zeroRate.act(in, 0.04 * i, out);
    ASSERT_TRUE(zeroRate.reinforce(-3.0));
    zeroReward.act(in, 0.04 * i, out);
    ASSERT_TRUE(zeroReward.reinforce(0.0));
  }
  EXPECT_EQ(zeroRate.learnedBrain(), tinyFfn());
  EXPECT_EQ(zeroReward.learnedBrain(), tinyFfn());
  EXPECT_GT(zeroReward.trace().norm(), 0.0);  // the trace still accumulates
}

// The dynamics docs/learning.md ("Why the reward barely moves") measured on robots, on the tiny network with
// a constant input: the thesis's rewards are never positive, and a negative reward moves every output toward
// its Eq. 5.22 target, the side it is *not* on, so 0.5 (where the target flips) is an attractor. With a small
// rate the output settles into a small dither around 0.5 (the servo's mid position); with α = 1 the
// eligibility trace's momentum throws it into saturation, where its slope, hence its score, vanishes and
// learning freezes (the thesis's "unresponsive" α = 1). The update never depends on what the reward is
// about, only on its size.
TEST(OlpomdpLearner, NegativeRewardDrivesTheOutputToOneHalfOrFreezesItAtLargeRates) {
  const std::vector<double> in{0.5};
  std::vector<double> out(1);
  // Runs 250 steps (one 10 s episode) with reward −2 (a robot 2 m from its goal); returns the learner and,
  // over the last 50 steps, the largest |y − 0.5| and the range of y.
  auto run = [&](double alpha, double& maxDev, double& range) {
    OlpomdpLearner learner(tinyFfn(), alpha, 0.95);
    learner.beginEpisode();
    double lo = 1.0, hi = 0.0;
    maxDev = 0.0;
    for (int i = 0; i < 250; ++i) {
      learner.act(in, 0.04 * i, out);
      if (i >= 200) {
        maxDev = std::max(maxDev, std::abs(out[0] - 0.5));
        lo = std::min(lo, out[0]);
        hi = std::max(hi, out[0]);
      }
      EXPECT_TRUE(learner.reinforce(-2.0));
    }
    range = hi - lo;
    return learner;
  };
  double dev = 0.0, range = 0.0;
  // α = 0.01: from 0.235 to a dither within 0.02 of 0.5.
  run(0.01, dev, range);
  EXPECT_LT(dev, 0.02);
  // α = 1: the first steps overshoot; the hidden neuron saturates, the score vanishes, θ stops moving past
  // the mutation bound and the output is frozen.
  const OlpomdpLearner frozen = run(1.0, dev, range);
  EXPECT_LT(frozen.score().cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(frozen.theta().cwiseAbs().maxCoeff(), 3.0);
  EXPECT_LT(range, 1e-6);
  const double yHidden = frozen.network().activations()[1];
  EXPECT_TRUE(yHidden < 1e-3 || yHidden > 1.0 - 1e-3) << yHidden;
  // The same run with the reward's sign flipped (+2) pushes the output away from 0.5 instead: the sign of r,
  // not its meaning, decides the direction.
  OlpomdpLearner positive(tinyFfn(), 0.01, 0.95);
  positive.beginEpisode();
  for (int i = 0; i < 250; ++i) {
    positive.act(in, 0.04 * i, out);
    ASSERT_TRUE(positive.reinforce(2.0));
  }
  EXPECT_LT(out[0], 0.1);
}

// Recurrent: 1 input and 1 sigmoid output with a self-connection, plus an oscillator output whose incoming
// weights must not be trained.
BrainGenome tinyRecurrent() {
  BrainGenome g;
  g.kind = BrainKind::Recurrent;
  g.neurons = {
      {"Core-0", Layer::Input, NeuronType::Linear, "Core", 0, 0.0, 1.0, 1.0, 0.0},
      {"P1-0", Layer::Output, NeuronType::Sigmoid, "P1", 0, 0.25, 1.3, 1.0, 0.0},
      {"P2-0", Layer::Output, NeuronType::Oscillator, "P2", 0, 0.0, 0.0, 1.0, 0.0},  // gain 0: y = 0.5
  };
  g.connections = {
      {"Core-0", "P1-0", 0.9}, {"P1-0", "P1-0", -0.6}, {"Core-0", "P2-0", 0.4}, {"P2-0", "P1-0", 0.0}};
  return g;
}

TEST(PolicyGradient, RecurrentUsesTheThesisSimplifiedErrorWithTargetOne) {
  Network net(tinyRecurrent());
  PolicyGradient pg(net);
  EXPECT_EQ(pg.model(), ScoreModel::SimplifiedError);
  ASSERT_EQ(pg.size(), 3);  // into P1-0 from Core-0, P1-0 and P2-0; nothing into the oscillator
  for (int k = 0; k < pg.size(); ++k) EXPECT_EQ(pg.dest(k), 1);
  const std::vector<double> in{0.7};
  std::vector<double> out(2);
  Eigen::VectorXd score(3);
  // Step 1 reads the zero start state: y = σ(1.3 (0.9·0.7 − 0.25)); e = 1 − y; δ = −e·g y (1 − y).
  net.reset();
  pg.beforeStep(net, in);
  net.step(in, 0.0, out);
  pg.compute(net, score);
  EXPECT_NEAR(out[0], 0.62104827638082893, test::kTight);
  EXPECT_NEAR(score[0], -0.081158596234176109, test::kTight);  // δ · input
  EXPECT_NEAR(score[1], 0.0, test::kTight);                    // δ · previous own state (0)
  EXPECT_NEAR(score[2], 0.0, test::kTight);                    // δ · previous oscillator state (0)
  EXPECT_EQ(pg.targets()[0], 1.0);
  // Step 2 reads step 1's states.
  pg.beforeStep(net, in);
  net.step(in, 0.04, out);
  pg.compute(net, score);
  EXPECT_NEAR(out[0], 0.50239556777541583, test::kTight);
  EXPECT_NEAR(score[0], -0.11320240971240587, test::kTight);
  EXPECT_NEAR(score[1], -0.10043451633435155, test::kTight);
  EXPECT_NEAR(score[2], -0.11320240971240587 / 0.7 * 0.5, test::kTight);  // δ · oscillator output 0.5
}

// ---- the stochastic method (docs/learning.md, "The stochastic method") ---------------------------------

LearningConfig stochasticConfig(double alpha, double sigma = 0.1, int tau = 25) {
  LearningConfig c;
  c.method = "stochastic";
  c.alpha = alpha;
  c.beta = 0.95;
  c.explorationSigma = sigma;
  c.baselineSteps = tau;
  return c;
}

// log π(a|θ) = Σ_k −(a_k − μ_k(θ))² / (2σ²) + const, for the network at θ (one step from rest).
double logPolicy(Network& net, const PolicyGradient& pg, const Eigen::VectorXd& theta,
                 std::span<const double> in, double t, const Eigen::VectorXd& a, double sigma) {
  pg.writeTheta(theta, net);
  std::vector<double> out(static_cast<std::size_t>(net.outputCount()));
  net.reset();
  net.step(in, t, out);
  double lp = 0.0;
  for (int k = 0; k < net.outputCount(); ++k) {
    const double d = a[k] - out[static_cast<std::size_t>(k)];
    lp -= d * d / (2 * sigma * sigma);
  }
  return lp;
}

// (1a) On the tiny network the score is the closed form ∇log π = (a − μ)/σ² ∂μ/∂θ, with
// ∂μ/∂w_out = g_o μ(1 − μ) y_h and ∂μ/∂w_in = g_o μ(1 − μ) w_out g_h y_h(1 − y_h) x (x = 0.5, g_h = 1.5,
// g_o = 2, w_out = −1.2), and the servo gets the sample clamped to [0, 1].
TEST(StochasticLearner, ScoreIsTheGaussianLogLikelihoodGradientByHand) {
  const double sigma = 0.2;
  OlpomdpLearner learner(tinyFfn(), stochasticConfig(0.1, sigma));
  ASSERT_EQ(learner.method(), LearningMethod::Stochastic);
  learner.seedExploration(3);
  learner.beginEpisode();
  const std::vector<double> in{0.5};
  std::vector<double> out(1);
  learner.act(in, 0.0, out);
  const double mu = 0.23529285021575616;  // the deterministic output (as in the thesis's hand test)
  const double yh = 1.0 / (1.0 + std::exp(-1.5 * (0.8 * 0.5 - 0.2)));
  EXPECT_NEAR(learner.means()[0], mu, test::kTight);
  const double a = learner.actions()[0];
  EXPECT_NE(a, mu);
  EXPECT_EQ(out[0], std::clamp(a, 0.0, 1.0));
  const double c = (a - mu) / (sigma * sigma) * 2.0 * mu * (1.0 - mu);
  EXPECT_NEAR(learner.score()[0], c * -1.2 * 1.5 * yh * (1.0 - yh) * 0.5, test::kTight);
  EXPECT_NEAR(learner.score()[1], c * yh, test::kTight);
  // Line 12 as before; the first reward of an episode is the baseline itself: no update yet.
  const Eigen::VectorXd theta0 = learner.theta();
  ASSERT_TRUE(learner.reinforce(-2.0));
  EXPECT_EQ(learner.trace(), learner.score());
  EXPECT_EQ(learner.theta(), theta0);
  EXPECT_EQ(learner.baseline(), -2.0);
  // Second step: θ ← θ + α (r − b) z with b = −2, then b ← b + (r − b)/τ.
  learner.act(in, 0.04, out);
  const Eigen::VectorXd z = 0.95 * learner.trace() + learner.score();
  ASSERT_TRUE(learner.reinforce(-1.5));
  EXPECT_NEAR((learner.theta() - (theta0 + 0.1 * 0.5 * z)).cwiseAbs().maxCoeff(), 0.0, test::kTight);
  EXPECT_NEAR(learner.baseline(), -2.0 + 0.5 / 25.0, test::kTight);
  EXPECT_EQ(learner.lastAdvantage(), 0.5);
}

// (1b) Against central finite differences of log π on random feed-forward networks (several outputs,
// hidden oscillator, spread gains and biases).
TEST(StochasticLearner, ScoreMatchesCentralFiniteDifferencesOfTheLogPolicy) {
  constexpr double kStep = 1e-6;
  constexpr double kRelTol = 1e-5;
  const double sigma = 0.15;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed * 104729);
    const int hinges = 1 + static_cast<int>(seed % 5), irs = static_cast<int>(seed % 3);
    const BrainGenome g = randomFfn(seed, hinges, irs);
    OlpomdpLearner learner(g, stochasticConfig(0.0, sigma));
    learner.seedExploration(seed);
    learner.beginEpisode();
    std::vector<double> in(static_cast<std::size_t>(learner.network().inputCount()));
    for (double& v : in) v = rng.uniform(-2.0, 2.0);
    const double t = rng.uniform(0.0, 5.0);
    std::vector<double> out(static_cast<std::size_t>(learner.network().outputCount()));
    learner.act(in, t, out);
    const Eigen::VectorXd a = learner.actions();
    const Eigen::VectorXd score = learner.score();

    Network net(g);
    PolicyGradient pg(net);
    Eigen::VectorXd theta;
    pg.readTheta(net, theta);
    Eigen::VectorXd fd(pg.size());
    for (int k = 0; k < pg.size(); ++k) {
      Eigen::VectorXd plus = theta, minus = theta;
      plus[k] += kStep;
      minus[k] -= kStep;
      fd[k] = (logPolicy(net, pg, plus, in, t, a, sigma) - logPolicy(net, pg, minus, in, t, a, sigma)) /
              (2 * kStep);
    }
    const double scale = fd.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1e-6);
    for (int k = 0; k < pg.size(); ++k)
      EXPECT_LE(std::abs(score[k] - fd[k]), kRelTol * std::max(std::abs(fd[k]), scale))
          << "seed " << seed << " weight " << k;
  }
}

// (2) The baseline: a constant reward changes nothing (r − b = 0 exactly, b starts at the episode's first
// reward); a reward that is noise independent of the actions gives no systematic drift (the mean change over
// 200 runs is within 4 standard errors of 0), where the thesis's rule drifts every run the same way.
TEST(StochasticLearner, RewardsThatIgnoreTheActionsCauseNoSystematicDrift) {
  const std::vector<double> in{0.5};
  std::vector<double> out(1);
  {
    OlpomdpLearner learner(tinyFfn(), stochasticConfig(0.1));
    const Eigen::VectorXd theta0 = learner.theta();
    for (int ep = 0; ep < 4; ++ep) {
      learner.seedExploration(static_cast<std::uint64_t>(ep));
      learner.beginEpisode();
      for (int i = 0; i < 250; ++i) {
        learner.act(in, 0.04 * i, out);
        ASSERT_TRUE(learner.reinforce(-2.0));
      }
    }
    EXPECT_EQ(learner.theta(), theta0);
    EXPECT_GT(learner.trace().norm(), 0.0);  // it explored; the baseline cancelled every update
  }
  constexpr int kRuns = 200;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(2), sum2 = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd thesisSum = Eigen::VectorXd::Zero(2);
  int thesisSameSign = 0;
  Rng rewardNoise(99);
  for (int run = 0; run < kRuns; ++run) {
    OlpomdpLearner learner(tinyFfn(), stochasticConfig(0.01));
    OlpomdpLearner thesis(tinyFfn(), 0.01, 0.95);
    const Eigen::VectorXd theta0 = learner.theta();
    learner.seedExploration(1000 + static_cast<std::uint64_t>(run));
    learner.beginEpisode();
    thesis.beginEpisode();
    for (int i = 0; i < 250; ++i) {
      const double r = -2.0 + 0.05 * rewardNoise.normal();
      learner.act(in, 0.04 * i, out);
      ASSERT_TRUE(learner.reinforce(r));
      thesis.act(in, 0.04 * i, out);
      ASSERT_TRUE(thesis.reinforce(r));
    }
    const Eigen::VectorXd d = learner.theta() - theta0;
    sum += d;
    sum2 += d.cwiseProduct(d);
    const Eigen::VectorXd dt = thesis.theta() - theta0;
    thesisSum += dt;
    thesisSameSign += dt[1] > 0;
  }
  for (int k = 0; k < 2; ++k) {
    const double mean = sum[k] / kRuns;
    const double sd = std::sqrt(std::max(0.0, sum2[k] / kRuns - mean * mean));
    ASSERT_GT(sd, 0.0);
    EXPECT_LT(std::abs(mean), 4.0 * sd / std::sqrt(double(kRuns))) << "weight " << k << " sd " << sd;
    // The thesis's drift (towards μ = 0.5) is systematic and much larger than the stochastic mean.
    EXPECT_GT(std::abs(thesisSum[k] / kRuns), 10.0 * std::abs(mean)) << "weight " << k;
  }
  EXPECT_EQ(thesisSameSign, kRuns);  // −2 pushes μ up every time: w_out grows
}

// (3) A known reward of the action the servo gets, r = −(u − 0.8)²: the stochastic method climbs it, the
// deterministic μ ends near 0.8; the thesis's rule pulls μ to 0.5 whatever the reward means. Truth by hand:
// the maximum of E[r] over μ is at 0.8 (for σ small against the clamp), the thesis's 0.5 is its Eq. 5.22
// attractor (test NegativeRewardDrivesTheOutputToOneHalf... above).
TEST(StochasticLearner, ClimbsAKnownRewardWhereTheThesisRuleGoesToOneHalf) {
  const std::vector<double> in{0.5};
  std::vector<double> out(1);
  auto deterministicOutput = [&](const OlpomdpLearner& l) {
    Network net(l.learnedBrain());
    std::vector<double> y(1);
    net.step(in, 0.0, y);
    return y[0];
  };
  auto train = [&](OlpomdpLearner& l, int episodes) {
    for (int ep = 0; ep < episodes; ++ep) {
      l.seedExploration(static_cast<std::uint64_t>(ep));
      l.beginEpisode();
      for (int i = 0; i < 250; ++i) {
        l.act(in, 0.04 * i, out);
        ASSERT_TRUE(l.reinforce(-(out[0] - 0.8) * (out[0] - 0.8)));
      }
    }
  };
  OlpomdpLearner stochastic(tinyFfn(), stochasticConfig(0.01));
  OlpomdpLearner thesis(tinyFfn(), 0.01, 0.95);
  EXPECT_NEAR(deterministicOutput(stochastic), 0.2353, 1e-4);
  train(stochastic, 40);
  train(thesis, 40);
  EXPECT_NEAR(deterministicOutput(stochastic), 0.8, 0.05);
  EXPECT_NEAR(deterministicOutput(thesis), 0.5, 0.05);
}

TEST(StochasticLearner, NeedsAFeedForwardBrain) {
  EXPECT_THROW(OlpomdpLearner(tinyRecurrent(), stochasticConfig(0.1)), Error);
  LearningConfig c = stochasticConfig(0.1);
  c.method = "gradient";
  EXPECT_THROW(OlpomdpLearner(tinyFfn(), c), Error);
}

}  // namespace
}  // namespace recolab::learning
