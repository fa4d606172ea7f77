// SPDX-License-Identifier: GPL-3.0-or-later
// The run database: exact round-trip of robots and results (including the learning BLOBs), atomic
// generation commits, genealogy queries, the physics revision it records and file errors. Its file as
// stored (compressed genomes, faults) is tested in run_store_file_test.cpp.

#include "recolab/evolution/run_store.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "recolab/sim/revisions.hpp"
#include "support/fixtures.hpp"
#include "support/stored_runs.hpp"

namespace recolab::evolution {
namespace {

using namespace recolab::test;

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

TEST(RunStore, PopulationIdsAndForEachRobotAgreeWithTheFullReads) {
  const auto file = test::scratchDir("store-visit") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  EXPECT_TRUE(store.populationIds().empty());
  store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                         stateFor(0, {2, 1}, 3));
  store.commitGeneration({makeRobot(3, 1, {2}, 3.0), makeRobot(4, 1, {1}, 0.5)}, statsFor(1),
                         stateFor(1, {3, 2}, 5));
  const std::map<int, std::vector<std::uint64_t>> expected{{0, {2u, 1u}}, {1, {3u, 2u}}};
  EXPECT_EQ(store.populationIds(), expected);
  std::vector<StoredRobot> visited;
  store.forEachRobot([&](const StoredRobot& r) { visited.push_back(r); });
  const auto all = store.allRobots();
  ASSERT_EQ(visited.size(), 4u);
  ASSERT_EQ(all.size(), 4u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(visited[i].robot.provenance.id, i + 1);  // id order
    EXPECT_EQ(visited[i].robot, all[i].robot);
    EXPECT_EQ(visited[i].result, all[i].result);
  }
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

// A study begun with an earlier revision makes its new runs with it: a store made so records that revision,
// and resumes without a notice; a revision this build does not compute exactly is refused, naming it.
TEST(RunStore, IsMadeWithAnEarlierRevisionThisBuildStillComputes) {
  const auto dir = test::scratchDir("store-earlier-revision");
  const int earlier = sim::kPhysicsRevision - 1;
  {
    auto store = RunStore::create(dir / "earlier.db", smallExperiment(), false, earlier);
    EXPECT_EQ(store.physicsRevision(), earlier);
    EXPECT_EQ(store.physicsNotice(), "");
    EXPECT_NE(store.physicsNote().find("revision " + std::to_string(earlier)), std::string::npos);
  }
  EXPECT_EQ(RunStore::open(dir / "earlier.db", true).physicsRevision(), earlier);
  for (const int revision : {1, sim::kLastRecolab3Revision, sim::kPhysicsRevision + 1}) {
    try {
      RunStore::create(dir / "refused.db", smallExperiment(), true, revision);
      ADD_FAILURE() << "revision " << revision << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("physics revision " + std::to_string(revision)), std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "refused.db")) << revision;
  }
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
  EXPECT_EQ(store.experiment().sim.engine, sim::Engine::Recolab);
  // Revision 6 and earlier gave the bullet engine Bullet's own contact model: an experiment stored then
  // without the field resumes with it, and computes what it computed then; one naming it keeps its choice.
  Json rev6 = toJson(smallExperiment());
  rev6["sim"]["engine"] = "bullet";
  rev6["sim"].erase("bulletContacts");
  store.setMeta("experiment", rev6.dump());
  store.setMeta("physics_revision", "6");
  EXPECT_EQ(store.experiment().sim.bulletContacts, sim::BulletContacts::Bullet);
  EXPECT_EQ(store.physicsNotice(), "");
  if (sim::kPhysicsRevision > 6) {
    store.setMeta("physics_revision", std::to_string(sim::kPhysicsRevision));
    EXPECT_EQ(store.experiment().sim.bulletContacts, sim::BulletContacts::Robogen);
  }
  rev6["sim"]["bulletContacts"] = "robogen";
  store.setMeta("experiment", rev6.dump());
  store.setMeta("physics_revision", "6");
  EXPECT_EQ(store.experiment().sim.bulletContacts, sim::BulletContacts::Robogen);
  // Revision 8 and earlier placed the parts exactly: an experiment stored then names no placement and
  // resumes with "exact", computing what it computed then, without a notice; revision 9 places them as
  // RoboGen's float build does.
  Json rev8 = toJson(smallExperiment());
  rev8["sim"].erase("partPlacement");
  store.setMeta("experiment", rev8.dump());
  store.setMeta("physics_revision", "8");
  EXPECT_EQ(store.experiment().sim.partPlacement, sim::PartPlacement::Exact);
  EXPECT_EQ(store.physicsNotice(), "");
  EXPECT_NE(store.physicsNote().find("revision 8"), std::string::npos) << store.physicsNote();
  // Revision 9's placement ("robogen" then) fell back to the exact layout beyond 1 mm: "robogen-1mm".
  store.setMeta("physics_revision", "9");
  EXPECT_EQ(store.experiment().sim.partPlacement, sim::PartPlacement::RobogenCapped);
  store.setMeta("physics_revision", "10");
  EXPECT_EQ(store.experiment().sim.partPlacement, sim::PartPlacement::Robogen);
  rev8["sim"]["partPlacement"] = "robogen";  // named: kept, whatever the revision
  store.setMeta("experiment", rev8.dump());
  store.setMeta("physics_revision", "8");
  EXPECT_EQ(store.experiment().sim.partPlacement, sim::PartPlacement::Robogen);
  // Revision 9 and earlier solved the bullet engine's steps by sequential impulses: resumed so, without a
  // notice; revision 10 solves them by Dantzig's pivoting; a named solver is kept.
  Json rev9 = toJson(smallExperiment());
  rev9["sim"]["engine"] = "bullet";
  rev9["sim"].erase("bulletSolver");
  store.setMeta("experiment", rev9.dump());
  store.setMeta("physics_revision", "9");
  EXPECT_EQ(store.experiment().sim.bulletSolver, sim::BulletSolver::Sequential);
  EXPECT_EQ(store.experiment().sim.partPlacement, sim::PartPlacement::RobogenCapped);
  EXPECT_EQ(store.physicsNotice(), "");
  EXPECT_NE(store.physicsNote().find("revision 9"), std::string::npos) << store.physicsNote();
  store.setMeta("physics_revision", "10");
  EXPECT_EQ(store.experiment().sim.bulletSolver, sim::BulletSolver::Dantzig);
  rev9["sim"]["bulletSolver"] = "dantzig";
  store.setMeta("experiment", rev9.dump());
  store.setMeta("physics_revision", "9");
  EXPECT_EQ(store.experiment().sim.bulletSolver, sim::BulletSolver::Dantzig);
  store.setMeta("experiment", old.dump());
  store.setMeta("physics_revision", std::to_string(sim::kPhysicsRevision));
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
