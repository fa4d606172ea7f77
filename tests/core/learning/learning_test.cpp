// SPDX-License-Identifier: GPL-3.0-or-later
// learn(): configuration files, skipping, learning a simple task, write-back, determinism, divergence, and
// that the steady-state control loop allocates nothing (counted by the replaced global operator new of
// support/allocation_counter.hpp).

#include "recolab/learning/learning.hpp"

#include <gtest/gtest.h>

#include <string>

#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/learning/olpomdp.hpp"
#include "recolab/learning/reward.hpp"
#include "support/allocation_counter.hpp"
#include "support/fixtures.hpp"
#include "support/sanitizer.hpp"

// The sanitizer build skips the allocation test (AddressSanitizer brings its own allocator); the plain
// build counts.
#define RECOLAB_COUNT_ALLOCATIONS (!RECOLAB_TEST_UNDER_ASAN)

namespace recolab::learning {
namespace {

// Core + active hinge + a brick on it (so the servo moves some mass), optionally an IR sensor on the front.
robot::Robot oneHingeRobot(std::uint64_t brainSeed, bool withIr = false) {
  robot::Robot r;
  body::BodyNode hinge{"P1", body::PartType::ActiveHinge, 0, 0, {}, {}};
  hinge.children.push_back({"P2", body::PartType::FixedBrick, 0, 0, {}, {}});
  r.body.root.children.push_back(hinge);
  if (withIr) r.body.root.children.push_back({"P3", body::PartType::IrSensor, 0, 2, {}, {}});
  Rng rng(brainSeed);
  r.brain = brain::randomBrain(brain::BrainKind::FeedForward, r.body, rng, {});
  return r;
}

LearningConfig shortConfig(int episodes = 4, double seconds = 1.0) {
  LearningConfig c;
  c.enabled = true;
  c.episodes = episodes;
  c.episodeSeconds = seconds;
  c.alpha = 0.1;
  return c;
}

const arena::Goal kGoal{"A", 1.0, 1.0, 0.1};

// ---- configuration ------------------------------------------------------------------------------------

TEST(LearningConfig, JsonRoundTripKeepsEveryField) {
  LearningConfig c;
  c.enabled = true;
  c.episodes = 17;
  c.episodeSeconds = 2.5;
  c.alpha = 0.001;
  c.beta = 0.8;
  c.reward = "steer";
  c.writeBack = false;
  c.recordMotorSteps = 12;
  c.method = "stochastic";
  c.explorationSigma = 0.25;
  c.baselineSteps = 7;
  const Json j = toJson(c);
  EXPECT_EQ(learningConfigFromJson(JsonCursor(j, "exp.json")), c);
  // Absent fields keep the defaults (thesis: β = 0.95, EP = 3000, 10 s).
  const Json empty = Json::object();
  EXPECT_EQ(learningConfigFromJson(JsonCursor(empty, "exp.json")), LearningConfig{});
  EXPECT_EQ(LearningConfig{}.method, "thesis");  // files without "method" keep the thesis's rule
  EXPECT_EQ(learningMethodNames(), (std::vector<std::string>{"thesis", "stochastic"}));
}

void expectFieldError(const char* text, const std::string& pointer, const std::string& words) {
  const Json j = Json::parse(text);
  try {
    learningConfigFromJson(JsonCursor(j, "exp.json", "/learning"));
    ADD_FAILURE() << "accepted " << text;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.source(), "exp.json");
    EXPECT_EQ(e.path(), pointer) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(LearningConfig, RejectsImpossibleValuesNamingTheField) {
  expectFieldError(R"({"episodes": 0})", "/learning/episodes", "must be in");
  expectFieldError(R"({"beta": 0})", "/learning/beta", "(0, 1]");
  expectFieldError(R"({"beta": 1.5})", "/learning/beta", "(0, 1]");
  expectFieldError(R"({"alpha": -0.1})", "/learning/alpha", "must be at least 0, got -0.1");
  expectFieldError(R"({"episodeSeconds": 0})", "/learning/episodeSeconds", "(0, 3600]");
  expectFieldError(R"({"episodeSeconds": 4000})", "/learning/episodeSeconds",
                   "must be in (0, 3600] s, got 4000");
  expectFieldError(R"({"reward": "speed"})", "/learning/reward", "unknown reward 'speed' (known: ");
  expectFieldError(R"({"recordMotorSteps": -1})", "/learning/recordMotorSteps", "must be in");
  expectFieldError(R"({"episodes": "many"})", "/learning/episodes", "");
  expectFieldError(R"({"method": "gradient"})", "/learning/method",
                   R"(unknown method 'gradient' (known: "thesis" or "stochastic"))");
  expectFieldError(R"({"method": "Stochastic"})", "/learning/method", "unknown method 'Stochastic'");
  // The method words: one table, read, offered and asked about by name.
  EXPECT_EQ(learningMethodNames(), (std::vector<std::string>{"thesis", "stochastic"}));
  EXPECT_EQ(learningMethodFromName("stochastic"), LearningMethod::Stochastic);
  EXPECT_EQ(learningMethodFromName("thesis"), LearningMethod::Thesis);
  EXPECT_EQ(learningMethodFromName("olpomdp"), std::nullopt);
  EXPECT_TRUE(isStochastic("stochastic"));
  EXPECT_FALSE(isStochastic("thesis"));
  EXPECT_FALSE(isStochastic("stochastic "));
  EXPECT_EQ(learningConfigFromJson(JsonCursor(Json::parse(R"({"method": "stochastic"})"), "t")).method,
            "stochastic");
  expectFieldError(R"({"explorationSigma": 0})", "/learning/explorationSigma", "(0, 1]");
  expectFieldError(R"({"explorationSigma": 1.5})", "/learning/explorationSigma", "(0, 1]");
  expectFieldError(R"({"baselineSteps": 0})", "/learning/baselineSteps", "must be in");
  expectFieldError(R"([1])", "/learning", "");
  // β = 1 (no discount) is allowed.
  const Json ok = Json::parse(R"({"beta": 1})");
  EXPECT_EQ(learningConfigFromJson(JsonCursor(ok, "exp.json")).beta, 1.0);
}

TEST(LearningResult, JsonRoundTrip) {
  const robot::Robot r = oneHingeRobot(3);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(3);
  c.recordMotorSteps = 5;
  const LearningResult res = learn(sim, r, kGoal, c, 9);
  const Json j = toJson(res);
  const Json reparsed = Json::parse(j.dump());
  EXPECT_EQ(learningResultFromJson(JsonCursor(reparsed, "result.json")), res);
}

// ---- skipping ----------------------------------------------------------------------------------------

TEST(Learn, AllZeroWeightsSkipLearning) {
  robot::Robot r = oneHingeRobot(4);
  for (auto& k : r.brain.connections) k.weight = 0.0;
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  const std::uint64_t before = sim.physicsSteps();
  const LearningResult res = learn(sim, r, kGoal, shortConfig(), 1);
  EXPECT_TRUE(res.skipped);
  EXPECT_NE(res.skipReason.find("zero"), std::string::npos) << res.skipReason;
  EXPECT_TRUE(res.episodeRewards.empty());
  EXPECT_EQ(res.learned, r.brain);
  EXPECT_EQ(sim.physicsSteps(), before) << "a skipped robot must cost no simulation";
  EXPECT_EQ(&inheritedBrain(r.brain, res, shortConfig()), &r.brain);
}

TEST(Learn, DisabledLearningSkips) {
  const robot::Robot r = oneHingeRobot(4);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig();
  c.enabled = false;
  const LearningResult res = learn(sim, r, kGoal, c, 1);
  EXPECT_TRUE(res.skipped);
  EXPECT_EQ(res.skipReason, "learning disabled");
  EXPECT_EQ(res.learned, r.brain);
}

TEST(Learn, BrainThatDoesNotMatchTheBodyIsAnError) {
  const robot::Robot r = oneHingeRobot(4);
  const robot::Robot other = oneHingeRobot(4, /*withIr=*/true);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  EXPECT_THROW(learn(sim, other.brain, kGoal, shortConfig(), 1), Error);
  LearningConfig c = shortConfig();
  c.reward = "no-such-reward";
  EXPECT_THROW(learn(sim, r.brain, kGoal, c, 1), Error);
}

// ---- learning a simple task ----------------------------------------------------------------------------

// Test-only reward: +1 while the hinge is turned to the side opposite to where the untrained network first
// sent it, −1 otherwise. So every robot starts badly and has something to learn, whatever its random brain.
class HoldSideReward final : public Reward {
 public:
  double reward(const sim::Simulation& sim, std::span<const double> outputs) override {
    if (want_ == 0.0) want_ = outputs[0] > 0.5 ? -1.0 : 1.0;
    return want_ * sim.jointAngles()[0] > 0.0 ? 1.0 : -1.0;
  }
  std::string name() const override { return "test-hold-side"; }

 private:
  double want_ = 0.0;  // persists across episodes: one object per learning run
};

const bool kHoldSideRegistered = registerReward(
    {"test-hold-side", "test only", [](const RewardContext&) { return std::make_unique<HoldSideReward>(); }});

TEST(Learn, LearnsToHoldOneServoDirection) {
  ASSERT_TRUE(kHoldSideRegistered);
  // 32 episodes on each of 20 one-hinge robots. Most settle near the maximum within ten episodes; a few stay
  // on a plateau: on physics revision 11 seeds 2 (a reward of 3 from episode 7 on, to at least episode 96)
  // and 7 (15), on revision 10 seed 7 alone (measured 2026-12-25). On revision 8 seed 2 held a reward of 3
  // from episode 9 to 21 before it settled at 23 from episode 24 on. So the test asks for 18 of the 20.
  constexpr int kEpisodes = 32;
  constexpr int kSteps = 25;  // 1 s at 25 Hz: the reward per episode spans [-25, 25]
  constexpr int kRobots = 20, kMustLearn = 18;
  int learned = 0;
  std::string stuck;
  for (std::uint64_t seed = 1; seed <= kRobots; ++seed) {
    const robot::Robot r = oneHingeRobot(seed);
    arena::Arena arena;
    sim::Simulation sim(r, arena, {});
    LearningConfig c = shortConfig(kEpisodes);
    c.reward = "test-hold-side";
    const LearningResult res = learn(sim, r, kGoal, c, seed);
    ASSERT_TRUE(res.valid) << res.invalidReason;
    ASSERT_EQ(res.episodeRewards.size(), static_cast<std::size_t>(kEpisodes));
    const double first = meanFirstRewards(res, 1), last = meanLastRewards(res, 3);
    // Learning is online, so the first episode may already improve on the start; the last ones must be
    // clearly better than it and close to the maximum. The maximum is below 25: every episode starts with
    // the hinge at 0, and the servo (5.2 rad/s at most) takes up to three control steps to reach the side.
    if (last > first + 0.4 * kSteps && last > 0.7 * kSteps)
      ++learned;
    else
      stuck += " seed " + std::to_string(seed) + ": " + ::testing::PrintToString(res.episodeRewards) + ";";

    // Control: the same run without learning (α = 0) starts on the wrong side and stays there.
    LearningConfig frozen = c;
    frozen.alpha = 0.0;
    const LearningResult still = learn(sim, r, kGoal, frozen, seed);
    EXPECT_LT(meanFirstRewards(still, 1), 0.0) << "seed " << seed;
    EXPECT_LT(meanLastRewards(still, 3), 0.0) << "seed " << seed;
    EXPECT_EQ(still.learned, r.brain);
  }
  EXPECT_GE(learned, kMustLearn) << "robots that did not learn (episode rewards):" << stuck;
}

// ---- what learning changes ---------------------------------------------------------------------------

TEST(Learn, ChangesOnlyTrainedWeightsAndWriteBackChoosesTheInheritedBrain) {
  const robot::Robot r = oneHingeRobot(6);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(3);
  const LearningResult res = learn(sim, r, kGoal, c, 2);
  ASSERT_FALSE(res.skipped);
  ASSERT_TRUE(res.valid) << res.invalidReason;
  EXPECT_EQ(res.rewardUsed, "euclid");
  EXPECT_EQ(res.trainedWeights,
            body::kImuInputs * brain::kFfnSigmoidHidden + (brain::kFfnSigmoidHidden + 1) * 1);
  EXPECT_NE(res.learned, r.brain);
  // Gains, biases and oscillator parameters are not trained; the connection set is the same.
  EXPECT_EQ(res.learned.neurons, r.brain.neurons);
  ASSERT_EQ(res.learned.connections.size(), r.brain.connections.size());
  int changed = 0;
  for (std::size_t i = 0; i < r.brain.connections.size(); ++i) {
    EXPECT_EQ(res.learned.connections[i].src, r.brain.connections[i].src);
    EXPECT_EQ(res.learned.connections[i].dest, r.brain.connections[i].dest);
    changed += res.learned.connections[i].weight != r.brain.connections[i].weight;
  }
  EXPECT_GT(changed, 0);
  // Lamarckian: the population keeps the learned brain; Baldwinian: the evolved one.
  EXPECT_EQ(&inheritedBrain(r.brain, res, c), &res.learned);
  c.writeBack = false;
  EXPECT_EQ(&inheritedBrain(r.brain, res, c), &r.brain);
}

TEST(Learn, RecordsRewardsAndMotorSignalsOfFirstAndLastEpisode) {
  const robot::Robot r = oneHingeRobot(7);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(5);
  c.recordMotorSteps = 10;
  const LearningResult res = learn(sim, r, kGoal, c, 3);
  EXPECT_EQ(res.episodeRewards.size(), 5u);
  EXPECT_EQ(res.motors, 1);
  ASSERT_EQ(res.firstEpisodeMotors.size(), 10u);
  ASSERT_EQ(res.lastEpisodeMotors.size(), 10u);
  for (float v : res.firstEpisodeMotors) EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
  EXPECT_NE(res.firstEpisodeMotors, res.lastEpisodeMotors);
  // Euclid rewards are minus a distance (the core starts √2 m from the goal): negative, 25 steps each.
  for (float e : res.episodeRewards) EXPECT_LT(e, 0.0f);
  EXPECT_NEAR(res.episodeRewards[0], -25 * std::sqrt(2.0), 25 * 0.1);
  // The first recorded output is the untrained network's very first output, as a plain evaluation gives.
  sim::EvaluateOptions opt;
  opt.seconds = 0.04;
  opt.recordSamples = true;
  opt.seed = LearningSession::episodeSeed(3, 0);
  const sim::EvaluationOutcome plain = sim::runEpisode(sim, r.brain, opt);
  ASSERT_FALSE(plain.recording.samples.empty());
  EXPECT_FLOAT_EQ(res.firstEpisodeMotors[0], static_cast<float>(plain.recording.samples[0].outputs[0]));
  // More steps requested than an episode has: one row per control step.
  c.recordMotorSteps = 1000;
  c.episodes = 1;
  const LearningResult one = learn(sim, r, kGoal, c, 3);
  EXPECT_EQ(one.firstEpisodeMotors.size(), 25u);
  EXPECT_EQ(one.lastEpisodeMotors, one.firstEpisodeMotors);
}

TEST(Learn, TheEpisodeObserverSeesEveryStoredRewardAndChangesNothing) {
  const robot::Robot r = oneHingeRobot(7);
  arena::Arena arena;
  sim::Simulation plainSim(r, arena, {}), observedSim(r, arena, {});
  const LearningConfig c = shortConfig(6);
  const LearningResult plain = learn(plainSim, r, kGoal, c, 5);
  std::vector<std::pair<int, float>> seen;
  const LearningResult observed = learn(
      observedSim, r, kGoal, c, 5, [&](int episode, float reward) { seen.emplace_back(episode, reward); });
  EXPECT_EQ(observed, plain);
  ASSERT_EQ(seen.size(), plain.episodeRewards.size());
  ASSERT_EQ(seen.size(), 6u);
  for (std::size_t e = 0; e < seen.size(); ++e) {
    EXPECT_EQ(seen[e].first, static_cast<int>(e));
    EXPECT_EQ(seen[e].second, plain.episodeRewards[e]);
  }
  // Skipped learning runs no episode, so the observer is never called.
  robot::Robot zero = r;
  for (auto& k : zero.brain.connections) k.weight = 0;
  int calls = 0;
  const LearningResult skipped = learn(plainSim, zero, kGoal, c, 5, [&](int, float) { ++calls; });
  EXPECT_TRUE(skipped.skipped);
  EXPECT_EQ(calls, 0);
}

TEST(Learn, IsDeterministicInTheSeed) {
  const robot::Robot r = oneHingeRobot(8);
  arena::Arena arena;
  sim::SimConfig noisy;
  noisy.noise.sensorSigma = 0.05;
  noisy.noise.motorFraction = 0.1;
  sim::Simulation a(r, arena, noisy), b(r, arena, noisy);
  const LearningConfig c = shortConfig(3);
  const LearningResult ra = learn(a, r, kGoal, c, 42);
  const LearningResult rb = learn(b, r, kGoal, c, 42);
  EXPECT_EQ(ra, rb);
  // Re-using a simulation object gives the same result too (reset is complete).
  EXPECT_EQ(learn(a, r, kGoal, c, 42), ra);
  // A different seed draws different noise.
  EXPECT_NE(learn(a, r, kGoal, c, 43).episodeRewards, ra.episodeRewards);
}

TEST(Learn, StochasticMethodIsDeterministicInTheSeedAndExplores) {
  const robot::Robot r = oneHingeRobot(8);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(3);
  c.method = "stochastic";
  c.alpha = 0.0;
  const LearningResult ra = learn(sim, r, kGoal, c, 42);
  ASSERT_TRUE(ra.valid) << ra.invalidReason;
  EXPECT_EQ(learn(sim, r, kGoal, c, 42), ra);
  // Without sensor or motor noise, the thesis's α = 0 episodes are all alike; the stochastic ones explore
  // (their own noise stream, per episode) and a different seed explores differently.
  EXPECT_NE(ra.episodeRewards[0], ra.episodeRewards[1]);
  EXPECT_NE(learn(sim, r, kGoal, c, 43).episodeRewards, ra.episodeRewards);
  EXPECT_EQ(ra.learned, r.brain);  // α = 0
  c.method = "thesis";
  const LearningResult still = learn(sim, r, kGoal, c, 42);
  EXPECT_EQ(still.episodeRewards[0], still.episodeRewards[1]);
  // Motor records hold what the servo got: the clamped samples, inside [0, 1].
  for (float v : ra.firstEpisodeMotors) EXPECT_TRUE(v >= 0.0f && v <= 1.0f) << v;
}

TEST(Learn, StochasticMethodSkipsRecurrentBrains) {
  robot::Robot r = oneHingeRobot(10);
  Rng rng(10);
  r.brain = brain::randomBrain(brain::BrainKind::Recurrent, r.body, rng, {});
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(2);
  c.method = "stochastic";
  const LearningResult res = learn(sim, r, kGoal, c, 5);
  if (brain::allWeightsZero(r.brain)) GTEST_SKIP() << "all-zero brain";
  EXPECT_TRUE(res.skipped);
  EXPECT_NE(res.skipReason.find("feed-forward"), std::string::npos) << res.skipReason;
  EXPECT_EQ(res.learned, r.brain);
}

TEST(Learn, ExplodingWeightsEndLearningAsInvalidAndKeepTheLastGoodBrain) {
  const robot::Robot r = oneHingeRobot(9);
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c = shortConfig(3);
  c.alpha = 1e308;  // the first update overflows
  const LearningResult res = learn(sim, r, kGoal, c, 1);
  EXPECT_FALSE(res.valid);
  EXPECT_NE(res.invalidReason.find("non-finite"), std::string::npos) << res.invalidReason;
  EXPECT_NE(res.invalidReason.find("episode 1"), std::string::npos) << res.invalidReason;
  EXPECT_EQ(res.learned, r.brain);  // no episode completed
  EXPECT_EQ(&inheritedBrain(r.brain, res, c), &r.brain);
}

TEST(Learn, RecurrentBrainsLearnWithTheSimplifiedError) {
  robot::Robot r = oneHingeRobot(10);
  Rng rng(10);
  r.brain = brain::randomBrain(brain::BrainKind::Recurrent, r.body, rng, {});
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  const LearningResult res = learn(sim, r, kGoal, shortConfig(2), 5);
  ASSERT_TRUE(res.valid) << res.invalidReason;
  if (res.trainedWeights == 0) {
    EXPECT_TRUE(res.skipped);  // an oscillator output has nothing to train
  } else {
    EXPECT_NE(res.learned, r.brain);
    EXPECT_EQ(res.learned.neurons, r.brain.neurons);
  }
}

// ---- the hot loop --------------------------------------------------------------------------------------

TEST(LearningSession, SteadyStateControlLoopAllocatesNothing) {
  if (!RECOLAB_COUNT_ALLOCATIONS)
    GTEST_SKIP() << "AddressSanitizer owns operator new; counted in the plain build";
  for (const std::string method : {"thesis", "stochastic"})
    for (const std::string reward : {"euclid", "steer", "sensor"}) {
      const robot::Robot r = oneHingeRobot(11, /*withIr=*/true);
      arena::Arena arena;
      sim::SimConfig noisy;
      noisy.noise.sensorSigma = 0.01;
      sim::Simulation sim(r, arena, noisy);
      LearningConfig c = shortConfig(3, 2.0);
      c.reward = reward;
      c.method = method;
      LearningSession session(sim, r.brain, &r.body, kGoal, c, 7);
      EXPECT_EQ(session.reward().name(), reward);
      std::vector<float> record(static_cast<std::size_t>(session.stepsPerEpisode()));
      session.recordInto(record.data(), session.stepsPerEpisode());
      session.beginEpisode(0);
      for (int i = 0; i < 5; ++i) ASSERT_TRUE(session.step());  // warm-up (first contacts, caches)

      const long long before = test::allocationCount();
      int steps = 5;
      while (session.step()) ++steps;
      for (int ep = 1; ep < 3; ++ep) {
        session.beginEpisode(ep);
        while (session.step()) ++steps;
      }
      const long long allocations = test::allocationCount() - before;
      EXPECT_TRUE(session.valid()) << session.invalidReason();
      EXPECT_EQ(steps, session.stepsPerEpisode() * 3);
      EXPECT_EQ(allocations, 0) << method << ", " << reward << ": allocations in " << steps
                                << " control steps";
    }
  // The counter itself works (otherwise the check above could not fail).
  const long long before = test::allocationCount();
  auto probe = std::make_unique<double>(1.0);
  EXPECT_EQ(test::allocationCount() - before, 1);
}

}  // namespace
}  // namespace recolab::learning
