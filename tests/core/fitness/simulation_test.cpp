// SPDX-License-Identifier: GPL-3.0-or-later
// The fitness functions as observers of a real simulated evaluation: begin()/observe() read the core's pose
// and the time, and scoring the recorded trajectory afterwards gives exactly the live score.

#include "recolab/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "recolab/fitness/fitness.hpp"
#include "recolab/robot/robot.hpp"
#include "support/fixtures.hpp"

namespace recolab::fitness {
namespace {

TEST(FitnessInSimulation, LiveScoreEqualsReplayOfTheRecording) {
  const robot::Robot robot = robot::loadRobot(test::sourceDir() / "examples/spider.json");
  const arena::Arena arena = arena::loadArena(test::sourceDir() / "arenas/open.json");
  sim::SimConfig config;
  config.seconds = 2.0;
  sim::Simulation sim(robot, arena, config);

  FitnessContext ctx;
  ctx.arena = &arena;
  ctx.goal = *arena.findGoal("A");
  ctx.start = arena.start();
  ctx.parts = body::stats(robot.body).parts;
  ctx.seconds = config.seconds;
  ctx.controlPeriod = config.stepsPerControl() * config.timeStep;

  for (const char* name : {"distance", "goal", "astar", "astar-replan"}) {
    SCOPED_TRACE(name);
    auto live = makeFitness(defaultFitnessConfig(name), ctx);
    sim::EvaluateOptions options;
    options.recordSamples = true;
    const sim::EvaluationOutcome o = sim::runEpisode(sim, robot.brain, options, live.get());
    ASSERT_TRUE(o.valid) << o.invalidReason;
    ASSERT_FALSE(o.recording.samples.empty());
    const Score s = live->score();

    auto replay = makeFitness(defaultFitnessConfig(name), ctx);
    replay->beginAt(0.0, o.start.x, o.start.y);
    for (const auto& sample : o.recording.samples)
      if (!replay->observePose(sample.t, sample.core.x, sample.core.y)) break;
    EXPECT_EQ(replay->score(), s);

    if (std::string(name) == "distance") {
      // Independent: the episode's own start and end poses.
      EXPECT_NEAR(s.fitness, std::hypot(o.end.x - o.start.x, o.end.y - o.start.y), test::kTight);
    }
  }
}

}  // namespace
}  // namespace recolab::fitness
