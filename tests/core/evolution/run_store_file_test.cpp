// SPDX-License-Identifier: GPL-3.0-or-later
// The run database's file as stored, read and damaged directly with SQLite and zlib: compressed genomes
// (keyframes, children stored against their parents, chains past the keyframe limit) read back exactly and
// decode as docs/formats-rundb.md says, the text genomes of databases written before them, a newer schema
// refused; and its faults: the main file alone holds every committed generation, one writer at a time,
// damage is detected and named. The database's interface is tested in run_store_test.cpp.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <thread>

#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/fixtures.hpp"
#include "support/stored_runs.hpp"

namespace recolab::evolution {
namespace {

using namespace recolab::test;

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

// One column of every robot row, id order, as SQLite's own type name and the value's bytes.
std::vector<std::pair<std::string, std::string>> rawColumn(const std::filesystem::path& file,
                                                           const std::string& column) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  const std::string sql = "SELECT typeof(" + column + "), " + column + " FROM robots ORDER BY id";
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::pair<std::string, std::string>> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    const void* p = sqlite3_column_blob(s, 1);
    out.emplace_back(
        reinterpret_cast<const char*>(sqlite3_column_text(s, 0)),
        p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s, 1)))
          : std::string());
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

// The format as docs/formats-rundb.md describes it, decoded with zlib directly (not RunStore's code): a
// BLOB is a zlib stream, with the genome_base robot's decoded genome as preset dictionary when that is not
// NULL.
std::map<std::uint64_t, std::string> decodeIndependently(const std::filesystem::path& file) {
  const auto genomes = rawColumn(file, "genome");
  const auto bases = rawColumn(file, "genome_base");
  const auto ids = rawColumn(file, "id");
  std::map<std::uint64_t, std::string> text;
  for (std::size_t k = 0; k < genomes.size(); ++k) {
    const std::uint64_t id = std::stoull(ids[k].second);
    if (genomes[k].first == "text") {
      text[id] = genomes[k].second;
      continue;
    }
    EXPECT_EQ(genomes[k].first, "blob") << "robot " << id;
    z_stream z{};
    EXPECT_EQ(inflateInit(&z), Z_OK);
    const std::string& in = genomes[k].second;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    z.avail_in = static_cast<uInt>(in.size());
    std::string out(1 << 22, '\0');
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    int rc = inflate(&z, Z_FINISH);
    if (rc == Z_NEED_DICT) {
      EXPECT_EQ(bases[k].first, "integer") << "robot " << id << " needs a dictionary but names no base";
      const std::string& dict = text.at(std::stoull(bases[k].second));  // parents come first in id order
      EXPECT_EQ(inflateSetDictionary(&z, reinterpret_cast<const Bytef*>(dict.data()),
                                     static_cast<uInt>(dict.size())),
                Z_OK);
      rc = inflate(&z, Z_FINISH);
    } else {
      EXPECT_EQ(bases[k].first, "null") << "robot " << id << " names a base but was compressed alone";
    }
    EXPECT_EQ(rc, Z_STREAM_END) << "robot " << id;
    out.resize(z.total_out);
    inflateEnd(&z);
    text[id] = out;
  }
  return text;
}

StoredRobot storedChild(robot::Robot robot, double fitness) {
  StoredRobot s;
  s.robot = std::move(robot);
  s.result.robotId = s.robot.provenance.id;
  s.result.score.fitness = fitness;
  s.result.seconds = 0.5;
  return s;
}

TEST(RunStore, CompressedGenomesReadBackExactly) {
  const auto file = test::scratchDir("store-compressed") / "run.db";
  Experiment e = smallExperiment();
  e.ea.mu = 4;
  e.ea.lambda = 4;
  std::map<std::uint64_t, std::string> written;  // the genome JSON handed to the store, by robot id
  std::vector<std::uint64_t> lastPopulation;
  constexpr int kGenerations = 40;  // chains of up to 40 ancestors: past the keyframe limit (16)
  {
    auto store = RunStore::create(file, e);
    std::vector<StoredRobot> population;
    for (std::uint64_t id = 1; id <= 4; ++id) population.push_back(makeRobot(id, 0, {}, 1.0 * id));
    std::uint64_t next = 5;
    for (int g = 0; g <= kGenerations; ++g) {
      std::vector<StoredRobot> born;
      if (g == 0) {
        born = population;
      } else {
        // Mutated children of the previous population (as the evolver makes them), one a crossover child,
        // one a child of a robot that is not stored (a keyframe then).
        for (int k = 0; k < 4; ++k) {
          const auto& a = population[static_cast<std::size_t>(k)].robot;
          const auto& b = population[static_cast<std::size_t>((k + 1) % 4)].robot;
          robot::Robot child = makeChild(e, 7, next, g, a, k == 1 ? &b : nullptr);
          if (k == 3 && g == 20) child.provenance.parents = {9999};
          born.push_back(storedChild(std::move(child), 0.25 * static_cast<double>(next)));
          ++next;
        }
      }
      std::vector<std::uint64_t> ids;
      for (const auto& sr : born) {
        written[sr.robot.provenance.id] = robot::toJson(sr.robot).dump();
        ids.push_back(sr.robot.provenance.id);
      }
      store.commitGeneration(born, statsFor(g), stateFor(g, ids, next));
      population = born;
      lastPopulation = ids;
    }
  }
  ASSERT_EQ(written.size(), 4u * (kGenerations + 1));
  // Stored compressed: keyframes for the random robots, the orphan and every 16th link of a chain.
  const auto types = rawColumn(file, "genome");
  std::size_t storedBytes = 0, textBytes = 0;
  for (const auto& [type, bytes] : types) {
    EXPECT_EQ(type, "blob");
    storedBytes += bytes.size();
  }
  for (const auto& [id, text] : written) textBytes += text.size();
  EXPECT_LT(storedBytes * 3, textBytes) << "compressed " << storedBytes << " of " << textBytes << " bytes";
  EXPECT_EQ(rawInteger(file, "SELECT COUNT(*) FROM robots WHERE genome_base IS NULL AND generation = 0"), 4);
  EXPECT_EQ(rawInteger(file, "SELECT genome_base IS NULL FROM robots WHERE id = " +
                                 std::to_string(4 + 4 * 19 + 4)),  // the orphan of generation 20
            1);
  EXPECT_EQ(rawInteger(file, "SELECT MAX(genome_depth) FROM robots"), 15);
  EXPECT_GT(rawInteger(file, "SELECT COUNT(*) FROM robots WHERE genome_depth = 0 AND generation > 0"), 4);
  EXPECT_EQ(rawInteger(file,
                       "SELECT COUNT(*) FROM robots WHERE genome_base IS NOT NULL AND genome_base != "
                       "(SELECT parent FROM robot_parents WHERE child = id AND position = 0)"),
            0);
  EXPECT_EQ(rawInteger(file, "SELECT value FROM meta WHERE key = 'schema_version'"), 2);
  // The format, decoded without RunStore, gives the genomes written.
  EXPECT_EQ(decodeIndependently(file), written);

  // Every way of reading gives every genome back byte for byte, on fresh stores (nothing cached).
  auto textOf = [](const StoredRobot& r) { return robot::toJson(r.robot).dump(); };
  {
    const auto store = RunStore::open(file, true);
    const auto all = store.allRobots();
    ASSERT_EQ(all.size(), written.size());
    for (const auto& r : all) EXPECT_EQ(textOf(r), written.at(r.robot.provenance.id));
  }
  {
    const auto store = RunStore::open(file, true);  // newest first: every chain decoded from its keyframe
    for (auto it = written.rbegin(); it != written.rend(); ++it) {
      const auto r = store.robot(it->first);
      ASSERT_TRUE(r);
      EXPECT_EQ(textOf(*r), it->second) << "robot " << it->first;
    }
  }
  {
    const auto store = RunStore::open(file, true);
    for (const auto& r : store.population(kGenerations))
      EXPECT_EQ(textOf(r), written.at(r.robot.provenance.id));
    const auto line = store.lineage(lastPopulation.front());
    EXPECT_GT(line.size(), 16u);
    for (const auto& r : line) EXPECT_EQ(textOf(r), written.at(r.robot.provenance.id));
  }
  // Resumed, it goes on compressing against the population it read back.
  {
    auto store = RunStore::open(file);
    const auto population = store.population(kGenerations);
    robot::Robot child = makeChild(e, 7, 1000, kGenerations + 1, population.front().robot, nullptr);
    written[1000] = robot::toJson(child).dump();
    store.commitGeneration({storedChild(child, 1.0)}, statsFor(kGenerations + 1),
                           stateFor(kGenerations + 1, {1000}, 1001));
  }
  EXPECT_EQ(rawInteger(file, "SELECT genome_base FROM robots WHERE id = 1000"),
            static_cast<std::int64_t>(lastPopulation.front()));
  EXPECT_EQ(decodeIndependently(file), written);
  EXPECT_EQ(textOf(*RunStore::open(file, true).robot(1000)), written.at(1000));
}

TEST(RunStore, AFailedCommitLeavesNoGenomeToCompressAgainst) {
  const auto file = test::scratchDir("store-compress-rollback") / "run.db";
  auto store = RunStore::create(file, smallExperiment());
  store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                         stateFor(0, {2, 1}, 3));
  // Robot 3 is rolled back with its generation (robot 1 is a duplicate)...
  EXPECT_THROW(store.commitGeneration({makeRobot(3, 1, {2}, 1.0), makeRobot(1, 1, {2}, 1.0)}, statsFor(1),
                                      stateFor(1, {2, 3}, 4)),
               Error);
  // ...and another robot 3, and a child of it, are stored against the genomes that are in the file.
  StoredRobot other = makeRobot(30, 1, {2}, 1.0);
  other.robot.provenance.id = 3;
  other.result.robotId = 3;
  store.commitGeneration({other}, statsFor(1), stateFor(1, {3, 2}, 4));
  store.commitGeneration({makeRobot(4, 2, {3}, 1.0)}, statsFor(2), stateFor(2, {4, 3}, 5));
  const auto back = RunStore::open(file, true);
  EXPECT_EQ(back.robot(3)->robot, other.robot);
  EXPECT_EQ(back.robot(4)->robot, makeRobot(4, 2, {3}, 1.0).robot);
  EXPECT_EQ(decodeIndependently(file).at(3), robot::toJson(other.robot).dump());
}

TEST(RunStore, TextGenomesOfEarlierDatabasesReadAndStayText) {
  // A run written before genomes were compressed (schema version 1, the revision-5 build): every genome
  // reads as the JSON text it is, and resuming it keeps writing text.
  const auto file = test::scratchDir("store-text-genomes") / "run.db";
  std::filesystem::copy_file(test::sourceDir() / "tests" / "data" / "runs" / "revision5-robot-partial.db",
                             file, std::filesystem::copy_options::overwrite_existing);
  ASSERT_EQ(rawInteger(file, "SELECT value FROM meta WHERE key = 'schema_version'"), 1);
  const auto stored = rawColumn(file, "genome");
  {
    const auto store = RunStore::open(file, true);
    const auto all = store.allRobots();
    ASSERT_EQ(all.size(), stored.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
      EXPECT_EQ(stored[k].first, "text");
      EXPECT_EQ(robot::toJson(all[k].robot), Json::parse(stored[k].second)) << "robot " << k + 1;
    }
  }
  std::string childText;
  {
    auto store = RunStore::open(file);
    const RunState st = store.state();
    const Experiment e = store.experiment();
    const auto population = store.population(st.generation);
    robot::Robot child =
        makeChild(e, 7, st.nextRobotId, st.generation + 1, population.front().robot, nullptr);
    childText = robot::toJson(child).dump();
    store.commitGeneration({storedChild(child, 1.0)}, statsFor(st.generation + 1),
                           stateFor(st.generation + 1, {st.nextRobotId}, st.nextRobotId + 1));
  }
  const auto after = rawColumn(file, "genome");
  ASSERT_EQ(after.size(), stored.size() + 1);
  EXPECT_EQ(after.back(), (std::pair<std::string, std::string>{"text", childText}));
  EXPECT_EQ(rawInteger(file, "SELECT value FROM meta WHERE key = 'schema_version'"), 1);
  EXPECT_EQ(robot::toJson(RunStore::open(file, true).allRobots().back().robot).dump(), childText);
}

TEST(RunStore, ATextGenomeRowInACompressedDatabaseReads) {
  // Detected row by row: a genome stored as text (as a tool might rewrite it) reads as that text, and the
  // genomes compressed against it still decode.
  const auto file = test::scratchDir("store-text-row") / "run.db";
  {
    auto store = RunStore::create(file, smallExperiment());
    store.commitGeneration({makeRobot(1, 0, {}, 1.0), makeRobot(2, 0, {}, 2.0)}, statsFor(0),
                           stateFor(0, {2, 1}, 3));
    StoredRobot child =
        storedChild(makeChild(smallExperiment(), 7, 3, 1, makeRobot(1, 0, {}, 1.0).robot, nullptr), 3.0);
    store.commitGeneration({child}, statsFor(1), stateFor(1, {3, 1}, 4));
  }
  ASSERT_EQ(rawInteger(file, "SELECT genome_base FROM robots WHERE id = 3"), 1);
  const std::string text = robot::toJson(makeRobot(1, 0, {}, 1.0).robot).dump();
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.string().c_str(), &db), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE robots SET genome = ? WHERE id = 1", -1, &s, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(s, 1, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
    sqlite3_close(db);
  }
  ASSERT_EQ(rawColumn(file, "genome").front().first, "text");
  const auto store = RunStore::open(file, true);
  EXPECT_EQ(store.robot(3)->robot.provenance.parents, (std::vector<std::uint64_t>{1}));  // decodes
  EXPECT_EQ(robot::toJson(store.robot(1)->robot).dump(), text);
}

TEST(RunStore, ADatabaseOfANewerSchemaIsRefusedClearly) {
  const auto file = test::scratchDir("store-schema") / "run.db";
  RunStore::create(file, smallExperiment());
  rawExec(file, "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  const std::string e = errorOf([&] { (void)RunStore::open(file, true); });
  EXPECT_NE(e.find(file.string() + ": run database schema version 3 is not supported"), std::string::npos)
      << e;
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

TEST(RunStoreFaults, WriterOfNamesTheWriterAndDisturbsNothing) {
  const auto dir = test::scratchDir("store-fault-writer-of");
  const auto file = dir / "run.db";
  const auto lockFile = std::filesystem::path(file.string() + ".lock");
  const auto contents = [&] {
    std::ifstream in(lockFile);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_FALSE(RunStore::writerOf(file));
  EXPECT_FALSE(std::filesystem::exists(lockFile));  // asking created nothing
  {
    auto writer = RunStore::create(file, smallExperiment());
    commitGenerations(writer, 0, 1);
    const std::string before = contents();
    const auto holder = RunStore::writerOf(file);
    ASSERT_TRUE(holder);
    EXPECT_EQ(holder->rfind("PID " + std::to_string(::getpid()) + ": ", 0), 0u) << *holder;
    EXPECT_EQ(*holder + "\n", before);
    EXPECT_EQ(contents(), before);  // the live writer's lock file is untouched
    commitGenerations(writer, 2, 2);
  }
  EXPECT_FALSE(RunStore::writerOf(file));
  // A lock file left by a killed writer (unlocked) names nobody, and is left as it is.
  { std::ofstream(lockFile) << "PID 1: recolab-cli evolve -o run.db\n"; }
  EXPECT_FALSE(RunStore::writerOf(file));
  EXPECT_EQ(contents(), "PID 1: recolab-cli evolve -o run.db\n");
  // A viewer asking at the very moment a writer locks (its shared lock held for a while here) does not make
  // the writer give up.
  const int fd = ::open(lockFile.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_SH | LOCK_NB), 0);
  std::thread viewer([fd] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::flock(fd, LOCK_UN);
  });
  EXPECT_EQ(RunStore::open(file).state().generation, 2);
  viewer.join();
  ::close(fd);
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
    commitGenerations(store, 0, 2);
  }
  // Robot 3 (stored against robot 1) lost its tail, replaced by 977 NUL bytes (as a torn write can leave
  // it); one byte in the middle of robot 4's compressed genome is flipped.
  ASSERT_EQ(rawInteger(file, "SELECT genome_base FROM robots WHERE id = 3"), 1);
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.string().c_str(), &db), SQLITE_OK);
    for (const int id : {3, 4}) {
      sqlite3_stmt* s = nullptr;
      const std::string select = "SELECT genome FROM robots WHERE id = " + std::to_string(id);
      ASSERT_EQ(sqlite3_prepare_v2(db, select.c_str(), -1, &s, nullptr), SQLITE_OK);
      ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
      ASSERT_EQ(sqlite3_column_type(s, 0), SQLITE_BLOB);
      std::string genome(static_cast<const char*>(sqlite3_column_blob(s, 0)),
                         static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
      sqlite3_finalize(s);
      if (id == 3)
        genome = genome.substr(0, genome.size() / 2) + std::string(977, '\0');
      else
        genome[genome.size() / 2] = static_cast<char>(genome[genome.size() / 2] ^ 0x10);
      const std::string update = "UPDATE robots SET genome = ? WHERE id = " + std::to_string(id);
      ASSERT_EQ(sqlite3_prepare_v2(db, update.c_str(), -1, &s, nullptr), SQLITE_OK);
      sqlite3_bind_blob(s, 1, genome.data(), static_cast<int>(genome.size()), SQLITE_TRANSIENT);
      ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
      sqlite3_finalize(s);
    }
    sqlite3_close(db);
  }
  const auto store = RunStore::open(file, true);
  for (const std::string& e :
       {errorOf([&] { (void)store.robot(3); }), errorOf([&] { (void)store.population(1); })}) {
    EXPECT_NE(e.find(file.string() + ": robot 3: its stored genome is damaged"), std::string::npos) << e;
    EXPECT_EQ(e.find('\0'), std::string::npos) << "NUL bytes in the message";
  }
  const std::string flipped = errorOf([&] { (void)store.robot(4); });
  EXPECT_NE(flipped.find(file.string() + ": robot 4: its stored genome is damaged"), std::string::npos)
      << flipped;
  // Robot 5 is stored against robot 3: it names itself and the robot it depends on.
  const std::string dependent = errorOf([&] { (void)store.robot(5); });
  EXPECT_NE(dependent.find(file.string() + ": robot 5: its stored genome is damaged (robot 3"),
            std::string::npos)
      << dependent;
  EXPECT_TRUE(store.robot(1));  // the others still read
  EXPECT_TRUE(store.robot(2));
  // A resumed run is not continued from a damaged population.
  auto writer = RunStore::open(file);
  EXPECT_NE(errorOf([&] { (void)writer.population(2); }).find("robot 5"), std::string::npos);
}

}  // namespace
}  // namespace recolab::evolution
