// SPDX-License-Identifier: GPL-3.0-or-later
// evaluateRobot with the real simulator (short evaluations): determinism, invalid robots without throwing,
// the best of TR trials, learning bookkeeping and Lamarckian write-back, and a tiny real run that gives the
// same database on 1 and 2 threads.

#include <gtest/gtest.h>

#include <cmath>

#include "recolab/evolution/evolver.hpp"
#include "support/experiments.hpp"
#include "support/fixtures.hpp"
#include "support/scenes.hpp"

namespace recolab::evolution {
namespace {

Experiment quick() {
  Experiment e;
  e.seed = 3;
  e.ea.mu = 3;
  e.ea.lambda = 3;
  e.sim.seconds = 0.6;
  test::useOpenArena(e);
  e.fitness.name = "distance";
  return e;
}

robot::Robot someRobot(std::uint64_t seed, brain::BrainKind kind = brain::BrainKind::Recurrent) {
  robot::Robot r = test::randomRobot(seed, 4, 6, kind);
  r.provenance.id = seed;
  return r;
}

TEST(EvaluateRobot, DeterministicAndJsonRoundTrip) {
  const Experiment e = quick();
  const robot::Robot r = someRobot(11);
  const EvaluationResult a = evaluateRobot(e, r, 7);
  const EvaluationResult b = evaluateRobot(e, r, 7);
  EXPECT_TRUE(a.valid) << a.invalidReason;
  EXPECT_EQ(a.robotId, 11u);
  EXPECT_EQ(a, b);
  EXPECT_GE(a.score.fitness, 0.0);
  const Json j = toJson(a);
  EXPECT_EQ(evaluationResultFromJson(JsonCursor(j, "x")), a);
}

TEST(EvaluateRobot, ConstraintViolationIsInvalidNotAThrow) {
  Experiment e = quick();
  e.body.constraints.maxParts = 2;  // the robot has 4..6 parts
  EvaluationResult r;
  ASSERT_NO_THROW(r = evaluateRobot(e, someRobot(12), 1));
  EXPECT_FALSE(r.valid);
  EXPECT_FALSE(r.invalidReason.empty());
  EXPECT_EQ(r.score.fitness, 0.0);
}

TEST(EvaluateRobot, LeavingTheArenaThroughItsWallsIsInvalid) {
  // A core that ends beyond the walls cannot have got there inside the arena (e.g. it tunnelled through a
  // wall while the divergence guards were raised): invalid, fitness 0. Placed 10 m out in the 4 m arena.
  Experiment e = quick();
  const robot::Robot r = someRobot(11);
  ASSERT_TRUE(evaluateRobot(e, r, 7).valid);
  e.arena.starts = {arena::Pose2{10.0, 0.0, 0.0}};
  const EvaluationResult out = evaluateRobot(e, r, 7);
  EXPECT_FALSE(out.valid);
  EXPECT_NE(out.invalidReason.find("left the arena through its walls"), std::string::npos)
      << out.invalidReason;
  EXPECT_EQ(out.score.fitness, 0.0);
  // Without walls (height 0) the floor goes on, and so may the robot.
  e.arena.wallHeight = 0.0;
  EXPECT_TRUE(evaluateRobot(e, r, 7).valid);
  // The rule itself: 4 m arena, 0.05 m walls, 0.1 m tolerance -> the limit is |x| <= 2.15 m.
  const arena::Arena open = arena::loadArena(test::sourceDir() / "arenas" / "open.json");
  EXPECT_FALSE(arena::outsideWalls(open, 2.14, -2.14));
  EXPECT_TRUE(arena::outsideWalls(open, 2.16, 0.0));
  EXPECT_TRUE(arena::outsideWalls(open, 0.0, -3e10));
  EXPECT_TRUE(arena::outsideWalls(open, std::nan(""), 0.0));
}

TEST(EvaluateRobot, UnbuildableRobotIsInvalidNotAThrow) {
  const Experiment e = quick();
  robot::Robot r = someRobot(13);
  r.brain.neurons.clear();  // brain no longer matches the body
  r.brain.connections.clear();
  EvaluationResult res;
  ASSERT_NO_THROW(res = evaluateRobot(e, r, 1));
  EXPECT_FALSE(res.valid);
  EXPECT_FALSE(res.invalidReason.empty());
}

TEST(EvaluateRobot, BestOfTrialsIsAtLeastTheFirstTrial) {
  Experiment e = quick();
  e.sim.noise.motorFraction = 0.3;  // trials differ only by their noise streams
  e.sim.noise.sensorSigma = 0.1;
  const robot::Robot r = someRobot(14);
  const EvaluationResult one = evaluateRobot(e, r, 2);
  e.fitness.trials = 4;
  const EvaluationResult four = evaluateRobot(e, r, 2);
  ASSERT_TRUE(one.valid && four.valid);
  EXPECT_GE(four.score.fitness, one.score.fitness);
}

TEST(EvaluateRobot, LearningRecordsBeforeAndAfterAndWritesBack) {
  Experiment e = quick();
  e.brain.kind = brain::BrainKind::FeedForward;
  e.learning.enabled = true;
  e.learning.episodes = 3;
  e.learning.episodeSeconds = 0.4;
  e.learning.alpha = 0.1;
  e.goal = "A";
  e.fitness.name = "goal";
  const robot::Robot r = someRobot(15, brain::BrainKind::FeedForward);
  ASSERT_FALSE(brain::allWeightsZero(r.brain));
  const EvaluationResult res = evaluateRobot(e, r, 4);
  ASSERT_TRUE(res.valid) << res.invalidReason;
  ASSERT_TRUE(res.learning);
  EXPECT_FALSE(res.learning->skipped);
  EXPECT_EQ(res.learning->episodeRewards.size(), 3u);
  ASSERT_TRUE(res.fitnessBeforeLearning);
  // Before learning, the fitness is that of the unlearned brain: the same as evaluating with learning off.
  Experiment off = e;
  off.learning.enabled = false;
  EXPECT_EQ(*res.fitnessBeforeLearning, evaluateRobot(off, r, 4).score.fitness);
  // After learning, the judged brain is the learned one.
  robot::Robot learned = r;
  learned.brain = res.learning->learned;
  EXPECT_EQ(res.score.fitness, evaluateRobot(off, learned, 4).score.fitness);

  // All-zero weights: learning is skipped (bootstrapping) and the robot is still judged.
  robot::Robot zero = r;
  for (auto& c : zero.brain.connections) c.weight = 0.0;
  const EvaluationResult z = evaluateRobot(e, zero, 4);
  ASSERT_TRUE(z.learning);
  EXPECT_TRUE(z.learning->skipped);
  EXPECT_TRUE(z.valid);

  // In a run, a Lamarckian robot's stored genome carries the learned weights.
  e.ea.mu = 2;
  e.ea.lambda = 2;
  const auto file = test::scratchDir("evaluate-lamarck") / "run.db";
  auto store = RunStore::create(file, e);
  auto ex = makeThreadExecutor(2);
  Evolver(store, *ex).run(0);
  for (const auto& s : store.allRobots()) {
    ASSERT_TRUE(s.result.learning);
    if (!s.result.learning->skipped && s.result.valid) {
      EXPECT_EQ(s.robot.brain, s.result.learning->learned);
    }
  }
}

TEST(EvaluateRobot, RealRunIsTheSameOnOneAndTwoThreads) {
  const Experiment e = quick();
  std::vector<std::vector<StoredRobot>> runs;
  for (int threads : {1, 2}) {
    const auto file = test::scratchDir("evaluate-threads-" + std::to_string(threads)) / "run.db";
    auto store = RunStore::create(file, e);
    auto ex = makeThreadExecutor(threads);
    EXPECT_EQ(Evolver(store, *ex).run(2), 2);
    runs.push_back(store.allRobots());
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].robot, runs[1][i].robot);
    EXPECT_EQ(runs[0][i].result, runs[1][i].result);
  }
}

TEST(ReplayRobot, ReproducesTheEvaluatedPath) {
  const Experiment e = quick();
  const robot::Robot r = someRobot(16);
  const auto out = replayRobot(e, r, 9, true);
  EXPECT_TRUE(out.valid);
  EXPECT_FALSE(out.recording.samples.empty());
  EXPECT_EQ(out.recording.frames.size(), out.recording.samples.size());
  // Distance fitness = distance of the replayed end from the start.
  const double d = std::hypot(out.end.x - out.start.x, out.end.y - out.start.y);
  EXPECT_NEAR(d, evaluateRobot(e, r, 9).score.fitness, test::kTight);
}

}  // namespace
}  // namespace recolab::evolution
