// SPDX-License-Identifier: GPL-3.0-or-later
// Mutation fuzzing of every loader: seeded, deterministic mutations of shipped robot, arena and experiment
// files, simulation settings, a recorded run database and one of this build (compressed genomes). Each case
// must load or throw recolab::Error with a message; anything else (another exception, a crash, a hang)
// fails the suite.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/experiment.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"
#include "support/experiments.hpp"
#include "support/fixtures.hpp"

namespace recolab {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A new file each time: rewriting one in place (O_TRUNC) makes ext4 flush it to disk on close
// (auto_da_alloc), 10 times slower than the loaders themselves.
void writeBytes(const fs::path& file, const std::string& bytes) {
  std::error_code ec;
  fs::remove(file, ec);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Tokens that have broken parsers and decoders before: huge and tiny numbers, integers past 2^32 and
// 2^64, wrong types, deep nesting, typos of keys.
const char* const kTokens[] = {"1e309",       "-1e309", "1e-300",  "4294967297", "18446744073709551616",
                               "-1",          "0",      "null",    "true",       "\"\"",
                               "[]",          "{}",     "[[[[[[[", "\"muu\"",    "\"body\"",
                               "\"\\u0000\"", "NaN",    "1.5",     "-0",         "{\"a\":"};

Json randomValue(Rng& rng) {
  switch (rng.intIn(0, 7)) {
    case 0:
      return nullptr;
    case 1:
      return rng.uniform() < 0.5;
    case 2:
      return rng.intIn(-5, 5);
    case 3:
      return std::pow(10.0, rng.uniform(-320.0, 308.0)) * (rng.uniform() < 0.5 ? -1 : 1);
    case 4:
      return std::string("x");
    case 5:
      return Json::array();
    case 6:
      return Json::object();
    default:
      return 4294967297LL;
  }
}

// Picks a random node of `j` (depth first, uniformly over the visited nodes) and returns it.
Json* randomNode(Json& j, Rng& rng) {
  Json* node = &j;
  while ((node->is_object() || node->is_array()) && !node->empty() && rng.uniform() < 0.75) {
    auto it = node->begin();
    std::advance(it, rng.intIn(0, static_cast<int>(node->size()) - 1));
    node = &*it;
  }
  return node;
}

// Tree-level mutation: replace a value, drop or add a key (a near-typo of an existing one), or duplicate a
// subtree somewhere else.
std::string mutateTree(const Json& original, Rng& rng) {
  Json j = original;
  const int edits = rng.intIn(1, 3);
  for (int e = 0; e < edits; ++e) {
    Json* n = randomNode(j, rng);
    const int what = rng.intIn(0, 3);
    if (what == 0 || !n->is_object() || n->empty()) {
      *n = randomValue(rng);
    } else {
      auto it = n->begin();
      std::advance(it, rng.intIn(0, static_cast<int>(n->size()) - 1));
      const std::string key = it.key();
      if (what == 1) {
        n->erase(key);
      } else if (what == 2) {
        (*n)[key + "x"] = randomValue(rng);  // a typo of a known key
      } else {
        (*n)[key] = *randomNode(j, rng);
      }
    }
  }
  return j.dump(rng.uniform() < 0.5 ? -1 : 2);
}

// Byte-level mutation: flips, insertions of tricky tokens, deletions, truncation.
std::string mutateBytes(std::string s, Rng& rng) {
  const int edits = rng.intIn(1, 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const auto pos = static_cast<std::size_t>(rng.intIn(0, static_cast<int>(s.size()) - 1));
    switch (rng.intIn(0, 4)) {
      case 0:
        s[pos] = static_cast<char>(rng.intIn(0, 255));
        break;
      case 1:
        s.insert(pos, kTokens[rng.intIn(0, static_cast<int>(std::size(kTokens)) - 1)]);
        break;
      case 2:
        s.erase(pos, static_cast<std::size_t>(rng.intIn(1, 16)));
        break;
      case 3:
        s.resize(pos);
        break;
      default: {
        // Replace the number starting at or after pos with a token.
        auto b = s.find_first_of("-0123456789", pos);
        if (b == std::string::npos) break;
        auto end = s.find_first_not_of("-+.eE0123456789", b);
        s.replace(b, (end == std::string::npos ? s.size() : end) - b, kTokens[rng.intIn(0, 9)]);
      }
    }
  }
  return s;
}

struct Tally {
  int loaded = 0, refused = 0;
};

// Runs `cases` mutations of `seedFile` through `load` (which reads the file written at `scratch`).
Tally fuzz(const fs::path& seedFile, const std::string& name, int cases, std::uint64_t seed,
           const std::function<void(const fs::path&)>& load) {
  const std::string original = readBytes(seedFile);
  const Json tree = Json::parse(original);
  const fs::path dir = test::scratchDir("fuzz-" + name);
  const fs::path file = dir / seedFile.filename();
  Rng rng(seed);
  Tally t;
  for (int i = 0; i < cases; ++i) {
    const std::string input = i % 2 == 0 ? mutateTree(tree, rng) : mutateBytes(original, rng);
    writeBytes(file, input);
    try {
      load(file);
      ++t.loaded;
    } catch (const Error& e) {
      EXPECT_FALSE(std::string(e.what()).empty()) << "case " << i << ": empty message";
      ++t.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " case " << i << ": " << typeid(e).name() << ": " << e.what() << "\ninput:\n"
                    << input.substr(0, 2000);
    }
  }
  // Both outcomes must occur, or the mutations do not exercise the loader.
  EXPECT_GT(t.loaded, 0) << name;
  EXPECT_GT(t.refused, 0) << name;
  std::cout << name << " (" << seedFile.filename().string() << "): " << cases << " cases, " << t.loaded
            << " loaded, " << t.refused << " refused\n";
  return t;
}

constexpr int kCases = 2000;

TEST(Fuzz, RobotFiles) {
  for (const char* f : {"examples/spider.json", "examples/spider.robogen.json"}) {
    fuzz(test::sourceDir() / f, "robot", kCases, 17, [](const fs::path& p) {
      const robot::Robot r = robot::loadRobot(p);
      (void)robot::checkRobot(r, {});
    });
  }
}

TEST(Fuzz, ArenaFiles) {
  fuzz(test::sourceDir() / "arenas/thesis-obstacles.json", "arena", kCases, 18,
       [](const fs::path& p) { (void)arena::loadArena(p); });
}

TEST(Fuzz, ExperimentFiles) {
  fuzz(test::sourceDir() / "presets/ch4.json", "experiment", kCases, 19, [](const fs::path& p) {
    evolution::Experiment e = evolution::loadExperiment(p);
    evolution::validateExperiment(e);
  });
}

TEST(Fuzz, SimulationSettings) {
  const fs::path dir = test::scratchDir("fuzz-sim-seed");
  writeJsonFile(dir / "sim.json", sim::toJson(sim::SimConfig{}));
  fuzz(dir / "sim.json", "sim", kCases, 20, [](const fs::path& p) {
    const Json j = readJsonFile(p);
    (void)decodeDocument(j, p.string(), [](const JsonCursor& c) { return sim::simConfigFromJson(c); });
  });
}

// Overwrites 1-8 random bytes of `original` (or cuts it short) `cases` times; every case must open
// read-only and read everything, or be refused with a message.
void fuzzRunDatabase(const std::string& original, const fs::path& dir, int cases, std::uint64_t seed,
                     const char* what) {
  const fs::path file = dir / "run.db";
  Rng rng(seed);
  Tally t;
  writeBytes(file, original);
  bool intact = true;  // the file on disk equals `original`
  for (int i = 0; i < cases; ++i) {
    std::string bytes = original;
    std::vector<std::size_t> changed;
    bool truncated = false;
    const int edits = rng.intIn(1, 8);
    for (int e = 0; e < edits; ++e) {
      const auto pos = static_cast<std::size_t>(rng.intIn(0, static_cast<int>(bytes.size()) - 1));
      if (rng.uniform() < 0.05) {
        bytes.resize(pos);
        truncated = true;
        break;
      }
      bytes[pos] = static_cast<char>(rng.intIn(0, 255));
      changed.push_back(pos);
    }
    // Patch the file in place (a few pages written, not the whole file); a truncation rewrites it.
    if (truncated || !intact) {
      writeBytes(file, bytes);
    } else {
      std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
      for (std::size_t pos : changed) {
        f.seekp(static_cast<std::streamoff>(pos));
        f.put(bytes[pos]);
      }
    }
    intact = false;
    try {
      const evolution::RunStore store = evolution::RunStore::open(file, /*readOnly=*/true);
      (void)store.experiment();
      const evolution::RunState st = store.state();
      (void)store.stats();
      (void)store.allRobots();
      (void)store.bestIds();
      if (st.generation >= 0) (void)store.population(st.generation);
      ++t.loaded;
    } catch (const Error& e) {
      EXPECT_FALSE(std::string(e.what()).empty()) << "case " << i;
      ++t.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << " case " << i << ": " << typeid(e).name() << ": " << e.what();
    }
    if (!truncated) {
      std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
      for (std::size_t pos : changed) {
        f.seekp(static_cast<std::streamoff>(pos));
        f.put(original[pos]);
      }
      intact = true;
    }
  }
  EXPECT_GT(t.loaded, 0);
  EXPECT_GT(t.refused, 0);
  std::cout << what << ": " << cases << " cases, " << t.loaded << " read, " << t.refused << " refused\n";
}

TEST(Fuzz, RunDatabases) {
  // Overwritten bytes anywhere in a recorded database (header, schema, b-tree pages, genome text), and
  // truncations: every case opens read-only and reads everything, or is refused with a message.
  const std::string original = readBytes(test::sourceDir() / "tests/data/runs/revision4-robot-partial.db");
  fuzzRunDatabase(original, test::scratchDir("fuzz-rundb"), 2000, 21, "run database");
}

TEST(Fuzz, CompressedRunDatabases) {
  // The same for a database of this build, whose genomes are compressed against their parents': a damaged
  // stream, dictionary reference or depth is refused, never read as another genome.
  const fs::path dir = test::scratchDir("fuzz-rundb-compressed");
  evolution::Experiment e;
  e.ea.mu = 4;
  e.ea.lambda = 4;
  test::useOpenArena(e);
  e.fitness.name = "distance";
  {
    auto store = evolution::RunStore::create(dir / "seed.db", e, true);
    std::vector<evolution::StoredRobot> population;
    Rng rng(5);
    for (std::uint64_t id = 1; id <= 4; ++id) {
      evolution::StoredRobot s;
      s.robot = robot::randomRobot(rng, evolution::randomRobotConfig(e));
      s.robot.provenance = robot::Provenance{id, {}, 0, {}, "random"};
      population.push_back(s);
    }
    std::uint64_t next = 5;
    for (int g = 0; g <= 5; ++g) {
      if (g > 0) {
        std::vector<evolution::StoredRobot> born;
        for (const auto& parent : population) {
          evolution::StoredRobot s;
          s.robot = evolution::makeChild(e, 5, next++, g, parent.robot, nullptr);
          born.push_back(s);
        }
        population = born;
      }
      evolution::RunState st;
      st.generation = g;
      for (auto& s : population) {
        s.result.robotId = s.robot.provenance.id;
        st.population.push_back(s.robot.provenance.id);
      }
      st.rngState = Rng(1).stateString();
      st.nextRobotId = next;
      evolution::GenerationStats gs;
      gs.generation = g;
      store.commitGeneration(population, gs, st);
    }
  }
  fuzzRunDatabase(readBytes(dir / "seed.db"), dir, 1000, 22, "compressed run database");
}

}  // namespace
}  // namespace recolab
