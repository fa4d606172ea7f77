// SPDX-License-Identifier: GPL-3.0-or-later
// The run database: exact round-trip of robots and results (including the learning BLOBs), atomic
// generation commits, genealogy queries and file errors.

#include "recolab/evolution/run_store.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "recolab/sim/simulation.hpp"
#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

Experiment smallExperiment() {
  Experiment e;
  e.ea.mu = 2;
  e.ea.lambda = 2;
  e.arena = arena::loadArena(test::sourceDir() / "arenas" / "open.json");
  e.arenaFile = "open";
  e.fitness.name = "distance";
  return e;
}

StoredRobot makeRobot(std::uint64_t id, int generation, std::vector<std::uint64_t> parents, double fitness) {
  Rng rng(id);
  robot::RandomRobotConfig rc;
  StoredRobot s;
  s.robot = robot::randomRobot(rng, rc);
  s.robot.provenance = {
      id, std::move(parents), generation, {"node_insertion", "brain"}, generation ? "mutation" : "random"};
  s.result.robotId = id;
  s.result.score.fitness = fitness;
  s.result.score.terms = {
      {"f_t", 1.0 / 3.0}, {"f_a", 7.25}, {"f_g", 0.0}};  // not alphabetical: order must survive
  s.result.score.reachedGoal = fitness > 5;
  s.result.score.reachTime = fitness > 5 ? 12.5 : -1.0;
  s.result.seconds = 0.5;
  return s;
}

RunState stateFor(int generation, std::vector<std::uint64_t> pop, std::uint64_t next) {
  RunState st;
  st.generation = generation;
  st.population = std::move(pop);
  st.rngState = Rng(generation + 100).stateString();
  st.nextRobotId = next;
  return st;
}

GenerationStats statsFor(int generation) {
  GenerationStats g;
  g.generation = generation;
  g.best = 1.0 + generation;
  g.mean = 0.1 * 3;  // not exactly representable: must come back bit-identical
  g.evaluations = 2;
  g.seconds = 0.25;
  return g;
}

TEST(RunStore, RobotsAndResultsRoundTripExactly) {
  const auto file = test::scratchDir("store-roundtrip") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  StoredRobot a = makeRobot(1, 0, {}, 2.0 / 3.0);
  StoredRobot b = makeRobot(2, 0, {}, 9.0);
  // b learned: rewards and motor signals as float BLOBs, fitness before learning, a learned brain.
  learning::LearningResult l;
  l.episodeRewards = {-1.5f, -1.25f, 1e-7f, 3.4e38f};
  l.firstEpisodeMotors = {0.0f, 0.25f, 1.0f, 0.5f};
  l.lastEpisodeMotors = {1.0f, 0.0f, 0.75f, 0.125f};
  l.motors = 2;
  l.learned = b.robot.brain;
  if (!l.learned.connections.empty()) l.learned.connections.front().weight = 0.123456789;
  b.result.learning = l;
  b.result.fitnessBeforeLearning = 4.5;
  // A skipped learner and an invalid robot.
  a.result.valid = false;
  a.result.invalidReason = "diverged: part P3 flew away";
  a.result.learning = learning::LearningResult{};
  a.result.learning->skipped = true;
  a.result.learning->skipReason = "all weights are zero";
  a.result.learning->learned = a.robot.brain;
  store.commitGeneration({a, b}, statsFor(0), stateFor(0, {2, 1}, 3));

  const auto back = RunStore::open(file, true);
  const auto ra = back.robot(1), rb = back.robot(2);
  ASSERT_TRUE(ra && rb);
  EXPECT_EQ(ra->robot, a.robot);
  EXPECT_EQ(ra->result, a.result);
  EXPECT_EQ(rb->robot, b.robot);
  EXPECT_EQ(rb->result, b.result);
  EXPECT_EQ(rb->result.learning->episodeRewards, l.episodeRewards);
  EXPECT_EQ(rb->result.seconds, 0.5);
  EXPECT_FALSE(back.robot(3));
  const auto pop = back.population(0);
  ASSERT_EQ(pop.size(), 2u);
  EXPECT_EQ(pop[0].robot.provenance.id, 2u);  // rank order, not id order
  ASSERT_EQ(back.stats().size(), 1u);
  EXPECT_EQ(back.stats()[0], statsFor(0));
  EXPECT_EQ(back.stats()[0].seconds, 0.25);
  const RunState st = back.state();
  EXPECT_EQ(st.generation, 0);
  EXPECT_EQ(st.population, (std::vector<std::uint64_t>{2, 1}));
  EXPECT_EQ(st.rngState, Rng(100).stateString());
  EXPECT_EQ(st.nextRobotId, 3u);
  EXPECT_EQ(back.experiment(), smallExperiment());
}

TEST(RunStore, GenerationsCommitInOrderAndAtomically) {
  const auto file = test::scratchDir("store-order") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  EXPECT_EQ(store.state().generation, -1);
  // Skipping generation 0 is refused, and nothing of it is written.
  EXPECT_THROW(store.commitGeneration({makeRobot(1, 1, {}, 1.0)}, statsFor(1), stateFor(1, {1}, 2)), Error);
  EXPECT_TRUE(store.allRobots().empty());
  store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                         stateFor(0, {2, 1}, 3));
  // A duplicate robot id fails inside the transaction: the whole generation is rolled back.
  EXPECT_THROW(store.commitGeneration({makeRobot(3, 1, {2}, 1.0), makeRobot(1, 1, {2}, 1.0)}, statsFor(1),
                                      stateFor(1, {2, 3}, 4)),
               Error);
  EXPECT_EQ(store.state().generation, 0);
  EXPECT_EQ(store.allRobots().size(), 2u);
  EXPECT_EQ(store.stats().size(), 1u);
  EXPECT_FALSE(store.robot(3));
}

TEST(RunStore, BestIdsAreTheTopRankedRobotOfEachGeneration) {
  const auto file = test::scratchDir("store-best") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  EXPECT_TRUE(store.bestIds().empty());
  // Ranked populations {2, 1} then {3, 2}: the first id of each is its best.
  store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                         stateFor(0, {2, 1}, 3));
  store.commitGeneration({makeRobot(3, 1, {2}, 3.0)}, statsFor(1), stateFor(1, {3, 2}, 4));
  const std::map<int, std::uint64_t> expected{{0, 2u}, {1, 3u}};
  EXPECT_EQ(store.bestIds(), expected);
  for (const auto& [generation, id] : expected)
    EXPECT_EQ(store.population(generation).front().robot.provenance.id, id);  // the slow way agrees
}

TEST(RunStore, LineageAndChildren) {
  const auto file = test::scratchDir("store-lineage") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                         stateFor(0, {2, 1}, 3));
  store.commitGeneration({makeRobot(3, 1, {2}, 3.0), makeRobot(4, 1, {2, 1}, 0.5)}, statsFor(1),
                         stateFor(1, {3, 2}, 5));
  store.commitGeneration({makeRobot(5, 2, {4, 3}, 4.0), makeRobot(6, 2, {3}, 0.1)}, statsFor(2),
                         stateFor(2, {5, 3}, 7));
  // 5 ← (4, 3); 4 ← (2, 1); 3 ← 2: breadth-first, each once.
  std::vector<std::uint64_t> ids;
  for (const auto& r : store.lineage(5)) ids.push_back(r.robot.provenance.id);
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{5, 4, 3, 2, 1}));
  EXPECT_EQ(store.children(2), (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(store.children(3), (std::vector<std::uint64_t>{5, 6}));
  EXPECT_TRUE(store.children(6).empty());
  EXPECT_THROW(store.lineage(99), Error);
}

TEST(RunStore, MetaAndReadOnly) {
  const auto file = test::scratchDir("store-meta") / "run.db";
  {
    auto store = RunStore::create(file, smallExperiment());
    store.setMeta("status", "running");
    store.setMeta("status", "finished");
    EXPECT_EQ(store.meta("status"), "finished");
    EXPECT_FALSE(store.meta("nothing"));
  }
  auto ro = RunStore::open(file, true);
  EXPECT_EQ(ro.meta("status"), "finished");
  EXPECT_THROW(ro.setMeta("status", "x"), Error);
}

TEST(RunStore, RecordsThePhysicsRevisionAndNamesAMismatch) {
  const auto file = test::scratchDir("store-physics") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  EXPECT_EQ(store.physicsRevision(), sim::kPhysicsRevision);
  EXPECT_EQ(store.physicsNotice(), "");
  // A database written by the first simulator (revision 1: recorded so, or not recorded at all).
  store.setMeta("physics_revision", "1");
  EXPECT_EQ(store.physicsRevision(), 1);
  const std::string notice = store.physicsNotice();
  EXPECT_NE(notice.find(file.string()), std::string::npos) << notice;
  EXPECT_NE(notice.find("revision 1"), std::string::npos) << notice;
  EXPECT_NE(notice.find("revision " + std::to_string(sim::kPhysicsRevision)), std::string::npos) << notice;
  // Revision 2 (Bullet's world, before the engine was a setting): an experiment stored without an engine
  // resumes on the "bullet" engine, which computes revision 2 exactly, so there is nothing to warn about.
  Json old = toJson(smallExperiment());
  old["sim"].erase("engine");
  store.setMeta("experiment", old.dump());
  store.setMeta("physics_revision", "2");
  EXPECT_EQ(store.experiment().sim.engine, sim::Engine::Bullet);
  EXPECT_EQ(store.physicsNotice(), "");
  store.setMeta("physics_revision", "1");  // revision 1 cannot be reproduced
  EXPECT_NE(store.physicsNotice().find("revision 1"), std::string::npos);
  // A run of this revision whose experiment names no engine (a hand-written file) has the default.
  store.setMeta("physics_revision", std::to_string(sim::kPhysicsRevision));
  EXPECT_EQ(store.experiment().sim.engine, sim::Engine::Robot);
  store.setMeta("physics_revision", "two");
  try {
    (void)store.physicsRevision();
    FAIL() << "a non-numeric revision must be an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("physics_revision"), std::string::npos) << e.what();
  }
}

TEST(RunStore, FileErrors) {
  const auto dir = test::scratchDir("store-errors");
  const auto file = dir / "run.db";
  RunStore::create(file, smallExperiment());
  EXPECT_THROW(RunStore::create(file, smallExperiment()), Error);  // exists
  EXPECT_NO_THROW(RunStore::create(file, smallExperiment(), true));
  EXPECT_THROW(RunStore::open(dir / "missing.db"), Error);
  {
    std::ofstream(dir / "text.db") << "this is not a database, just text long enough to be read as a header";
  }
  try {
    RunStore::open(dir / "text.db");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("text.db"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace recolab::evolution
