// SPDX-License-Identifier: GPL-3.0-or-later
// The registry pattern (recolab/common/registry.hpp) and the core's three registries: names unique, every
// entry's properties agree with what the code does (a fitness that needs a goal throws without one, a
// multi-objective one cannot be a base, a reward reports its own name, an executor is what its name says),
// and the parameter table offers exactly the registered names.

#include "recolab/common/registry.hpp"

#include <gtest/gtest.h>

#include <set>

#include "recolab/evolution/executor.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/reward.hpp"

namespace recolab {
namespace {

struct Thing {
  std::string name;
  int value = 0;
};

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

template <typename Entry>
void expectUniqueNames(const Registry<Entry>& r) {
  const auto names = r.names();
  EXPECT_FALSE(names.empty());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST(Registry, KeepsItsOrderAndListsTheKnownNames) {
  Registry<Thing> r("thing", {{"b", 1}, {"a", 2}});
  EXPECT_EQ(r.names(), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(r.get("a").value, 2);
  EXPECT_FALSE(r.find("c"));
  EXPECT_EQ(r.unknown("c"), "unknown thing 'c' (known: b, a)");
  EXPECT_EQ(messageOf([&] { (void)r.get("c"); }), "unknown thing 'c' (known: b, a)");
  EXPECT_EQ(r.known("|"), "b|a");
  r.add({"c", 3});
  r.add({"b", 4});  // replaced in its place
  EXPECT_EQ(r.names(), (std::vector<std::string>{"b", "a", "c"}));
  EXPECT_EQ(r.get("b").value, 4);
  EXPECT_EQ(r.names([](const Thing& t) { return t.value > 2; }), (std::vector<std::string>{"b", "c"}));
}

TEST(Registry, ByNameSortsWhateverOrderEntriesArriveIn) {
  Registry<Thing> r("thing", {{"m", 1}}, RegistryOrder::ByName);
  r.add({"z", 2});
  r.add({"a", 3});
  EXPECT_EQ(r.names(), (std::vector<std::string>{"a", "m", "z"}));
}

TEST(Registry, RefusesANameListedTwice) {
  EXPECT_EQ(messageOf([] {
              Registry<Thing> r("thing", {{"a", 1}, {"a", 2}});
            }),
            "registry of thing: 'a' is listed twice");
}

// ---- fitness functions -----------------------------------------------------------------------------------

fitness::FitnessContext contextWithGoal(const arena::Arena& a, bool goal) {
  fitness::FitnessContext c;
  c.arena = &a;
  // No goal is a goal of radius 0 (what an experiment without one resolves to is refused earlier).
  c.goal = goal ? arena::Goal{"G", 1.0, 0.0, 0.1} : arena::Goal{"none", 0.0, 0.0, 0.0};
  c.seconds = 2.0;
  c.controlPeriod = 0.04;
  c.parts = 3;
  return c;
}

// The terms a fitness reports after a short scripted drive.
std::vector<std::string> reportedTerms(const fitness::FitnessConfig& config,
                                       const fitness::FitnessContext& c) {
  auto f = fitness::makeFitness(config, c);
  f->beginAt(0.0, 0.0, 0.0);
  for (int i = 1; i <= 10; ++i) f->observePose(0.04 * i, 0.01 * i, 0.0);
  std::vector<std::string> names;
  for (const auto& [name, value] : f->score().terms) names.push_back(name);
  return names;
}

TEST(FitnessEntries, EveryEntrysPropertiesAreWhatTheCodeDoes) {
  const auto& registry = fitness::fitnessRegistry();
  expectUniqueNames(registry);
  EXPECT_EQ(fitness::fitnessNames(), registry.names());
  const arena::Arena arena;
  std::vector<std::string> bases;
  for (const auto& e : registry.entries()) {
    SCOPED_TRACE(e.name);
    EXPECT_FALSE(e.summary.empty());
    ASSERT_NE(e.make, nullptr);
    fitness::FitnessConfig config = fitness::defaultFitnessConfig(e.name);
    EXPECT_EQ(fitness::isMultiObjective(config), e.multiObjective);
    if (e.multiObjective) continue;  // below, over every base
    bases.push_back(e.name);
    EXPECT_EQ(fitness::needsGoal(config), e.needsGoal);
    EXPECT_EQ(fitness::scoredFitnessName(config), e.name);
    EXPECT_EQ(config.trackingWeight, e.trackingWeight);
    EXPECT_NO_THROW(fitness::makeFitness(config, contextWithGoal(arena, true)));
    if (e.needsGoal) {
      EXPECT_NE(messageOf([&] {
                  fitness::makeFitness(config, contextWithGoal(arena, false));
                }).find("fitness '" + e.name + "': needs a goal"),
                std::string::npos);
    } else {
      EXPECT_NO_THROW(fitness::makeFitness(config, contextWithGoal(arena, false)));
    }
    EXPECT_EQ(reportedTerms(config, contextWithGoal(arena, true)), e.terms);
    EXPECT_EQ(fitness::termNames(e.name), e.terms);
  }
  // A multi-objective fitness scores with its base: it needs a goal when the base does, reports the base's
  // terms, takes the base's tracking weight, and cannot be a base itself.
  for (const auto& e : registry.entries()) {
    if (!e.multiObjective) continue;
    SCOPED_TRACE(e.name);
    for (const auto& baseName : bases) {
      SCOPED_TRACE("base " + baseName);
      const fitness::FitnessInfo base = registry.get(baseName);
      fitness::FitnessConfig config = fitness::defaultFitnessConfig(e.name);
      config.base = baseName;
      EXPECT_EQ(fitness::scoredFitnessName(config), baseName);
      EXPECT_EQ(fitness::needsGoal(config), base.needsGoal);
      if (base.needsGoal)
        EXPECT_THROW(fitness::makeFitness(config, contextWithGoal(arena, false)), Error);
      else
        EXPECT_NO_THROW(fitness::makeFitness(config, contextWithGoal(arena, false)));
      EXPECT_EQ(reportedTerms(config, contextWithGoal(arena, true)), base.terms);
      const Json j{{"name", e.name}, {"base", baseName}, {"objectives", Json::array({base.terms.front()})}};
      EXPECT_EQ(fitness::fitnessConfigFromJson(JsonCursor(j, "exp.json", "/fitness")).trackingWeight,
                base.trackingWeight);
    }
    fitness::FitnessConfig self = fitness::defaultFitnessConfig(e.name);
    self.base = e.name;
    EXPECT_THROW(fitness::makeFitness(self, contextWithGoal(arena, true)), Error);
    const Json j{{"name", e.name}, {"base", e.name}};
    EXPECT_EQ(messageOf([&] { fitness::fitnessConfigFromJson(JsonCursor(j, "exp.json", "/fitness")); }),
              "exp.json: /fitness/base: unknown base fitness '" + e.name +
                  "' (known: " + Registry<fitness::FitnessInfo>::join(bases) + ")");
  }
  // The experiment asks for a goal exactly when the fitness needs one.
  for (const auto& e : registry.entries()) {
    evolution::Experiment x;
    x.fitness = fitness::defaultFitnessConfig(e.name);
    x.goal.clear();
    if (fitness::needsGoal(x.fitness))
      EXPECT_NE(messageOf([&] { (void)x.resolvedGoal(); }).find("needs a goal"), std::string::npos) << e.name;
    else
      EXPECT_NO_THROW((void)x.resolvedGoal()) << e.name;
  }
  EXPECT_EQ(messageOf([] {
              fitness::FitnessConfig c;
              c.name = "happiness";
              fitness::makeFitness(c, {});
            }),
            "unknown fitness 'happiness' (known: " + registry.known() + ")");
}

TEST(FitnessEntries, TheParameterTableOffersExactlyTheRegisteredNames) {
  const auto& registry = fitness::fitnessRegistry();
  const evolution::Parameter* name = evolution::findParameter("/fitness/name");
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->choices, registry.names());
  for (const auto& e : registry.entries())
    EXPECT_NE(name->meaning.find(e.name + ": " + e.summary), std::string::npos) << e.name;
  const evolution::Parameter* base = evolution::findParameter("/fitness/base");
  ASSERT_NE(base, nullptr);
  EXPECT_EQ(base->choices, registry.names([](const fitness::FitnessInfo& e) { return !e.multiObjective; }));
}

// ---- rewards ---------------------------------------------------------------------------------------------

TEST(RewardEntries, EveryRewardIsWhatItsNameSays) {
  const auto& registry = learning::rewardRegistry();
  expectUniqueNames(registry);
  EXPECT_EQ(learning::rewardNames(), registry.names());
  learning::RewardContext context;
  context.goal = arena::Goal{"G", 1.0, 0.0, 0.1};
  context.bodyKnown = true;
  context.irSensors = {{"ir", 0.0, 0.0}};  // one sensor looking ahead
  for (const auto& e : registry.entries()) {
    SCOPED_TRACE(e.name);
    EXPECT_FALSE(e.summary.empty());
    ASSERT_TRUE(e.make);
    EXPECT_EQ(learning::makeReward(e.name, context)->name(), e.name);
  }
  EXPECT_EQ(messageOf([] { learning::makeReward("speed", {}); }),
            "unknown reward 'speed' (known: " + registry.known() + ")");
  const evolution::Parameter* reward = evolution::findParameter("/learning/reward");
  ASSERT_NE(reward, nullptr);
  EXPECT_EQ(reward->choices, registry.names());
}

// ---- executors -------------------------------------------------------------------------------------------

TEST(ExecutorEntries, AvailableExecutorsAreWhatTheirNamesSayTheOthersSayWhy) {
  const auto& registry = evolution::executorRegistry();
  expectUniqueNames(registry);
  std::vector<std::string> available;
  for (const auto& e : registry.entries()) {
    SCOPED_TRACE(e.name);
    EXPECT_FALSE(e.summary.empty());
    if (e.make) {
      available.push_back(e.name);
      EXPECT_EQ(evolution::makeExecutor(e.name, 1)->name(), e.name);
    } else {
      EXPECT_FALSE(e.unavailable.empty());
      EXPECT_EQ(messageOf([&] { evolution::makeExecutor(e.name, 1); }),
                "executor '" + e.name + "': " + e.unavailable);
    }
  }
  EXPECT_EQ(evolution::executorNames(), available);
  EXPECT_EQ(available.front(), "threads");
  EXPECT_EQ(messageOf([] { evolution::makeExecutor("carrier-pigeon", 1); }),
            "unknown executor 'carrier-pigeon' (known: " +
                Registry<evolution::ExecutorInfo>::join(available) + ")");
}

}  // namespace
}  // namespace recolab
