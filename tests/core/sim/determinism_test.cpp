// SPDX-License-Identifier: GPL-3.0-or-later
// Determinism of the simulator, as Box2D's determinism test: a hash of every link's pose at every control
// step of reference robots, per engine, against hashes recorded for the current physics revision, and the
// same hashes when the robots run on several threads at once.
//
// The table below is the physics revision's fingerprint. A change to the simulator that moves any robot by
// one bit fails here: either it is a bug, or it is a change of physics, which needs a new physics revision
// (sim::kPhysicsRevision, with runs of earlier revisions resuming on their own physics) and new rows here.
// Print the new hashes with --gtest_filter='Determinism*' and read them from the failure messages.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/revisions.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/fnv_hash.hpp"

namespace recolab::sim {
namespace {

// FNV-1a over every link's pose (and, for the model test, every sensor value) after every control step.
using Hash = test::Fnv1a;

// Every link's pose (the floats themselves, bit for bit) after every control step.
class PoseHasher : public StepObserver {
 public:
  bool observe(const Simulation& sim) override {
    sim.linkPoses(links_);
    hash.add(links_.data(), links_.size() * sizeof(LinkPose));
    return true;
  }
  Hash hash;

 private:
  std::vector<LinkPose> links_;
};

std::filesystem::path data(const std::string& set) {
  return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / set;
}

// RoboGen's starfish, a snake, a robot evolved by RoboGen's evolver (its brain reads the IMU), a random
// robot that is chaotic in RoboGen itself, and the rotator rolling a brick (the solver's hardest steps).
struct Reference {
  const char* set;
  const char* name;
};
constexpr Reference kRobots[] = {{"robogen", "walkingStarfish"},
                                 {"robogen", "gait-snake-o1"},
                                 {"robogen", "evolved-s11-g20"},
                                 {"robogen", "rand-015"},
                                 {"robogen-parts", "parts-mixed"}};

// `revision`: the physics of that revision, as a run stored with it resumes (RunStore::experiment): on the
// bullet engine, revision 6 and earlier had Bullet's own contacts; on the recolab engine, revision 7 and
// earlier had coupled friction bounds; on both, revision 8 and earlier placed the parts exactly; on the
// bullet engine, revision 9 and earlier solved by sequential impulses; on the recolab engine, revision 10 and
// earlier coupled the articulated rows from their responses. The recolab engine computes revision 6 bit for
// bit in revision 7 and revision 9 in revision 10, the bullet engine revision 7 in revision 8 and revision 10
// in revision 11.
std::uint64_t trajectoryHash(const Reference& r, Engine engine, int revision = kPhysicsRevision) {
  const robot::Robot robot = robot::loadRobot(data(r.set) / r.name / "robot.json");
  const arena::Arena arena = arena::loadArena(data(r.set) / "flat-arena.json");
  SimConfig config;
  config.engine = engine;
  config.seconds = 8.0;
  // The settings of that revision, as a run stored with it is read (nothing named: every one defaulted).
  applyRevision(config, Json::object(), revision, false);
  Simulation simulation(robot, arena, config);
  PoseHasher hasher;
  runEpisode(simulation, robot.brain, EvaluateOptions{}, &hasher);
  return hasher.hash.value;
}

struct Golden {
  int revision;
  Engine engine;
  const char* name;
  std::uint64_t hash;
};
// Recorded with the Debian 12 toolchain (GCC 12, Bullet 3.24) on x86-64.
constexpr Golden kGolden[] = {
    {11, Engine::Recolab, "walkingStarfish", 0xb035c6376953d17full},
    {11, Engine::Recolab, "gait-snake-o1", 0x5f7b20b0aac7d18bull},
    {11, Engine::Recolab, "evolved-s11-g20", 0x4d6563168fd9b12eull},
    {11, Engine::Recolab, "rand-015", 0x669dac242b2d7700ull},
    {11, Engine::Recolab, "parts-mixed", 0x61fdea84c07895ffull},
    {11, Engine::Bullet, "walkingStarfish", 0x8fed0d4df5fed14bull},
    {11, Engine::Bullet, "gait-snake-o1", 0xc0c76c3e5a03c06eull},
    {11, Engine::Bullet, "evolved-s11-g20", 0x6ee402838a0a0352ull},
    {11, Engine::Bullet, "rand-015", 0x0492219a591f569full},
    {11, Engine::Bullet, "parts-mixed", 0x0959002b0e646896ull},
    {10, Engine::Recolab, "walkingStarfish", 0x5cd416fb08913a6dull},
    {10, Engine::Recolab, "gait-snake-o1", 0xcaf1c388ec64ea0eull},
    {10, Engine::Recolab, "evolved-s11-g20", 0xd1cebf4d5ccd9d96ull},
    {10, Engine::Recolab, "rand-015", 0x953a05b7f50b64b5ull},
    {10, Engine::Recolab, "parts-mixed", 0x49b4a2bda82444ebull},
    {10, Engine::Bullet, "walkingStarfish", 0x8fed0d4df5fed14bull},
    {10, Engine::Bullet, "gait-snake-o1", 0xc0c76c3e5a03c06eull},
    {10, Engine::Bullet, "evolved-s11-g20", 0x6ee402838a0a0352ull},
    {10, Engine::Bullet, "rand-015", 0x0492219a591f569full},
    {10, Engine::Bullet, "parts-mixed", 0x0959002b0e646896ull},
    {9, Engine::Recolab, "walkingStarfish", 0x5cd416fb08913a6dull},
    {9, Engine::Recolab, "gait-snake-o1", 0xcaf1c388ec64ea0eull},
    {9, Engine::Recolab, "evolved-s11-g20", 0xd1cebf4d5ccd9d96ull},
    {9, Engine::Recolab, "rand-015", 0x953a05b7f50b64b5ull},
    {9, Engine::Recolab, "parts-mixed", 0x49b4a2bda82444ebull},
    {9, Engine::Bullet, "walkingStarfish", 0x81e80335b78cb0adull},
    {9, Engine::Bullet, "gait-snake-o1", 0xab78b273b42de268ull},
    {9, Engine::Bullet, "evolved-s11-g20", 0x3e2ce1aa2339525cull},
    {9, Engine::Bullet, "rand-015", 0x2ccb14e088ff41f0ull},
    {9, Engine::Bullet, "parts-mixed", 0xb2b64d62ed38893aull},
    {8, Engine::Recolab, "walkingStarfish", 0x5a330130c56d0917ull},
    {8, Engine::Recolab, "gait-snake-o1", 0x1a8c8afcbe4ee797ull},
    {8, Engine::Recolab, "evolved-s11-g20", 0x2508b590e702fb45ull},
    {8, Engine::Recolab, "rand-015", 0xf088c2ad150b7b7eull},
    {8, Engine::Recolab, "parts-mixed", 0x49b4a2bda82444ebull},
    {8, Engine::Bullet, "walkingStarfish", 0x3b777833e28b280cull},
    {8, Engine::Bullet, "gait-snake-o1", 0x5620ef8908be73c7ull},
    {8, Engine::Bullet, "evolved-s11-g20", 0x391f8c54ecd5646cull},
    {8, Engine::Bullet, "rand-015", 0xeba2dbe2d1285b39ull},
    {8, Engine::Bullet, "parts-mixed", 0xb2b64d62ed38893aull},
    {7, Engine::Recolab, "walkingStarfish", 0x05b1ed75326e5917ull},
    {7, Engine::Recolab, "gait-snake-o1", 0xb948248a694dfe67ull},
    {7, Engine::Recolab, "evolved-s11-g20", 0xe4962cf8dbcebcceull},
    {7, Engine::Recolab, "rand-015", 0xab36b94f5bed43b2ull},
    {7, Engine::Recolab, "parts-mixed", 0x20f1f7db7ff65d21ull},
    {7, Engine::Bullet, "walkingStarfish", 0x3b777833e28b280cull},
    {7, Engine::Bullet, "gait-snake-o1", 0x5620ef8908be73c7ull},
    {7, Engine::Bullet, "evolved-s11-g20", 0x391f8c54ecd5646cull},
    {7, Engine::Bullet, "rand-015", 0xeba2dbe2d1285b39ull},
    {7, Engine::Bullet, "parts-mixed", 0xb2b64d62ed38893aull},
    {6, Engine::Recolab, "walkingStarfish", 0x05b1ed75326e5917ull},
    {6, Engine::Recolab, "gait-snake-o1", 0xb948248a694dfe67ull},
    {6, Engine::Recolab, "evolved-s11-g20", 0xe4962cf8dbcebcceull},
    {6, Engine::Recolab, "rand-015", 0xab36b94f5bed43b2ull},
    {6, Engine::Recolab, "parts-mixed", 0x20f1f7db7ff65d21ull},
    {6, Engine::Bullet, "walkingStarfish", 0x595fcb96b66b1bdcull},
    {6, Engine::Bullet, "gait-snake-o1", 0x170a12110e97975cull},
    {6, Engine::Bullet, "evolved-s11-g20", 0x3111e14a6043cdd2ull},
    {6, Engine::Bullet, "rand-015", 0x87858d2163202974ull},
    {6, Engine::Bullet, "parts-mixed", 0xd230ba7b1edf468cull},
};

TEST(Determinism, TrajectoriesMatchThePhysicsRevisionsFingerprint) {
  for (const Engine engine : {Engine::Recolab, Engine::Bullet}) {
    for (const Reference& r : kRobots) {
      SCOPED_TRACE(std::string(engineName(engine)) + " " + r.name);
      const Golden* golden = nullptr;
      for (const Golden& g : kGolden)
        if (g.revision == kPhysicsRevision && g.engine == engine && std::strcmp(g.name, r.name) == 0)
          golden = &g;
      const std::uint64_t hash = trajectoryHash(r, engine);
      char text[32];
      std::snprintf(text, sizeof text, "0x%016llxull", static_cast<unsigned long long>(hash));
      if (golden == nullptr) {
        ADD_FAILURE() << "no fingerprint for physics revision " << kPhysicsRevision << ": add {"
                      << kPhysicsRevision
                      << ", Engine::" << (engine == Engine::Recolab ? "Recolab" : "Bullet") << ", \""
                      << r.name << "\", " << text << "}";
        continue;
      }
      EXPECT_EQ(hash, golden->hash) << "trajectory hash " << text
                                    << ": the simulation changed without a new physics revision";
    }
  }
}

// Runs stored with physics revisions 6 to 10 resume on their physics: the earlier revisions' fingerprints,
// from the settings RunStore gives their experiments.
TEST(Determinism, EarlierRevisionsAreStillComputedForTheirRuns) {
  for (const Golden& g : kGolden) {
    if (g.revision == kPhysicsRevision) continue;
    const Reference* r = nullptr;
    for (const Reference& x : kRobots)
      if (std::strcmp(x.name, g.name) == 0) r = &x;
    ASSERT_NE(r, nullptr) << g.name;
    EXPECT_EQ(trajectoryHash(*r, g.engine, g.revision), g.hash)
        << "revision " << g.revision << " " << (g.engine == Engine::Recolab ? "recolab " : "bullet ")
        << g.name;
  }
}

TEST(Determinism, TrajectoriesAreTheSameOnManyThreadsAtOnce) {
  std::vector<std::pair<Reference, Engine>> cases;
  for (const Engine engine : {Engine::Recolab, Engine::Bullet})
    for (const Reference& r : kRobots) cases.emplace_back(r, engine);
  std::vector<std::uint64_t> alone(cases.size()), together(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) alone[i] = trajectoryHash(cases[i].first, cases[i].second);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cases.size(); ++i)
    threads.emplace_back([&, i] { together[i] = trajectoryHash(cases[i].first, cases[i].second); });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(alone[i], together[i]) << engineName(cases[i].second) << " " << cases[i].first.name;
}

}  // namespace
}  // namespace recolab::sim
