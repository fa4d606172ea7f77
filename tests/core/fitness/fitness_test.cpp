// SPDX-License-Identifier: GPL-3.0-or-later
// The registry, FitnessConfig JSON (round trip and field errors), the distance and basic goal fitness on
// scripted trajectories, and the NSGA-II wrapper.

#include "recolab/fitness/fitness.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "recolab/fitness/astar_fitness.hpp"
#include "support/fixtures.hpp"

namespace recolab::fitness {
namespace {

FitnessConfig parse(const char* text) {
  const Json j = parseJson(text, "exp.json");
  return fitnessConfigFromJson(JsonCursor(j, "exp.json", "/fitness"));
}

// The FieldError of a config, as "path: reason".
std::string errorOf(const char* text) {
  try {
    parse(text);
  } catch (const FieldError& e) {
    return e.path() + ": " + e.reason();
  }
  return "no error";
}

FitnessContext goalContext(const arena::Arena& a, double gx, double gy) {
  FitnessContext c;
  c.arena = &a;
  c.goal = arena::Goal{"G", gx, gy, 0.1};
  c.seconds = 10.0;
  c.controlPeriod = 0.04;
  c.parts = 3;
  return c;
}

TEST(FitnessRegistry, KnowsAllFunctions) {
  const auto names = fitnessNames();
  for (const char* n : {"distance", "goal", "astar", "astar-replan", "nsga2"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_EQ(termNames("astar"), (std::vector<std::string>{"f_a", "f_g", "f_gt", "f_d", "f_t"}));
  EXPECT_EQ(termNames("distance"), (std::vector<std::string>{"distance"}));
  EXPECT_TRUE(termNames("nope").empty());
  FitnessConfig c;
  c.name = "nope";
  EXPECT_THROW(makeFitness(c, FitnessContext{}), Error);
  EXPECT_TRUE(isMultiObjective(defaultFitnessConfig("nsga2")));
  EXPECT_FALSE(isMultiObjective(defaultFitnessConfig("astar")));
}

TEST(FitnessConfigJson, RoundTrip) {
  FitnessConfig c;
  c.name = "nsga2";
  c.trials = 3;
  c.cellSize = 0.04;
  c.maxParts = 12;
  c.stationarySpeed = 0.02;
  c.trackingWeight = 1.5;
  c.replanInterval = 2.5;
  c.finalDistance = kFinalDistanceRoute;
  c.objectives = {"f_t", "f_g"};
  c.base = "astar-replan";
  const Json j = toJson(c);
  EXPECT_EQ(fitnessConfigFromJson(JsonCursor(j, "again")), c);
  EXPECT_EQ(fitnessConfigFromJson(JsonCursor(toJson(FitnessConfig{}), "again")), FitnessConfig{});
}

TEST(FitnessConfigJson, DefaultsPerFunction) {
  EXPECT_EQ(parse("{}"), FitnessConfig{});
  EXPECT_DOUBLE_EQ(parse(R"({"name": "astar"})").trackingWeight, 1.0);
  EXPECT_DOUBLE_EQ(parse(R"({"name": "astar-replan"})").trackingWeight, kReplanTrackingWeight);
  EXPECT_DOUBLE_EQ(parse(R"({"name": "astar-replan", "trackingWeight": 1.5})").trackingWeight, 1.5);
  EXPECT_DOUBLE_EQ(parse(R"({"name": "nsga2", "base": "astar-replan"})").trackingWeight,
                   kReplanTrackingWeight);
  EXPECT_EQ(defaultFitnessConfig("astar-replan").name, "astar-replan");
  // The thesis's straight-line d_f unless a file asks for the route.
  EXPECT_EQ(parse(R"({"name": "astar-replan"})").finalDistance, kFinalDistanceStraight);
  EXPECT_EQ(parse(R"({"name": "astar-replan", "finalDistance": "closest"})").finalDistance,
            kFinalDistanceClosest);
}

TEST(FitnessConfigJson, FieldErrorsNameTheField) {
  EXPECT_EQ(errorOf(R"({"name": "fastest"})").substr(0, 15), "/fitness/name: ");
  EXPECT_NE(errorOf(R"({"name": "fastest"})").find("astar-replan"), std::string::npos);  // lists known names
  EXPECT_EQ(errorOf(R"({"trials": 0})").substr(0, 16), "/fitness/trials:");
  EXPECT_EQ(errorOf(R"({"cellSize": 0})").substr(0, 18), "/fitness/cellSize:");
  EXPECT_EQ(errorOf(R"({"cellSize": "big"})").substr(0, 18), "/fitness/cellSize:");
  EXPECT_EQ(errorOf(R"({"maxParts": 0})").substr(0, 18), "/fitness/maxParts:");
  EXPECT_EQ(errorOf(R"({"trackingWeight": -1})").substr(0, 24), "/fitness/trackingWeight:");
  EXPECT_EQ(errorOf(R"({"replanInterval": 0})").substr(0, 24), "/fitness/replanInterval:");
  EXPECT_EQ(errorOf(R"({"stationarySpeed": -0.1})").substr(0, 25), "/fitness/stationarySpeed:");
  // The reasons state the range (fitness::ranges, which the parameter table states too) and its unit.
  EXPECT_EQ(errorOf(R"({"cellSize": -0.05})"), "/fitness/cellSize: must be greater than 0 m, got -0.05");
  EXPECT_EQ(errorOf(R"({"replanInterval": 0})"), "/fitness/replanInterval: must be greater than 0 s, got 0");
  EXPECT_EQ(errorOf(R"({"stationarySpeed": 2000})"),
            "/fitness/stationarySpeed: must be in [0, 1000] m/s, got 2000");
  EXPECT_EQ(errorOf(R"({"trials": 0})"), "/fitness/trials: must be in [1, 1000000], got 0");
  EXPECT_EQ(errorOf(R"({"finalDistance": "euclidean"})").substr(0, 23), "/fitness/finalDistance:");
  EXPECT_NE(errorOf(R"({"finalDistance": "euclidean"})").find(R"((known: "straight", "route" or "closest"))"),
            std::string::npos);
  // Every word reads back as itself and names its own way of measuring.
  for (const auto& w : kFinalDistanceWords) {
    const std::string file = R"({"name": "astar", "finalDistance": ")" + std::string(w.word) + "\"}";
    EXPECT_EQ(parse(file.c_str()).finalDistance, w.word);
    EXPECT_EQ(fromWord(kFinalDistanceWords, w.word), w.value);
  }
  EXPECT_EQ(currentWords(kFinalDistanceWords), (std::vector<std::string>{"straight", "route", "closest"}));
  {
    // A typo is an unknown key, reported (with the nearest known key) when a file is read as a document.
    const Json j = parseJson(R"({"trails": 2})", "exp.json");
    try {
      (void)decodeDocument(j, "exp.json", [](const JsonCursor& c) { return fitnessConfigFromJson(c); });
      ADD_FAILURE() << "no error for a typo";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.path(), "/trails");
      EXPECT_EQ(e.reason(), "unknown key 'trails' (did you mean 'trials'?)");
    }
  }
  EXPECT_EQ(errorOf(R"({"base": "nsga2"})").substr(0, 14), "/fitness/base:");
  EXPECT_EQ(errorOf(R"({"name": "nsga2", "objectives": ["f_a", "speed"]})").substr(0, 23),
            "/fitness/objectives/1: ");
  EXPECT_NE(errorOf(R"({"name": "nsga2", "objectives": ["f_a", "speed"]})").find("unknown objective 'speed'"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"name": "nsga2", "objectives": ["f_a", "f_a"]})").find("twice"), std::string::npos);
  EXPECT_EQ(errorOf(R"({"name": "nsga2", "objectives": []})").substr(0, 20), "/fitness/objectives:");
  EXPECT_EQ(errorOf(R"({"name": "nsga2", "base": "distance", "objectives": ["distance"]})"), "no error");
  EXPECT_EQ(errorOf(R"([1, 2])").substr(0, 9), "/fitness:");
}

TEST(DistanceFitness, FinalDistanceFromTheStart) {
  auto f = makeFitness(defaultFitnessConfig("distance"), FitnessContext{});
  EXPECT_FALSE(f->precheck().has_value());
  f->beginAt(0.0, 0.3, 0.4);
  EXPECT_TRUE(f->observePose(0.04, 5.0, 5.0));  // far away on the way ...
  EXPECT_TRUE(f->observePose(0.08, 3.3, 4.4));  // ... but only the end counts: a 3-4-5 triangle
  const Score s = f->score();
  EXPECT_NEAR(s.fitness, 5.0, test::kTight);
  EXPECT_NEAR(s.term("distance"), 5.0, test::kTight);
  EXPECT_FALSE(s.reachedGoal);
  // Returning to the start scores 0.
  f->beginAt(0.0, 1.0, 1.0);
  f->observePose(1.0, 2.0, 2.0);
  f->observePose(2.0, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(f->score().fitness, 0.0);
}

TEST(GoalFitness, ByHand) {
  const arena::Arena a;
  auto f = makeFitness(defaultFitnessConfig("goal"), goalContext(a, 1.0, 0.0));
  // Halfway: 10·(1 − 0.5/1) = 5.
  f->beginAt(0.0, 0.0, 0.0);
  EXPECT_TRUE(f->observePose(1.0, 0.5, 0.0));
  EXPECT_NEAR(f->score().fitness, 5.0, test::kTight);
  // Moving away: 10·(1 − 2/1) < 0 → clamped to 0.
  f->beginAt(0.0, 0.0, 0.0);
  f->observePose(1.0, -1.0, 0.0);
  EXPECT_DOUBLE_EQ(f->score().fitness, 0.0);
  // Within the 0.1 m radius at t = 2: 10 (clamped, though 10·(1 − 0.05) = 9.5), reached, and it stops.
  f->beginAt(0.0, 0.0, 0.0);
  EXPECT_TRUE(f->observePose(1.0, 0.5, 0.0));
  EXPECT_FALSE(f->observePose(2.0, 0.95, 0.0));
  Score s = f->score();
  EXPECT_DOUBLE_EQ(s.fitness, 10.0);
  EXPECT_TRUE(s.reachedGoal);
  EXPECT_DOUBLE_EQ(s.reachTime, 2.0);
  EXPECT_FALSE(f->observePose(3.0, -1.0, 0.0));
  EXPECT_EQ(f->score(), s);
  // Needs a goal.
  FitnessContext none = goalContext(a, 1.0, 0.0);
  none.goal.radius = 0.0;
  EXPECT_THROW(makeFitness(defaultFitnessConfig("goal"), none), Error);
}

TEST(GoalFitness, WithoutStoppingScoresTheEndAndRemembersTheArrival) {
  const arena::Arena a;
  FitnessConfig c = defaultFitnessConfig("goal");
  c.stopAtGoal = false;
  auto f = makeFitness(c, goalContext(a, 1.0, 0.0));
  // Through the goal at t = 2 (0.05 m from it), on, and back to 0.5 m from it at t = 4:
  // 10·(1 − 0.5/1) = 5, reached at 2 s.
  f->beginAt(0.0, 0.0, 0.0);
  EXPECT_TRUE(f->observePose(1.0, 0.5, 0.0));
  EXPECT_TRUE(f->observePose(2.0, 0.95, 0.0));  // goes on
  EXPECT_TRUE(f->observePose(3.0, 1.5, 0.0));
  EXPECT_TRUE(f->observePose(4.0, 0.5, 0.0));
  Score s = f->score();
  EXPECT_NEAR(s.fitness, 5.0, test::kTight);
  EXPECT_TRUE(s.reachedGoal);
  EXPECT_DOUBLE_EQ(s.reachTime, 2.0);
  // Ending 0.002 m from the goal: 10·(1 − 0.002) = 9.98, Table XV's best.
  f->beginAt(0.0, 0.0, 0.0);
  EXPECT_TRUE(f->observePose(1.0, 0.998, 0.0));
  EXPECT_NEAR(f->score().fitness, 9.98, test::kTight);
  EXPECT_TRUE(f->score().reachedGoal);
  // The setting round-trips; files without it stop at the goal.
  const Json j = toJson(c);
  EXPECT_EQ(j["stopAtGoal"], false);
  EXPECT_FALSE(fitnessConfigFromJson(JsonCursor(j, "f.json")).stopAtGoal);
  EXPECT_TRUE(fitnessConfigFromJson(JsonCursor(Json{{"name", "goal"}}, "f.json")).stopAtGoal);
}

TEST(Nsga2Fitness, ScoresLikeItsBaseAndExtractsObjectives) {
  const arena::Arena a;
  const FitnessContext ctx = goalContext(a, 1.025, 0.025);
  FitnessConfig multi = defaultFitnessConfig("nsga2");
  multi.objectives = {"f_t", "f_a"};
  auto f = makeFitness(multi, ctx);
  auto g = makeFitness(defaultFitnessConfig("astar"), ctx);
  f->beginAt(0.0, 0.025, 0.025);
  g->beginAt(0.0, 0.025, 0.025);
  for (int k = 1; k <= 100; ++k) {
    const double y = 0.025 + 0.002 * k;
    f->observePose(k * 0.04, 0.025, y);
    g->observePose(k * 0.04, 0.025, y);
  }
  const Score s = f->score();
  EXPECT_EQ(s, g->score());
  EXPECT_EQ(objectiveValues(multi, s), (std::vector<double>{s.term("f_t"), s.term("f_a")}));
  // A term the score lacks counts as 0.
  multi.objectives = {"f_t", "missing"};
  EXPECT_EQ(objectiveValues(multi, s), (std::vector<double>{s.term("f_t"), 0.0}));
  // The A* precheck passes through the wrapper.
  FitnessContext big = ctx;
  big.parts = 20;
  auto h = makeFitness(defaultFitnessConfig("nsga2"), big);
  EXPECT_TRUE(h->precheck().has_value());
  EXPECT_FALSE(h->precheckReason().empty());
  // astar-replan via the registry ignores the part limit.
  EXPECT_FALSE(makeFitness(defaultFitnessConfig("astar-replan"), big)->precheck().has_value());
}

}  // namespace
}  // namespace recolab::fitness
