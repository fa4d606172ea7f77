// SPDX-License-Identifier: GPL-3.0-or-later
// Property tests of body variation: many random operator applications from many seeds always give trees
// that satisfy every constraint (checked here by an independent walker, plus the overlap test), and the
// same seed gives the same result.

#include "recolab/body/mutation.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "recolab/body/geometry.hpp"
#include "support/fixtures.hpp"
#include "support/sanitizer.hpp"

namespace recolab::body {
namespace {

// Sanitizer builds run the same properties with fewer iterations; RECOLAB_PROPERTY_SCALE overrides.
int scaled(int n) {
  if (const char* s = std::getenv("RECOLAB_PROPERTY_SCALE"); s && *s)
    return std::max(1, static_cast<int>(n * std::atof(s)));
  return test::kUnderAsan ? std::max(1, n / 20) : n;
}

struct Walk {
  int parts = 0, cores = 0, sensors = 0, motors = 0;
  std::set<std::string> ids;
  std::vector<std::string> problems;
};

// Independent of checkBody: walks the tree and records every violated rule.
void walk(const BodyNode& n, bool root, Walk& w) {
  ++w.parts;
  const bool core = n.type == PartType::Core || n.type == PartType::CoreNoImu;
  if (core) ++w.cores;
  if (n.type == PartType::LightSensor || n.type == PartType::IrSensor) ++w.sensors;
  if (n.type == PartType::ActiveHinge || n.type == PartType::Rotator || n.type == PartType::ActiveWheel ||
      n.type == PartType::ActiveWheg)
    ++w.motors;
  if (root != core) w.problems.push_back("core not at root: " + n.id);
  if (!w.ids.insert(n.id).second) w.problems.push_back("duplicate id " + n.id);
  if (n.orientation < 0 || n.orientation > 3) w.problems.push_back("orientation of " + n.id);
  const bool wheel =
      n.type == PartType::PassiveWheel || n.type == PartType::ActiveWheel || n.type == PartType::ActiveWheg;
  const int expectParams = n.type == PartType::ParametricJoint ? 2 : wheel ? 1 : 0;
  if (static_cast<int>(n.params.size()) != expectParams) w.problems.push_back("param count of " + n.id);
  for (double p : n.params)
    if (!(p >= 0.0 && p <= 1.0)) w.problems.push_back("param range of " + n.id);
  int slots = 0;
  switch (n.type) {
    case PartType::Core:
    case PartType::CoreNoImu:
      slots = 4;
      break;
    case PartType::FixedBrick:
      slots = 3;
      break;
    case PartType::LightSensor:
    case PartType::IrSensor:
    case PartType::PassiveWheel:
    case PartType::ActiveWheel:
    case PartType::ActiveWheg:
      slots = 0;
      break;
    default:
      slots = 1;
  }
  std::set<int> used;
  for (const auto& c : n.children) {
    if (c.parentSlot < 0 || c.parentSlot >= slots) w.problems.push_back("bad slot of " + c.id);
    if (!used.insert(c.parentSlot).second) w.problems.push_back("slot shared under " + n.id);
    walk(c, false, w);
  }
}

void expectValid(const Body& b, const BodyConstraints& lim, const std::string& context) {
  Walk w;
  walk(b.root, true, w);
  EXPECT_TRUE(w.problems.empty()) << context << ": " << w.problems.front();
  EXPECT_EQ(w.cores, 1) << context;
  EXPECT_LE(w.sensors, lim.maxSensors) << context;
  EXPECT_LE(w.motors, lim.maxMotors) << context;
  if (lim.maxParts > 0) {
    EXPECT_LE(w.parts, lim.maxParts) << context;
  }
  auto ov = findOverlap(assemble(b));
  EXPECT_FALSE(ov.has_value()) << context << ": " << ov.value_or("");
}

TEST(Mutation, RandomBodiesHaveTheRequestedSizeAndAreValid) {
  BodyConstraints lim;
  for (int seed = 1; seed <= scaled(200); ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    const int lo = 2 + seed % 5, hi = lo + seed % 9;
    Body b = randomBody(rng, lo, hi, lim);
    const int parts = stats(b).parts;
    EXPECT_GE(parts, lo) << seed;
    EXPECT_LE(parts, hi) << seed;
    expectValid(b, lim, "seed " + std::to_string(seed));
    EXPECT_FALSE(checkBody(b, lim).has_value());
  }
}

TEST(Mutation, LargeRandomBodiesReachTheirExactSize) {
  for (int seed = 1; seed <= scaled(20); ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    EXPECT_EQ(stats(randomBody(rng, 25, 25, {})).parts, 25) << seed;
  }
}

TEST(Mutation, RandomBodySizesCoverTheRange) {
  // Uniform over [2, 6]: every size appears in 200 draws (p(miss) < 1e-18).
  std::set<int> sizes;
  for (int seed = 1; seed <= 200; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    sizes.insert(stats(randomBody(rng, 2, 6, {})).parts);
  }
  EXPECT_EQ(sizes, (std::set<int>{2, 3, 4, 5, 6}));
}

TEST(Mutation, SameSeedSameBody) {
  for (std::uint64_t seed : {1ULL, 7ULL, 123456789ULL}) {
    Rng a(seed), b(seed);
    Body x = randomBody(a, 2, 15, {}), y = randomBody(b, 2, 15, {});
    EXPECT_EQ(x, y);
    BodyMutationConfig c;
    mutateBody(x, a, c, {});
    mutateBody(y, b, c, {});
    EXPECT_EQ(x, y);
  }
}

TEST(Mutation, EveryOperatorKeepsEveryConstraint) {
  BodyConstraints lim;
  lim.maxParts = 20;
  BodyMutationConfig all;
  all.nodeInsertion = all.subtreeRemoval = all.subtreeDuplication = all.subtreeSwap = all.nodeRemoval =
      all.parameterModification = 0.5;
  int applications = 0, changed = 0;
  const int seeds = scaled(250), steps = 60;
  for (int seed = 1; seed <= seeds; ++seed) {
    Rng rng(deriveSeed(static_cast<std::uint64_t>(seed), 0, Purpose::Variation));
    Body b = randomBody(rng, 2, 12, lim);
    Body other = randomBody(rng, 2, 12, lim);
    for (int step = 0; step < steps; ++step) {
      const std::string ctx = "seed " + std::to_string(seed) + " step " + std::to_string(step);
      const int which = static_cast<int>(rng.below(8));
      bool ok = false;
      switch (which) {
        case 0:
          ok = insertNode(b, rng, lim, {}, 20);
          break;
        case 1:
          ok = removeSubtree(b, rng, lim, 20);
          break;
        case 2:
          ok = duplicateSubtree(b, rng, lim, 20);
          break;
        case 3:
          ok = swapSubtrees(b, rng, lim, 20);
          break;
        case 4:
          ok = removeNode(b, rng, lim, 20);
          break;
        case 5:
          ok = modifyParameters(b, rng, 0.1, lim, 20);
          break;
        case 6:
          ok = !mutateBody(b, rng, all, lim).empty();
          break;
        default: {
          Body c = crossoverBodies(b, other, rng, lim, 20);
          ok = !(c == b);
          other = std::move(b);
          b = std::move(c);
        }
      }
      applications += which == 6 ? 6 : 1;
      changed += ok ? 1 : 0;
      expectValid(b, lim, ctx);
      if (::testing::Test::HasFailure()) return;
    }
  }
  // The operators really do something most of the time (not just clone).
  EXPECT_GT(changed, seeds * steps / 2);
  EXPECT_GE(applications, seeds * steps);
}

TEST(Mutation, TightLimitsAreRespected) {
  BodyConstraints lim;
  lim.maxSensors = 1;
  lim.maxMotors = 2;
  lim.maxParts = 6;
  PartWeights w;
  for (double& x : w.weights) x = 1.0;
  w.weights[0] = 0.0;
  for (int seed = 1; seed <= scaled(100); ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    Body b = randomBody(rng, 6, 6, lim, w);
    for (int i = 0; i < 20; ++i) {
      insertNode(b, rng, lim, w, 10);
      duplicateSubtree(b, rng, lim, 10);
      expectValid(b, lim, "seed " + std::to_string(seed));
    }
  }
}

TEST(Mutation, OperatorsDoWhatTheySay) {
  // Core -> brick (slot 0) -> hinge -> light sensor.
  Body b;
  BodyNode brick{"B", PartType::FixedBrick, 0, 0, {}, {}};
  BodyNode hinge{"H", PartType::ActiveHinge, 0, 0, {}, {}};
  hinge.children.push_back({"L", PartType::LightSensor, 0, 0, {}, {}});
  brick.children.push_back(hinge);
  b.root.children.push_back(brick);
  BodyConstraints lim;

  Body removed = b;
  Rng rng(3);
  ASSERT_TRUE(removeSubtree(removed, rng, lim, 10));
  EXPECT_LT(stats(removed).parts, 4);

  // Removing the hinge alone moves the sensor up into the brick's slot 0.
  Body nodeRemoved = b;
  for (std::uint64_t seed = 1; seed < 100; ++seed) {
    Body t = b;
    Rng r(seed);
    ASSERT_TRUE(removeNode(t, r, lim, 1));
    if (stats(t).parts == 3 && t.root.children[0].children.size() == 1 &&
        t.root.children[0].children[0].id == "L") {
      nodeRemoved = t;
      break;
    }
  }
  ASSERT_EQ(stats(nodeRemoved).parts, 3);
  EXPECT_EQ(nodeRemoved.root.children[0].children[0].parentSlot, 0);

  Body dup = b;
  ASSERT_TRUE(duplicateSubtree(dup, rng, lim, 50));
  EXPECT_GT(stats(dup).parts, 4);
  EXPECT_FALSE(checkBody(dup, lim).has_value());

  Body ins = b;
  ASSERT_TRUE(insertNode(ins, rng, lim, {}, 50));
  EXPECT_EQ(stats(ins).parts, 5);

  // Nothing to remove from a lone core: the operator reports no change and leaves it alone.
  Body core;
  EXPECT_FALSE(removeSubtree(core, rng, lim, 10));
  EXPECT_FALSE(removeNode(core, rng, lim, 10));
  EXPECT_EQ(core, Body{});
}

TEST(Mutation, ImpossibleInsertionClonesTheParent) {
  BodyConstraints lim;
  lim.maxParts = 3;
  Rng rng(5);
  Body b = randomBody(rng, 3, 3, lim);
  const Body before = b;
  EXPECT_FALSE(insertNode(b, rng, lim, {}, 30));
  EXPECT_FALSE(duplicateSubtree(b, rng, lim, 30));
  EXPECT_EQ(b, before);
}

TEST(Mutation, CrossoverTakesASubtreeFromTheSecondParent) {
  Rng rng(11);
  Body a = randomBody(rng, 6, 6, {});
  Body b = randomBody(rng, 6, 6, {});
  Body c = crossoverBodies(a, b, rng, {}, 50);
  EXPECT_FALSE(checkBody(c, {}).has_value());
  // Ids stay unique even though both parents use P1, P2, ...
  Walk w;
  walk(c.root, true, w);
  EXPECT_TRUE(w.problems.empty());
  EXPECT_FALSE(c == a);
}

TEST(Mutation, ConfigJsonRoundTrip) {
  BodyMutationConfig c;
  c.nodeInsertion = 0.5;
  c.subtreeDuplication = 0.3;
  c.maxAttempts = 7;
  EXPECT_EQ(bodyMutationConfigFromJson(JsonCursor(toJson(c), "t")), c);
  Json bad = toJson(c);
  bad["subtreeSwap"] = 1.5;
  try {
    bodyMutationConfigFromJson(JsonCursor(bad, "cfg.json"));
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/subtreeSwap");
    EXPECT_NE(std::string(e.what()).find("must be in [0, 1]"), std::string::npos);
  }
  EXPECT_STREQ(operatorName(BodyOperator::SubtreeDuplication), "subtree_duplication");
}

}  // namespace
}  // namespace recolab::body
