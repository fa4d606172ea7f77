// SPDX-License-Identifier: GPL-3.0-or-later
// The parameter table: it covers every field of the experiment file, its ranges are the ones the loaders
// and validation enforce (the boundary accepted, just beyond it refused at that field), every problem is
// listed at once, the applicability rules follow the settings they depend on, the cost of a run is
// μ + λ·generations robots of their simulated seconds, and docs/parameters.md is what the table generates.

#include "recolab/evolution/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "recolab/evolution/experiment.hpp"
#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

void leaves(const Json& j, const std::string& pointer, std::vector<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) leaves(*it, pointer + "/" + it.key(), out);
    return;
  }
  out.push_back(pointer);
}

bool hasProblemAt(const std::vector<FieldError>& problems, const std::string& pointer) {
  for (const FieldError& f : problems)
    if (f.path() == pointer) return true;
  return false;
}

std::string describe(const std::vector<FieldError>& problems) {
  std::string s;
  for (const FieldError& f : problems) s += std::string(f.what()) + "\n";
  return s;
}

// The default preset's JSON with learning on (so that its settings are checked too).
Json baseJson() {
  Json j = toJson(loadPreset("default"));
  j["learning"]["enabled"] = true;
  return j;
}

TEST(ParameterTable, CoversEveryFieldOfTheExperimentFile) {
  std::set<std::string> table;
  for (const Parameter& p : experimentParameters()) {
    EXPECT_TRUE(table.insert(p.pointer).second) << p.pointer << " is listed twice";
    EXPECT_FALSE(p.label.empty()) << p.pointer;
    EXPECT_FALSE(p.meaning.empty()) << p.pointer;
    EXPECT_FALSE(p.defaultValue().is_null()) << p.pointer << " has no default in a default Experiment";
  }
  // Every field a default experiment and each shipped preset writes is described (or lies inside an
  // Object entry, the arena).
  std::vector<Json> documents{toJson(Experiment{})};
  for (const std::string& name : presetNames()) documents.push_back(toJson(loadPreset(name)));
  for (const Json& doc : documents) {
    std::vector<std::string> fields;
    leaves(doc, "", fields);
    for (const std::string& f : fields) {
      if (f == "/format" || f == "/version") continue;
      bool covered = table.count(f) > 0;
      for (const Parameter& p : experimentParameters())
        if (p.kind == ParameterKind::Object && f.rfind(p.pointer + "/", 0) == 0) covered = true;
      EXPECT_TRUE(covered) << f << " is not in the parameter table";
    }
  }
}

TEST(ParameterTable, GroupsFollowTheExperimentsOrder) {
  std::vector<std::string> order;
  for (const ParameterGroup& g : parameterGroups()) order.emplace_back(g.key);
  EXPECT_EQ(order,
            (std::vector<std::string>{"general", "ea", "body", "brain", "fitness", "learning", "sim"}));
  // Each group's fields are together, the groups in that order; each field lies in its group's section.
  std::size_t at = 0;
  for (const Parameter& p : experimentParameters()) {
    while (at < order.size() && order[at] != p.group) ++at;
    ASSERT_LT(at, order.size()) << p.pointer << " is out of its group's order";
    if (p.group != "general") {
      EXPECT_EQ(p.pointer.rfind("/" + p.group + "/", 0), 0u) << p.pointer;
    }
  }
}

TEST(ParameterTable, DefaultsAreTheDefaultExperiments) {
  const EaConfig ea;
  const sim::SimConfig sim;
  const learning::LearningConfig learning;
  EXPECT_EQ(findParameter("/ea/mu")->defaultValue(), Json(ea.mu));
  EXPECT_EQ(findParameter("/sim/timeStep")->defaultValue(), Json(sim.timeStep));
  EXPECT_EQ(findParameter("/learning/episodes")->defaultValue(), Json(learning.episodes));
  EXPECT_EQ(findParameter("/ea/strategy")->defaultValue(), Json("plus"));
}

TEST(ParameterTable, RangesAreTheOnesTheLoaderAndValidationEnforce) {
  const Json base = baseJson();
  int checked = 0;
  for (const Parameter& p : experimentParameters()) {
    if (!p.range) continue;
    const bool integer = p.kind == ParameterKind::Integer;
    const auto ptr = Json::json_pointer(p.pointer);
    auto withValue = [&](double v) {
      Json j = base;
      if (integer)
        j[ptr] = static_cast<long long>(v);
      else
        j[ptr] = v;
      return j;
    };
    auto expectRefused = [&](double v) {
      const Json j = withValue(v);
      try {
        (void)experimentFromJson(JsonCursor(j, "exp.json"), test::sourceDir());
        ADD_FAILURE() << p.pointer << " = " << v << " was accepted by experimentFromJson";
      } catch (const FieldError& e) {
        EXPECT_EQ(e.path(), p.pointer) << "for " << v << ": " << e.what();
      }
      EXPECT_TRUE(hasProblemAt(experimentProblems(j, "exp.json", test::sourceDir()), p.pointer))
          << p.pointer << " = " << v;
    };
    auto expectAccepted = [&](double v) {
      const auto problems = experimentProblems(withValue(v), "exp.json", test::sourceDir());
      EXPECT_FALSE(hasProblemAt(problems, p.pointer)) << p.pointer << " = " << v << ":\n"
                                                      << describe(problems);
    };
    const ValueRange r = *p.range;
    const double maxInt = std::numeric_limits<int>::max();
    auto step = [&](double b) { return integer ? 1.0 : std::max(std::abs(b) * 1e-6, 1e-12); };
    if (r.minOpen) {
      expectRefused(r.min);
    } else {
      expectAccepted(r.min);
      expectRefused(r.min - step(r.min));
    }
    if (std::isfinite(r.max) && !(integer && r.max > maxInt)) {
      if (r.maxOpen) {
        expectRefused(r.max);
      } else {
        expectAccepted(r.max);
        expectRefused(r.max + step(r.max));
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(ParameterTable, ChoicesAreTheWordsTheLoaderAccepts) {
  const Json base = baseJson();
  int checked = 0;
  for (const Parameter& p : experimentParameters()) {
    if (p.kind != ParameterKind::Choice) continue;
    EXPECT_FALSE(p.choices.empty()) << p.pointer;
    const auto ptr = Json::json_pointer(p.pointer);
    for (const std::string& word : p.choices) {
      Json j = base;
      j[ptr] = word;
      try {
        (void)experimentFromJson(JsonCursor(j, "exp.json"), test::sourceDir());
      } catch (const FieldError& e) {
        EXPECT_NE(e.path().rfind(p.pointer, 0), 0u) << word << " refused: " << e.what();
      }
    }
    Json j = base;
    j[ptr] = "no-such-word";
    EXPECT_THROW((void)experimentFromJson(JsonCursor(j, "exp.json"), test::sourceDir()), FieldError)
        << p.pointer;
    EXPECT_TRUE(hasProblemAt(experimentProblems(j, "exp.json", test::sourceDir()), p.pointer)) << p.pointer;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(ParameterTable, EveryProblemIsListedAtOnce) {
  Json j = baseJson();
  j["ea"]["mu"] = 0;
  j["ea"]["crossoverProbability"] = 2.0;
  j["sim"]["gravity"] = -1.0;
  j["fitness"]["name"] = "happiness";
  j["learning"]["beta"] = 0.0;
  const auto problems = experimentProblems(j, "exp.json", test::sourceDir());
  for (const char* p :
       {"/ea/mu", "/ea/crossoverProbability", "/sim/gravity", "/fitness/name", "/learning/beta"})
    EXPECT_TRUE(hasProblemAt(problems, p)) << p << " missing from:\n" << describe(problems);
  EXPECT_EQ(problems.size(), 5u) << describe(problems);

  // An experiment built in code: every problem, the first one is what validateExperiment throws.
  Experiment e = loadPreset("default");
  e.ea.mu = 0;
  e.body.maxParts = e.body.minParts - 1;
  e.sim.seconds = 1e9;
  const auto listed = experimentProblems(e);
  for (const char* p : {"/ea/mu", "/body/maxParts", "/sim/seconds"})
    EXPECT_TRUE(hasProblemAt(listed, p)) << p << " missing from:\n" << describe(listed);
  try {
    validateExperiment(e);
    ADD_FAILURE() << "validateExperiment accepted it";
  } catch (const FieldError& f) {
    EXPECT_EQ(f.path(), listed.front().path());
  }
  EXPECT_TRUE(experimentProblems(loadPreset("default")).empty());
}

TEST(ParameterTable, ApplicabilityFollowsTheSettingsItDependsOn) {
  auto applies = [](const char* pointer, const Experiment& e) {
    return findParameter(pointer)->whyInapplicable(e).empty();
  };
  Experiment e;
  EXPECT_FALSE(applies("/learning/alpha", e));
  e.learning.enabled = true;
  EXPECT_TRUE(applies("/learning/alpha", e));
  EXPECT_FALSE(applies("/learning/explorationSigma", e));
  e.learning.method = "stochastic";
  EXPECT_TRUE(applies("/learning/explorationSigma", e));

  EXPECT_FALSE(applies("/sim/jointIterations", e));  // articulated hinges
  e.sim.jointSolver = sim::JointSolver::Sweeps;
  EXPECT_TRUE(applies("/sim/jointIterations", e));
  EXPECT_TRUE(applies("/sim/contactPoints", e));
  EXPECT_FALSE(applies("/sim/bulletContacts", e));
  e.sim.engine = sim::Engine::Bullet;
  EXPECT_TRUE(applies("/sim/bulletContacts", e));
  EXPECT_FALSE(applies("/sim/contactPoints", e));
  EXPECT_FALSE(applies("/sim/jointSolver", e));

  EXPECT_FALSE(applies("/fitness/replanInterval", e));
  EXPECT_FALSE(applies("/fitness/objectives", e));
  e.fitness.name = "nsga2";
  e.fitness.base = "astar-replan";
  EXPECT_TRUE(applies("/fitness/replanInterval", e));
  EXPECT_TRUE(applies("/fitness/objectives", e));
  EXPECT_FALSE(applies("/fitness/maxParts", e));  // astar-replan keeps large robots

  EXPECT_TRUE(applies("/body/mutation/subtreeSwap", e));
  e.ea.evolveBody = false;
  EXPECT_FALSE(applies("/body/mutation/subtreeSwap", e));
  EXPECT_TRUE(applies("/brain/mutation/addHidden", e));
  e.brain.kind = brain::BrainKind::FeedForward;
  EXPECT_FALSE(applies("/brain/mutation/addHidden", e));
}

TEST(RunCost, IsRobotsTimesTheirSimulatedSeconds) {
  // The preset's numbers read from its file, not from the decoder.
  std::ifstream in(test::sourceDir() / "presets" / "ch5.json");
  const Json raw = Json::parse(in);
  const Experiment e = loadPreset("ch5");
  const long long mu = raw["ea"]["mu"], lambda = raw["ea"]["lambda"], generations = raw["ea"]["generations"];
  const RunCost cost = runCost(e);
  EXPECT_EQ(cost.robots, mu + lambda * generations);
  EXPECT_EQ(cost.evaluations, cost.robots * e.fitness.trials);
  double perRobot = e.fitness.trials * e.sim.seconds;
  if (e.learning.enabled) perRobot = 2 * perRobot + e.learning.episodes * e.learning.episodeSeconds;
  EXPECT_DOUBLE_EQ(cost.simulatedSeconds, static_cast<double>(cost.robots) * perRobot);
  EXPECT_DOUBLE_EQ(cost.wallSeconds(10.0, 4), cost.simulatedSeconds / 40.0);
  EXPECT_LT(cost.wallSeconds(0.0, 4), 0.0);  // no speed measured: unknown
}

TEST(RunCost, SimulationSpeedIsMeasured) {
  Experiment e = loadPreset("default");
  const double speed = measureSimulationSpeed(e, 0.2);
  EXPECT_TRUE(std::isfinite(speed));
  EXPECT_GT(speed, 0.0);
}

TEST(ParameterReference, TheCommittedDocumentIsWhatTheTableGenerates) {
  const std::filesystem::path file = test::sourceDir() / "docs" / "parameters.md";
  const std::string generated = parametersReference();
  if (std::getenv("RECOLAB_WRITE_PARAMETERS_MD")) {
    std::ofstream(file) << generated;
  }
  std::ifstream in(file);
  std::stringstream committed;
  committed << in.rdbuf();
  // The first line that differs, rather than both documents.
  std::istringstream a(committed.str()), b(generated);
  std::string lineA, lineB;
  int line = 0;
  for (;;) {
    const bool moreA = static_cast<bool>(std::getline(a, lineA));
    const bool moreB = static_cast<bool>(std::getline(b, lineB));
    ++line;
    if (!moreA) lineA = "(the end)";
    if (!moreB) lineB = "(the end)";
    if ((!moreA && !moreB) || lineA != lineB) break;
  }
  EXPECT_TRUE(committed.str() == generated)
      << "docs/parameters.md differs from the parameter table at line " << line << ":\n  committed: " << lineA
      << "\n  generated: " << lineB
      << "\nregenerate it with\n  RECOLAB_WRITE_PARAMETERS_MD=1 build/tests/test_evolution "
         "--gtest_filter=ParameterReference.*";
  for (const Parameter& p : experimentParameters())
    EXPECT_NE(generated.find("`" + p.pointer + "`"), std::string::npos) << p.pointer;
}

}  // namespace
}  // namespace recolab::evolution
