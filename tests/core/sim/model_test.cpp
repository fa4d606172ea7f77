// SPDX-License-Identifier: GPL-3.0-or-later
// The model and the state: Simulations over one shared sim::Model run exactly as Simulations that build
// their own, side by side and on several threads at once, and hold the model itself, not a copy.

#include "recolab/sim/model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/common/error.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/fnv_hash.hpp"

namespace recolab::sim {
namespace {

constexpr double kSeconds = 3.0;
constexpr std::uint64_t kSeed = 11;
constexpr int kThreads = 4;

// FNV-1a over every link's pose (and, for the model test, every sensor value) after every control step.
using Hash = test::Fnv1a;

class StateHasher : public StepObserver {
 public:
  bool observe(const Simulation& sim) override {
    links_.clear();
    sim.linkPoses(links_);
    hash.add(links_.data(), links_.size() * sizeof(LinkPose));
    const std::span<const double> s = sim.sensors();
    hash.add(s.data(), s.size_bytes());
    for (const double x : s) brightest = std::max(brightest, x);
    return true;
  }
  Hash hash;
  double brightest = 0.0;  // the largest sensor value seen

 private:
  std::vector<LinkPose> links_;
};

// RoboGen's cart with IR and light sensors, in a walled arena with an obstacle ahead and a light, with
// sensor and motor noise: the sensors' rays meet the model's arena boxes and every episode draws from its
// own noise stream.
struct Scene {
  robot::Robot robot;
  arena::Arena arena;
  SimConfig config;
};

Scene scene(Engine engine) {
  Scene s;
  const std::filesystem::path data = std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen-parts";
  s.robot = robot::loadRobot(data / "parts-cart" / "robot.json");
  s.arena.sizeX = s.arena.sizeY = 1.0;
  s.arena.obstacles.push_back({0.35, 0.0, 0.05, 0.3, 0.1, 0.3});
  s.arena.lights.push_back({0.4, 0.1, 0.2, 1.0});
  s.config.engine = engine;
  s.config.seconds = kSeconds;
  s.config.noise.sensorSigma = 0.01;
  s.config.noise.motorFraction = 0.05;
  return s;
}

std::uint64_t run(Simulation& sim, const brain::BrainGenome& brain, std::uint64_t seed = kSeed,
                  double* brightest = nullptr) {
  EvaluateOptions options;
  options.seed = seed;
  StateHasher hasher;
  const EvaluationOutcome o = runEpisode(sim, brain, options, &hasher);
  EXPECT_TRUE(o.valid) << o.invalidReason;
  EXPECT_GT(o.seconds, 0.0);
  if (brightest) *brightest = hasher.brightest;
  return hasher.hash.value;
}

class ModelEngines : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(Model, ModelEngines, ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const auto& info) { return std::string(engineName(info.param)); });

TEST_P(ModelEngines, SimulationsOfOneModelRunAsTheConvenienceConstructorsDo) {
  const Scene s = scene(GetParam());
  Simulation own(s.robot, s.arena, s.config);
  double brightest = 0.0;
  const std::uint64_t reference = run(own, s.robot.brain, kSeed, &brightest);
  EXPECT_GT(brightest, 0.5) << "the sensors should see the arena";

  const auto model = std::make_shared<const Model>(s.robot, s.arena, s.config);
  Simulation a(model), b(model);
  EXPECT_EQ(run(a, s.robot.brain), reference);
  EXPECT_EQ(run(b, s.robot.brain), reference);
  // Again after the other one ran, and with another seed (the noise streams are the Simulations' own).
  EXPECT_EQ(run(a, s.robot.brain), reference);
  EXPECT_EQ(run(b, s.robot.brain, kSeed + 1), run(own, s.robot.brain, kSeed + 1));
}

TEST_P(ModelEngines, SimulationsOfOneModelSteppedInTurnDoNotDisturbEachOther) {
  const Scene s = scene(GetParam());
  const auto model = std::make_shared<const Model>(s.robot, s.arena, s.config);
  Simulation alone(model);
  const std::uint64_t reference = run(alone, s.robot.brain);
  // Two states over the model, one control step each in turn, the second a step behind.
  Simulation a(model), b(model);
  a.reset(kSeed);
  b.reset(kSeed + 1);
  std::vector<double> outputs(static_cast<std::size_t>(model->motorCount()), 0.5);
  for (int k = 0; k < 50; ++k) {
    for (Simulation* sim : {&a, &b}) {
      for (std::size_t m = 0; m < outputs.size(); ++m)
        outputs[m] = (static_cast<std::size_t>(k) + m) % 2 ? 0.9 : 0.1;
      sim->setMotorTargets(outputs);
      ASSERT_TRUE(sim->stepControl()) << sim->invalidReason();
    }
  }
  // Interleaved episodes leave nothing behind in the model: a fresh episode on each still gives the
  // reference.
  EXPECT_EQ(run(a, s.robot.brain), reference);
  EXPECT_EQ(run(b, s.robot.brain), reference);
}

TEST_P(ModelEngines, OneModelRunsOnFourThreadsAtOnce) {
  const Scene s = scene(GetParam());
  const auto model = std::make_shared<const Model>(s.robot, s.arena, s.config);
  Simulation alone(model);
  const std::uint64_t reference = run(alone, s.robot.brain);
  std::vector<std::uint64_t> hashes(kThreads);
  std::vector<const Model*> seen(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Simulation sim(model);
      seen[static_cast<std::size_t>(t)] = &sim.model();
      StateHasher hasher;
      EvaluateOptions options;
      options.seed = kSeed;
      runEpisode(sim, s.robot.brain, options, &hasher);
      hashes[static_cast<std::size_t>(t)] = hasher.hash.value;
    });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(hashes[static_cast<std::size_t>(t)], reference) << "thread " << t;
    EXPECT_EQ(seen[static_cast<std::size_t>(t)], model.get()) << "thread " << t;
  }
}

TEST(Model, IsSharedNotCopied) {
  const Scene s = scene(Engine::Recolab);
  auto model = std::make_shared<const Model>(s.robot, s.arena, s.config);
  const Model* address = model.get();
  Simulation a(model), b(model);
  EXPECT_EQ(&a.model(), address);
  EXPECT_EQ(&b.model(), address);
  EXPECT_EQ(model.use_count(), 3);
  // A Simulation keeps its model alive.
  model.reset();
  EXPECT_EQ(&a.model(), address);
  Simulation own(s.robot, s.arena, s.config);
  EXPECT_EQ(run(a, s.robot.brain), run(own, s.robot.brain));
  // The convenience constructor's model is its own.
  EXPECT_NE(&own.model(), address);
}

TEST(Model, AnswersWhatTheSimulationDid) {
  const Scene s = scene(Engine::Recolab);
  const arena::Pose2 start{0.1, -0.2, 0.5};
  const auto model = std::make_shared<const Model>(s.robot, s.arena, s.config, &start);
  const Simulation sim(model);
  EXPECT_EQ(model->inputCount(), sim.inputCount());
  EXPECT_EQ(model->motorCount(), sim.motorCount());
  EXPECT_EQ(model->bodyCount(), sim.bodyCount());
  EXPECT_EQ(&model->config(), &sim.config());
  EXPECT_EQ(model->config(), s.config);
  EXPECT_EQ(model->arena(), s.arena);
  EXPECT_EQ(model->start(), start);
  EXPECT_EQ(model->bodyModel(), s.robot.body.model);
  const body::IoLayout io = body::ioLayout(s.robot.body);
  EXPECT_EQ(model->inputCount(), static_cast<int>(io.inputs.size()));
  EXPECT_EQ(model->motorCount(), static_cast<int>(io.outputs.size()));
  EXPECT_GT(model->mass(), 0.0);
  std::vector<LinkPose> links;
  sim.linkPoses(links);
  EXPECT_EQ(model->linkCount(), static_cast<int>(links.size()));
  const Model defaultStart(s.robot, s.arena, s.config);
  EXPECT_EQ(defaultStart.start(), s.arena.start());
}

TEST(Model, RefusesWhatCannotBeSimulated) {
  const Scene s = scene(Engine::Recolab);
  EXPECT_THROW(Simulation(std::shared_ptr<const Model>{}), Error);
  SimConfig bad = s.config;
  bad.timeStep = 0;
  EXPECT_THROW(Model(s.robot, s.arena, bad), Error);
}

}  // namespace
}  // namespace recolab::sim
