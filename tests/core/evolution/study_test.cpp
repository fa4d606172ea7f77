// SPDX-License-Identifier: GPL-3.0-or-later
// Study files: the cells a factor matrix expands to, the order in which base, budget, levels and seed set an
// experiment's fields, JSON round-trip, and errors that name the study file, the cell and the field.

#include "recolab/evolution/study.hpp"

#include <gtest/gtest.h>

#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

// A study file as read from `dir` (the base experiment, if a file, is resolved there).
Study parse(const std::string& text, const std::filesystem::path& dir = test::sourceDir()) {
  const Json j = parseJson(text, "study.json");
  return decodeDocument(j, "study.json", [&](const JsonCursor& c) { return studyFromJson(c, dir); });
}

using test::expectError;

constexpr const char* kTableXv = R"({
  "format": "recolab-study", "version": 1, "name": "table-xv",
  "base": {"preset": "ch4"},
  "budget": {"generations": 7, "evaluationSeconds": 3.5},
  "seeds": [3, 1],
  "factors": [
    {"name": "fitness", "pointer": "/fitness/name",
     "levels": [{"label": "astar", "value": "astar"}, {"label": "basic", "value": "goal"}]},
    {"name": "goal", "levels": [{"label": "A", "set": {"/goal": "A", "/arena": "open"}},
                                {"label": "C", "set": {"/goal": "C", "/sim/seconds": 9.0}}]}
  ],
  "published": {"source": "thesis, Table XV", "cells": {"basic-C": {"success": 0.5, "bestFitness": 10}}}
})";

TEST(Study, FactorsExpandToEveryCombinationFirstFactorSlowest) {
  const Study s = parse(kTableXv);
  EXPECT_EQ(studyCells(s), (std::vector<std::string>{"astar-A", "astar-C", "basic-A", "basic-C"}));
  const auto runs = expandStudy(s, "study.json");
  ASSERT_EQ(runs.size(), 8u);  // 4 cells x 2 seeds, seeds in the order given
  EXPECT_EQ(runs[0].id, "astar-A-s3");
  EXPECT_EQ(runs[1].id, "astar-A-s1");
  EXPECT_EQ(runs[7].id, "basic-C-s1");
  EXPECT_EQ(runs[7].levels,
            (std::vector<std::pair<std::string, std::string>>{{"fitness", "basic"}, {"goal", "C"}}));
}

TEST(Study, BaseThenBudgetThenLevelsThenSeed) {
  const auto runs = expandStudy(parse(kTableXv), "study.json");
  const Experiment ch4 = loadPreset("ch4");
  for (const auto& r : runs) {
    EXPECT_EQ(r.experiment.ea.generations, 7) << r.id;  // budget over the preset's 100
    EXPECT_EQ(r.experiment.ea.mu, ch4.ea.mu) << r.id;   // untouched fields stay the preset's
    EXPECT_EQ(r.experiment.seed, r.seed) << r.id;
    EXPECT_EQ(r.experiment.fitness.name, r.levels[0].second == "astar" ? "astar" : "goal") << r.id;
    EXPECT_EQ(r.experiment.goal, r.levels[1].second) << r.id;
    // The goal-C level's own evaluation time wins over the budget's; goal A keeps the budget's.
    EXPECT_DOUBLE_EQ(r.experiment.sim.seconds, r.levels[1].second == "C" ? 9.0 : 3.5) << r.id;
    EXPECT_EQ(r.experiment.arena.name, r.levels[1].second == "A" ? "open" : "thesis-obstacles") << r.id;
  }
}

TEST(Study, EveryBudgetFieldSetsItsExperimentField) {
  const Study s = parse(R"({"format": "recolab-study", "name": "b", "base": {"preset": "ch5"}, "seeds": [1],
    "budget": {"episodeSeconds": 2.5, "episodes": 12, "evaluationSeconds": 4.5, "generations": 3}})");
  // Kept in the table's order, whatever the file's.
  ASSERT_EQ(s.budget.values.size(), studyBudgetFields().size());
  for (std::size_t i = 0; i < s.budget.values.size(); ++i)
    EXPECT_EQ(s.budget.values[i].first, studyBudgetFields()[i].key);
  const auto runs = expandStudy(s, "study.json");
  ASSERT_EQ(runs.size(), 1u);
  const Experiment& e = runs[0].experiment;
  EXPECT_EQ(e.ea.generations, 3);
  EXPECT_DOUBLE_EQ(e.sim.seconds, 4.5);
  EXPECT_EQ(e.learning.episodes, 12);
  EXPECT_DOUBLE_EQ(e.learning.episodeSeconds, 2.5);
  // Each key's value lands at the pointer the table gives it.
  const Json written = toJson(e);
  for (const StudyBudgetField& f : studyBudgetFields())
    EXPECT_EQ(written[Json::json_pointer(std::string(f.pointer))], *s.budget.find(f.key)) << f.key;
}

TEST(Study, TheDocsBudgetTableIsWhatTheFieldTableGenerates) {
  const std::string doc = readTextFile(test::sourceDir() / "docs" / "studies.md");
  const std::string table = studyBudgetReference();
  EXPECT_NE(doc.find(table), std::string::npos)
      << "docs/studies.md does not hold the budget table studyBudgetReference() generates:\n"
      << table;
  for (const StudyBudgetField& f : studyBudgetFields())
    EXPECT_NE(table.find("`" + std::string(f.pointer) + "`"), std::string::npos) << f.key;
}

TEST(Study, JsonRoundTrip) {
  const Study s = parse(kTableXv);
  const Json j = toJson(s);
  const Study back = decodeDocument(j, "round-trip", [](const JsonCursor& c) { return studyFromJson(c); });
  EXPECT_EQ(back, s);
  EXPECT_EQ(toJson(back), j);
}

TEST(Study, WithoutFactorsIsOneCellNamedBase) {
  const Study s = parse(R"({"format": "recolab-study", "name": "one", "base": {"preset": "ch3"},
                            "budget": {"generations": 1}, "seeds": [5]})");
  EXPECT_EQ(studyCells(s), std::vector<std::string>{"base"});
  const auto runs = expandStudy(s, "study.json");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, "base-s5");
}

TEST(Study, BaseExperimentFileIsResolvedBesideTheStudy) {
  const auto dir = test::scratchDir("study-base-file");
  saveExperiment(dir / "mine.json", loadPreset("ch3"));
  const Study s = parse(R"({"format": "recolab-study", "name": "mine", "base": {"experiment": "mine.json"},
                            "seeds": [1]})",
                        dir);
  EXPECT_EQ(expandStudy(s, "study.json").front().experiment.ea.mu, loadPreset("ch3").ea.mu);
}

TEST(Study, ATypoInAFactorsFieldNamesTheCellAndTheField) {
  const Study s = parse(R"({"format": "recolab-study", "name": "t", "base": {"preset": "ch3"}, "seeds": [1],
    "factors": [{"name": "mu", "pointer": "/ea/muu", "levels": [{"label": "5", "value": 5}]}]})");
  expectError([&] { expandStudy(s, "study.json"); }, {"study.json, cell 5", "/ea/muu", "did you mean 'mu'"});
}

TEST(Study, AnImpossibleLevelIsRefusedBeforeAnyRun) {
  const Study s = parse(R"({"format": "recolab-study", "name": "t", "base": {"preset": "ch3"}, "seeds": [1],
    "factors": [{"name": "mu", "pointer": "/ea/mu", "levels": [{"label": "0", "value": 0}]}]})");
  expectError([&] { expandStudy(s, "study.json"); }, {"cell 0", "/ea/mu"});
  const Study goal =
      parse(R"({"format": "recolab-study", "name": "t", "base": {"preset": "ch4"}, "seeds": [1],
    "factors": [{"name": "goal", "pointer": "/goal", "levels": [{"label": "Z", "value": "Z"}]}]})");
  expectError([&] { expandStudy(goal, "study.json"); }, {"cell Z", "Z"});
}

TEST(Study, MalformedStudiesNameTheField) {
  const auto with = [](const std::string& body) {
    return std::string(R"({"format": "recolab-study", "name": "t", "base": {"preset": "ch3"}, )") + body +
           "}";
  };
  expectError([&] { parse(with(R"("seeds": [])")); }, {"/seeds", "at least one seed"});
  expectError([&] { parse(with(R"("seeds": [1, 1])")); }, {"/seeds/1", "listed twice"});
  expectError([&] { parse(with(R"("seeds": [-1])")); }, {"/seeds/0", "non-negative"});
  expectError(
      [&] {
        parse(with(R"("seeds": [1], "factors": [{"name": "f", "levels": [{"label": "a b", "value": 1}]}])"));
      },
      {"/factors/0/levels/0/label", "letters, digits"});
  expectError(
      [&] {
        parse(with(R"("seeds": [1], "factors": [{"name": "f", "levels": [{"label": "a", "value": 1}]}])"));
      },
      {"/factors/0/levels/0/value", "needs the factor's \"pointer\""});
  expectError(
      [&] {
        parse(with(R"("seeds": [1], "factors": [{"name": "f", "pointer": "/seed",
                 "levels": [{"label": "a", "value": 1}, {"label": "a", "value": 2}]}])"));
      },
      {"/factors/0/levels/1/label", "used twice"});
  expectError(
      [&] { parse(with(R"("seeds": [1], "factors": [{"name": "f", "pointer": "ea/mu", "levels": []}])")); },
      {"/factors/0/pointer", "not a JSON pointer"});
  expectError([&] { parse(with(R"("seeds": [1], "published": {"cells": {"nope": {"success": 1}}})")); },
              {"/published/cells/nope", "no cell is named 'nope'"});
  expectError([&] { parse(with(R"("seeds": [1], "published": {"cells": {"base": {"succes": 1}}})")); },
              {"/published/cells/base/succes", "unknown metric"});
  expectError([&] { parse(with(R"("seeds": [1], "published": {"cells": {"base": {"success": 90}}})")); },
              {"/published/cells/base/success", "fraction"});
  expectError([&] { parse(with(R"("seeds": [1], "budgett": {})")); }, {"/budgett", "unknown key"});
  // A budget value is checked against the range of the experiment field it sets, and reported where it was
  // written (not as the /sim/seconds it would become).
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"evaluationSeconds": -1})")); },
              {"/budget/evaluationSeconds", "must be in (0, 3600] s, got -1"});
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"episodeSeconds": 4000})")); },
              {"/budget/episodeSeconds", "must be in (0, 3600] s, got 4000"});
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"episodes": 0})")); },
              {"/budget/episodes", "must be in [1, 100000000], got 0"});
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"generations": -2})")); },
              {"/budget/generations", "must be at least 0, got -2"});
  // /ea/generations is an int: a larger number is refused, not wrapped (4294967297 would become 1).
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"generations": 4294967297})")); },
              {"/budget/generations", "must be at most 2147483647, got 4294967297"});
  expectError([&] { parse(with(R"("seeds": [1], "budget": {"generation": 5})")); },
              {"/budget/generation", "unknown key"});
  expectError([&] { parse(R"({"format": "recolab-experiment", "name": "t"})"); },
              {"/format", "recolab-study"});
}

TEST(Study, PlannedEvaluationsAreTheInitialPopulationAndLambdaPerGeneration) {
  Experiment e;
  e.ea.mu = 40;
  e.ea.lambda = 30;
  e.ea.generations = 100;
  EXPECT_EQ(plannedEvaluations(e), 40 + 30 * 100);
}

TEST(Study, ExperimentDifferenceIgnoresOnlyTheGenerationBudgetAndTheArenasDescription) {
  const Experiment a = loadPreset("ch4");
  Experiment b = a;
  b.ea.generations = 500;
  b.arena.extra["description"] = "the same arena, its description reworded";  // kept in extra, written as is
  EXPECT_EQ(firstExperimentDifference(a, b), "");
  b.arena.name = "renamed";
  EXPECT_EQ(firstExperimentDifference(a, b), "/arena/name");
  b.arena.name = a.arena.name;
  ASSERT_FALSE(b.arena.goals.empty());
  b.arena.goals[0].radius += 0.01;
  EXPECT_EQ(firstExperimentDifference(a, b), "/arena/goals/0/radius");
  b = a;
  b.ea.mu = 41;
  EXPECT_EQ(firstExperimentDifference(a, b), "/ea/mu");
}

}  // namespace
}  // namespace recolab::evolution
