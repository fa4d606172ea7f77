// SPDX-License-Identifier: GPL-3.0-or-later
// The run database: exact round-trip of robots and results (including the learning BLOBs), atomic
// generation commits, genealogy queries and file errors; and its faults: the main file alone holds every
// committed generation, one writer at a time, damage is detected and named.

#include "recolab/evolution/run_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <iterator>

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

// Runs SQL on a closed run database directly (to damage it as a disk, a crash or a careless tool would).
void rawExec(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.string().c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

std::int64_t rawInteger(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::int64_t v = -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

std::string fileBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void overwrite(const std::filesystem::path& file, std::int64_t offset, const std::string& bytes) {
  std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(offset);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Generations 0..last of a small run: 2 robots each, every robot's parent the best of the previous one.
void commitGenerations(RunStore& store, int first, int last) {
  for (int g = first; g <= last; ++g) {
    const std::uint64_t a = 2 * static_cast<std::uint64_t>(g) + 1;
    std::vector<std::uint64_t> parents;
    if (g > 0) parents.push_back(a - 2);
    store.commitGeneration({makeRobot(a, g, parents, 1.0 + g), makeRobot(a + 1, g, parents, 0.5)},
                           statsFor(g), stateFor(g, {a, a + 1}, a + 2));
  }
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunStoreFaults, MainFileAloneHoldsEveryCommittedGeneration) {
  const auto dir = test::scratchDir("store-fault-copy");
  const auto file = dir / "run.db";
  const auto copyDir = dir / "copy";
  std::filesystem::create_directories(copyDir);
  {
    auto store = RunStore::create(file, smallExperiment());
    commitGenerations(store, 0, 4);
    store.setMeta("status", "running");
    // A byte copy of run.db alone, taken while the run is open for writing (as a backup tool or `cp` would,
    // without the -wal): the whole run up to the last commit.
    std::filesystem::copy_file(file, copyDir / "run.db", std::filesystem::copy_options::overwrite_existing);
    const auto copy = RunStore::open(copyDir / "run.db", true);
    EXPECT_EQ(copy.state().generation, 4);
    EXPECT_EQ(copy.stats().size(), 5u);
    EXPECT_EQ(copy.allRobots().size(), 10u);
    EXPECT_EQ(copy.meta("status"), "running");
    EXPECT_EQ(copy.population(4).front().robot.provenance.id, 9u);
  }
  // Closed: one self-contained file, nothing beside it.
  for (const char* suffix : {"-wal", "-shm", "-journal", ".lock"})
    EXPECT_FALSE(std::filesystem::exists(file.string() + suffix)) << suffix;
  EXPECT_EQ(rawInteger(file, "SELECT count(*) FROM generations"), 5);
  // Resumed (and in WAL mode again while open), then closed again: still one file.
  {
    auto store = RunStore::open(file);
    commitGenerations(store, 5, 6);
    std::filesystem::copy_file(file, copyDir / "run.db", std::filesystem::copy_options::overwrite_existing);
    std::filesystem::remove(copyDir / "run.db-wal");
    std::filesystem::remove(copyDir / "run.db-shm");
    EXPECT_EQ(RunStore::open(copyDir / "run.db", true).state().generation, 6);
  }
  EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal"));
  EXPECT_EQ(RunStore::open(file, true).stats().size(), 7u);
}

TEST(RunStoreFaults, OneWriterAtATime) {
  const auto dir = test::scratchDir("store-fault-writers");
  const auto file = dir / "run.db";
  const std::string pid = "PID " + std::to_string(::getpid());
  {
    auto writer = RunStore::create(file, smallExperiment());
    commitGenerations(writer, 0, 1);
    // A second writer, resuming or overwriting, is refused at once, naming the process that writes.
    for (const std::string& e : {errorOf([&] { (void)RunStore::open(file); }),
                                 errorOf([&] { (void)RunStore::create(file, smallExperiment(), true); })}) {
      EXPECT_NE(e.find("another process is writing"), std::string::npos) << e;
      EXPECT_NE(e.find(pid), std::string::npos) << e;
      EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    }
    // Overwriting deleted nothing, and the writer goes on; readers are welcome.
    commitGenerations(writer, 2, 2);
    EXPECT_EQ(RunStore::open(file, true).state().generation, 2);
  }
  // Once the writer has closed the run, the next one may write it.
  auto next = RunStore::open(file);
  EXPECT_EQ(next.state().generation, 2);
}

TEST(RunStoreFaults, HeaderDamageIsNamed) {
  const auto dir = test::scratchDir("store-fault-header");
  const auto file = dir / "run.db";
  {
    auto store = RunStore::create(file, smallExperiment());
    commitGenerations(store, 0, 1);
  }
  overwrite(file, 0, "garbage garbage!");  // the 16-byte "SQLite format 3" magic
  for (bool readOnly : {true, false}) {
    const std::string e = errorOf([&] { (void)RunStore::open(file, readOnly); });
    EXPECT_NE(e.find(file.string() + ": damaged SQLite file"), std::string::npos) << e;
    EXPECT_EQ(e.find("not a ReCoLab run database"), std::string::npos) << e;
  }
  // An SQLite database of another application is still "not a ReCoLab run database".
  rawExec(dir / "other.db", "CREATE TABLE t(x)");
  EXPECT_NE(errorOf([&] { (void)RunStore::open(dir / "other.db", true); }).find("not a ReCoLab run database"),
            std::string::npos);
}

TEST(RunStoreFaults, DamagedFileIsNotContinued) {
  const auto dir = test::scratchDir("store-fault-integrity");
  const auto file = dir / "run.db";
  {
    auto store = RunStore::create(file, smallExperiment());
    commitGenerations(store, 0, 3);
  }
  // Smash the b-tree page of the parent index: the run's state and meta still read, but the file is
  // damaged, and appending to it would build on that damage.
  const std::int64_t pageSize = rawInteger(file, "PRAGMA page_size");
  const std::int64_t root =
      rawInteger(file, "SELECT rootpage FROM sqlite_master WHERE name = 'robot_parents_by_parent'");
  ASSERT_GT(root, 1);
  overwrite(file, (root - 1) * pageSize, std::string(16, '\xff'));
  const std::string before = fileBytes(file);
  const std::string e = errorOf([&] { (void)RunStore::open(file); });
  EXPECT_NE(e.find(file.string() + ": damaged SQLite file"), std::string::npos) << e;
  EXPECT_NE(e.find("integrity check"), std::string::npos) << e;
  EXPECT_EQ(fileBytes(file), before) << "a refused file must be left exactly as it was";
  EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal"));
}

TEST(RunStoreFaults, DamagedGenomeNamesTheRobot) {
  const auto dir = test::scratchDir("store-fault-genome");
  const auto file = dir / "run.db";
  {
    auto store = RunStore::create(file, smallExperiment());
    commitGenerations(store, 0, 1);
  }
  // Robot 3's genome lost its tail, replaced by 977 NUL bytes (as a torn write can leave it).
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.string().c_str(), &db), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT genome FROM robots WHERE id = 3", -1, &s, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
    std::string genome(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)),
                       static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
    sqlite3_finalize(s);
    genome = genome.substr(0, genome.size() / 2) + std::string(977, '\0');
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE robots SET genome = ? WHERE id = 3", -1, &s, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(s, 1, genome.data(), static_cast<int>(genome.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
    sqlite3_close(db);
  }
  const auto store = RunStore::open(file, true);
  for (const std::string& e :
       {errorOf([&] { (void)store.robot(3); }), errorOf([&] { (void)store.population(1); })}) {
    EXPECT_NE(e.find(file.string() + ": robot 3"), std::string::npos) << e;
    EXPECT_NE(e.find("damaged"), std::string::npos) << e;
    EXPECT_EQ(e.find('\0'), std::string::npos) << "NUL bytes in the message";
  }
  EXPECT_TRUE(store.robot(4));  // the others still read
}

}  // namespace
}  // namespace recolab::evolution
